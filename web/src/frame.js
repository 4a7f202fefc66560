// What one preview frame shows, resolved from vpreview's options exactly as runtime/src/preview.cpp
// resolves them: auto framing or an explicit orbit, the default key light, morph weights by record
// or by name. Shared by the WebGL2 backend of vpreview, the viewer page and the tests.
import {autoCamera, eyePosition, orbitCamera, projectionMatrix, sceneBounds, viewMatrix} from './camera.js';
import {fitClipPlanes} from './clip_planes.js';
import {defaultLights, makeLight} from './lights.js';
import {multiply} from './math.js';
import {namedMorphWeights} from './morph.js';

/**
 * @param {object} mesh from readVmesh
 * @param {{width?: number, height?: number, camera?: null | {yawDeg: number, pitchDeg: number, distance: number},
 *   lights?: null | object[], morphWeights?: number[], namedMorphWeights?: [string, number][],
 *   debug?: 'none'|'depth'|'normals'}} options
 */
export function resolveFrame(mesh, options = {}) {
  const debug = options.debug ?? 'none';
  if (!['none', 'depth', 'normals'].includes(debug))
    throw Object.assign(new Error(`--debug '${debug}': expected depth, normals or none`), {code: 'BadOption'});
  const width = options.width ?? 512, height = options.height ?? 512;
  const aspect = Math.fround(width / height);
  const bounds = sceneBounds(mesh);
  const camera = options.camera ?
      fitClipPlanes(orbitCamera(bounds, options.camera.yawDeg, options.camera.pitchDeg, options.camera.distance), mesh, aspect) :
      autoCamera(bounds, aspect);
  let morphWeights = options.morphWeights ?? [];
  if (options.namedMorphWeights?.length) {
    try {
      morphWeights = namedMorphWeights(mesh, options.namedMorphWeights);
    } catch (e) {
      throw new Error(`--morph: ${e.message}`);
    }
  }
  if (morphWeights.length > mesh.morph.targets.length)
    throw new Error(`--morph has ${morphWeights.length} weights but the mesh has ${mesh.morph.targets.length} morph targets`);
  return {
    width,
    height,
    camera,
    bounds,
    aspect,
    lights: options.lights ? options.lights.map(makeLight) : defaultLights(),
    morphWeights,
    tonemap: options.tonemap ?? true,
    exposure: options.exposure ?? 1,
    background: options.background ?? true,
    shadowMapSize: options.shadowMapSize ?? 1024,
    cull: options.cull ?? true,
    maxCascades: options.maxCascades ?? 4,
    // Distance fog {mode: 1 linear | 2 exp | 3 exp2, color, near, far, density} (fog.h), or null.
    fog: options.fog && options.fog.mode ? options.fog : null,
    // Whether the clip planes follow each view (an explicit orbit; the turntable refits per view).
    fitClipPlanes: !!options.camera,
    // --debug: 'depth' or 'normals' shows the prepass (prepass.js) instead of the shaded frame.
    debug: debug === 'none' ? null : debug,
  };
}

/** The view-projection and eye of a frame (renderer.cpp: Renderer::stream). */
export function frameView(frame) {
  return {viewProjection: multiply(projectionMatrix(frame.camera, frame.aspect), viewMatrix(frame.camera)), eye: eyePosition(frame.camera)};
}
