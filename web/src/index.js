// verve-web: the public API (ES modules, no build step).
export {autoCamera, eyePosition, orbitCamera, sceneBounds} from './camera.js';
export {farthestViewDepth, fitClipPlanes} from './clip_planes.js';
export {handleContextLoss} from './context_loss.js';
export {morphEncodings, textureEncodings, vertexEncodings} from './decoders.js';
export {buildStream, dump} from './draw_stream.js';
export {constantEnvironment} from './environment.js';
export {ErrorCodes, FormatError} from './errors.js';
export {frameView, resolveFrame} from './frame.js';
export {defaultLights, makeLight} from './lights.js';
export {readLtc} from './ltc.js';
export {activeInfluences, namedMorphWeights} from './morph.js';
export {createContext, loadScene, PreviewError, runPreview} from './preview.js';
export {readAny} from './read_any.js';
export {Renderer} from './renderer.js';
export {loadShaders, programSource} from './shaders.js';
export {readVenv} from './venv.js';
export {ATTRIBUTES, readVmesh, TEXTURE_SLOTS, VARIANT, variantText} from './vmesh.js';
export {xxh64} from './xxh64.js';
