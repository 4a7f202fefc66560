// Checks that run inside the render page (tools/render.html), called through page.evaluate by
// browser.test.mjs. Each returns plain data for node to assert on.
import {handleContextLoss} from '../src/context_loss.js';
import {decodeTextures, imageBitmapDecoder} from '../src/decoders.js';
import {FormatError} from '../src/errors.js';
import {resolveFrame} from '../src/frame.js';
import {createContext, loadScene} from '../src/preview.js';
import {readAny} from '../src/read_any.js';
import {Renderer} from '../src/renderer.js';

const fromBase64 = (s) => Uint8Array.from(atob(s), (c) => c.charCodeAt(0));

let decoderContext = null;
const pageDecoder = () => imageBitmapDecoder((decoderContext ??= document.createElement('canvas').getContext('webgl2')));

/** Reads each damaged file, a .vmesh's png/webp levels decoded too; [{code, offset}] or {code: 'ok'}. */
export async function readDamaged(cases) {
  const out = [];
  for (const b64 of cases) {
    try {
      const read = readAny(fromBase64(b64));
      if (read.kind === 'vmesh') await decodeTextures(read.model, pageDecoder());
      out.push({code: 'ok'});
    } catch (e) {
      out.push(e instanceof FormatError ? {code: e.code, offset: e.offset} : {code: 'Exception', message: String(e)});
    }
  }
  return out;
}

/** Every texture level of the .vmesh at `url` as the page decodes it (base64 RGBA8 per level). */
export async function decodedLevels(url) {
  const bytes = new Uint8Array(await (await fetch(url)).arrayBuffer());
  const decoded = await decodeTextures(readAny(bytes).model, pageDecoder());
  const b64 = (u8) => {
    let s = '';
    for (let i = 0; i < u8.length; i += 0x8000) s += String.fromCharCode(...u8.subarray(i, i + 0x8000));
    return btoa(s);
  };
  return decoded.map((t) => t.mips.map(b64));
}

const digest = (rgba) => {
  let h = 0;
  for (let i = 0; i < rgba.length; ++i) h = (Math.imul(h, 31) + rgba[i]) | 0;
  return h;
};

/**
 * Renders a frame, forces a context loss with WEBGL_lose_context, restores it and renders the
 * next frame from the recorded scene. Returns what the test asserts on.
 */
export async function contextLossRoundTrip(modelUrl, shaders) {
  const {scene} = await loadScene({model: modelUrl});
  const canvas = document.createElement('canvas');
  const gl = createContext(canvas);
  const renderer = await Renderer.create(gl, scene, shaders);
  let restoredEvents = 0;
  const restored = new Promise((resolve) => handleContextLoss(canvas, () => renderer, {
                                 onRestored: () => {
                                   ++restoredEvents;
                                   resolve();
                                 }
                               }));
  const frame = resolveFrame(scene.mesh, {width: 64, height: 64});
  const before = renderer.render(frame).rgba;
  const ext = gl.getExtension('WEBGL_lose_context');
  ext.loseContext();
  const lost = gl.isContextLost();
  await new Promise((r) => setTimeout(r, 0));
  ext.restoreContext();
  await restored;
  const after = renderer.render(frame).rgba;
  let differing = 0;
  for (let i = 0; i < before.length; ++i)
    if (before[i] !== after[i]) ++differing;
  let lit = 0;
  for (let i = 0; i < after.length; i += 4)
    if (after[i] !== after[0] || after[i + 1] !== after[1]) ++lit;
  return {lost, restoredEvents, restores: renderer.restores, differing, lit, before: digest(before), after: digest(after), error: gl.getError()};
}
