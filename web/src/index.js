// verve-web: the public API (ES modules, no build step).
export { readVmesh, variantText, ATTRIBUTES, TEXTURE_SLOTS, VARIANT } from './vmesh.js';
export { readVenv } from './venv.js';
export { readLtc } from './ltc.js';
export { readAny } from './read_any.js';
export { FormatError, ErrorCodes } from './errors.js';
export { xxh64 } from './xxh64.js';
export { buildStream, dump } from './draw_stream.js';
export { resolveFrame, frameView } from './frame.js';
export { autoCamera, orbitCamera, sceneBounds, eyePosition } from './camera.js';
export { defaultLights, makeLight } from './lights.js';
export { activeInfluences, namedMorphWeights } from './morph.js';
export { constantEnvironment } from './environment.js';
export { loadShaders, programSource } from './shaders.js';
export { Renderer } from './renderer.js';
export { runPreview, loadScene, createContext, PreviewError } from './preview.js';
export { textureEncodings, morphEncodings, vertexEncodings } from './decoders.js';
export { handleContextLoss } from './context_loss.js';
