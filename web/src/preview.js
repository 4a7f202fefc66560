// vpreview in the browser: fetch, parse, decode, upload, render one frame (or a turntable contact
// sheet), dump the stream, pick, each step timed. What `vpreview --backend webgl2` and the tests
// run in the page (tools/render.html); the viewer uses the same pieces.
import {rotated} from './camera.js';
import {fitClipPlanes} from './clip_planes.js';
import {dump} from './draw_stream.js';
import {constantEnvironment} from './environment.js';
import {FormatError} from './errors.js';
import {resolveFrame} from './frame.js';
import {hasAreaLight} from './lights.js';
import {readLtc} from './ltc.js';
import {Renderer} from './renderer.js';
import {readVenv} from './venv.js';
import {readVmesh} from './vmesh.js';

/**
 * An error with vpreview's code, message and exit code (0 ok, 1 input, 2 options, 3 I/O, 4 internal).
 * A damaged file's error also names the file, the byte and the reader's own message (`place`), so
 * vpreview --backend webgl2 prints the line the EGL backend prints (`FILE: error[Code]: byte N: ...`).
 */
export class PreviewError extends Error {
  constructor(code, message, exit, place = null) {
    super(message);
    this.code = code;
    this.exit = exit;
    this.place = place;
  }
}

async function fetchBytes(url, name) {
  let response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new PreviewError('IoError', `${name}: ${e.message}`, 3);
  }
  if (!response.ok) throw new PreviewError('IoError', `${name}: HTTP ${response.status}`, 3);
  return new Uint8Array(await response.arrayBuffer());
}

function parse(read, bytes, name) {
  try {
    return read(bytes);
  } catch (e) {
    if (e instanceof FormatError)
      throw new PreviewError(e.code, `${name}: byte ${e.offset}: ${e.message}`, 1, {file: name, offset: e.offset, message: e.message});
    throw e;
  }
}

/**
 * Loads a scene: {mesh, environment, ltc} with timings {fetchMs, parseMs}. With deferLtc the LTC
 * tables are read by scene.parseLtc() (vpreview checks its options before them).
 */
export async function loadScene({model, modelName = model, env = null, envName = env, ltc = null, ltcName = ltc, needLtc = true, deferLtc = false}) {
  const timings = {};
  let t = performance.now();
  const [meshBytes, envBytes, ltcBytes] = await Promise.all([
    fetchBytes(model, modelName),
    env ? fetchBytes(env, envName) : null,
    ltc && needLtc ? fetchBytes(ltc, ltcName) : null,
  ]);
  timings.fetchMs = performance.now() - t;
  t = performance.now();
  const scene = {
    mesh: parse(readVmesh, meshBytes, modelName),
    environment: envBytes ? parse(readVenv, envBytes, envName) : constantEnvironment(0.5),
    ltc: null,
  };
  // The LTC tables are checked last, after the options (as runtime/src/preview.cpp orders it).
  scene.parseLtc = () => {
    const t0 = performance.now();
    scene.ltc = ltcBytes ? parse(readLtc, ltcBytes, ltcName) : null;
    timings.parseMs += performance.now() - t0;
  };
  timings.parseMs = performance.now() - t;
  timings.bytes = meshBytes.length;
  if (!deferLtc) scene.parseLtc();
  return {scene, timings};
}

/** A WebGL2 context for off-screen frames (they render into their own framebuffer). */
export function createContext(canvas = document.createElement('canvas')) {
  const gl =
      canvas.getContext('webgl2', {antialias: false, depth: true, alpha: false, preserveDrawingBuffer: false, powerPreference: 'high-performance'});
  if (!gl) throw new PreviewError('GlContext', 'this browser offers no WebGL2 context', 4);
  return gl;
}

function contactSheet(tiles, columns) {
  const {width: w, height: h} = tiles[0];
  const rows = Math.ceil(tiles.length / columns), width = w * Math.min(columns, tiles.length), height = h * rows;
  const rgba = new Uint8Array(width * height * 4);
  tiles.forEach((tile, t) => {
    const ox = (t % columns) * w, oy = Math.floor(t / columns) * h;
    for (let y = 0; y < h; ++y) rgba.set(tile.rgba.subarray(y * w * 4, (y + 1) * w * 4), ((oy + y) * width + ox) * 4);
  });
  for (let i = 3; i < rgba.length; i += 4) rgba[i] = 255;
  return {rgba, width, height};
}

/**
 * @param {object} config vpreview's options (runtime/webgl2_backend.cpp's JSON) with URLs:
 *   model, env, ltc, shaders; modelName etc. for messages; output (bool: render pixels)
 * @returns {Promise<{stream?: string, picked?: {node: number, name: string|null}, image?: {rgba: Uint8Array, width: number, height: number}, timings:
 *     object}>}
 */
export async function runPreview(config, shaders) {
  try {
    return await runPreviewUnchecked(config, shaders);
  } catch (e) {
    if (e instanceof PreviewError) throw e;
    // The renderer's option errors are command-line errors (exit 2), as in runtime/.
    const optionError = ['BadOption', 'MissingLtc'].includes(e.code);
    if (e.code) throw new PreviewError(e.code, e.message, optionError ? 2 : 4);
    throw new PreviewError('Internal', e.stack ?? String(e), 4);
  }
}

async function runPreviewUnchecked(config, shaders) {
  const lights = config.lights;
  const needLtc = !!lights && hasAreaLight(lights);
  const {scene, timings} = await loadScene({...config, needLtc, deferLtc: true});
  let frame;
  try {
    frame = resolveFrame(scene.mesh, config);
  } catch (e) {
    throw new PreviewError(e.code ?? 'BadOption', e.message, 2);
  }
  if (needLtc && !config.ltc) throw new PreviewError('MissingLtc', 'a rect light needs --ltc ltc.bin', 2);
  scene.parseLtc();
  const gl = createContext();
  const renderer = await Renderer.create(gl, scene, shaders);
  Object.assign(timings, renderer.timings);
  // What the GPU holds of the geometry: packed streams of a compact file, float32 otherwise.
  timings.vertexBufferBytes = renderer.gpu.submeshes.reduce((n, g) => n + g.vertexBytes, 0);
  // Everything the scene's upload holds (renderer.h's GpuBytes; shared vmesh 1.2 data once).
  const b = renderer.gpu.bytes;
  timings.gpuBytes = {...b, total: b.vertex + b.index + b.textures + b.morphAtlas + b.instances};
  const out = {timings};
  if (config.printStream) out.stream = dump(renderer.stream(frame), scene.mesh);
  if (config.pick) {
    const node = renderer.pick(frame, config.pick[0], config.pick[1]);
    out.picked = {node, name: node >= 0 ? scene.mesh.nodes[node].name : null};
  }
  if (config.output) {
    let t = performance.now();
    if (config.turntable > 0) {
      const tiles = [];
      for (let i = 0; i < config.turntable; ++i) {
        let camera = rotated(frame.camera, Math.fround(Math.fround(360 * i) / config.turntable));
        if (frame.fitClipPlanes) camera = fitClipPlanes(camera, scene.mesh, frame.aspect);  // each view its own
        tiles.push(renderer.render({...frame, camera}));
      }
      out.image = contactSheet(tiles, Math.ceil(Math.sqrt(config.turntable)));
    } else {
      out.image = renderer.render(frame);
    }
    timings.firstFrameMs = performance.now() - t;
    timings.compileMs = renderer.programs.compileMs;
  }
  renderer.gl.getExtension('WEBGL_lose_context')?.loseContext();
  return out;
}
