// The viewer page: open a .vmesh (file picker, drag and drop or ?src=), an optional .venv,
// orbit (drag) and zoom (wheel), click to pick (prints the node name, the seed's onPick), key
// light and morph-weight controls, and the diagnostics of a file that fails to load. Frames are
// rendered by the same Renderer as vpreview --backend webgl2 into its sRGB framebuffer and shown
// through a 2D canvas (a blit to the linear default framebuffer would lose the sRGB encoding).
import {orbitCamera} from '../src/camera.js';
import {fitClipPlanes} from '../src/clip_planes.js';
import {constantEnvironment, FormatError, handleContextLoss, loadShaders, makeLight, readVenv, readVmesh, Renderer, resolveFrame, sceneBounds} from '../src/index.js';

const $ = (id) => document.getElementById(id);
const view = $('view');
const ctx2d = view.getContext('2d');
const glCanvas = document.createElement('canvas');
const gl = glCanvas.getContext('webgl2', {antialias: false, alpha: false});
const state = {
  renderer: null,
  mesh: null,
  names: {},
  orbit: null,
  weights: [],
  pending: false
};
let shaders = null;

function showErrors(lines) {
  $('errors-section').hidden = lines.length === 0;
  $('errors').textContent = lines.join('\n');
}
function describe(e, name) {
  if (e instanceof FormatError) return e.format(name);
  return `${name}: error[${e.code ?? 'Error'}]: ${e.message}`;
}

async function bytesOf(source) {
  if (source instanceof File) return new Uint8Array(await source.arrayBuffer());
  const r = await fetch(source);
  if (!r.ok) throw Object.assign(new Error(`HTTP ${r.status}`), {code: 'IoError'});
  return new Uint8Array(await r.arrayBuffer());
}

/** Loads a model (and environment); on failure shows the diagnostics and keeps the previous scene. */
async function open(modelSource, envSource = null) {
  const modelName = modelSource instanceof File ? modelSource.name : modelSource;
  const envName = envSource instanceof File ? envSource.name : envSource;
  const errors = [];
  let mesh = null, environment = constantEnvironment(0.5);
  try {
    mesh = readVmesh(await bytesOf(modelSource));
  } catch (e) {
    errors.push(describe(e, modelName));
  }
  if (envSource) try {
      environment = readVenv(await bytesOf(envSource));
    } catch (e) {
      errors.push(describe(e, envName));
    }
  showErrors(errors);
  if (!mesh) return;
  try {
    shaders ??= await loadShaders('/shaders.json');
    state.renderer = await Renderer.create(gl, {mesh, environment, ltc: null}, shaders);
  } catch (e) {
    showErrors([...errors, describe(e, modelName)]);
    return;
  }
  state.mesh = mesh;
  state.names = {model: modelName, env: envName};
  const auto = resolveFrame(mesh, {width: view.width, height: view.height}).camera;
  state.orbit = {yawDeg: auto.yawDeg, pitchDeg: auto.pitchDeg, distance: auto.distance, min: auto.distance * 0.05, max: auto.distance * 20};
  state.weights = mesh.morph.targets.map((t) => t.defaultWeight);
  buildMorphControls(mesh);
  $('info').textContent = [
    `${modelName}${envName ? ` + ${envName}` : ''}`,
    `${mesh.nodes.length} nodes, ${mesh.submeshes.length} submeshes, ${mesh.materials.length} materials, ${mesh.textures.length} textures`,
    `${mesh.submeshes.reduce((n, s) => n + s.indices.length / 3, 0)} triangles, ${mesh.instances.length} instances, ${
        mesh.morph.targets.length} morph targets`,
    `generator ${mesh.provenance.generator} ${mesh.provenance.generatorVersion}`,
  ].join('\n');
  redraw();
}

function buildMorphControls(mesh) {
  const box = $('morphs');
  box.replaceChildren();
  $('morph-section').hidden = mesh.morph.targets.length === 0;
  mesh.morph.targets.forEach((t, i) => {
    const label = document.createElement('label');
    const input = Object.assign(document.createElement('input'), {type: 'range', min: -1, max: 1, step: 0.01, value: t.defaultWeight});
    const out = document.createElement('output');
    out.value = t.defaultWeight.toFixed(2);
    input.addEventListener('input', () => {
      state.weights[i] = Number(input.value);
      out.value = Number(input.value).toFixed(2);
      redraw();
    });
    label.append(`${i} ${t.name || '(unnamed)'} `, input, out);
    box.append(label);
  });
}

function currentFrame() {
  const az = (Number($('light-azimuth').value) * Math.PI) / 180, el = (Number($('light-elevation').value) * Math.PI) / 180;
  const direction = [-Math.cos(el) * Math.sin(az), -Math.sin(el), -Math.cos(el) * Math.cos(az)];
  const frame = resolveFrame(state.mesh, {
    width: view.width,
    height: view.height,
    morphWeights: state.weights,
    background: $('background').checked,
    lights: [makeLight({kind: 'directional', direction, intensity: Number($('light-intensity').value)})],
  });
  const o = state.orbit;
  frame.camera = fitClipPlanes(orbitCamera(sceneBounds(state.mesh), o.yawDeg, o.pitchDeg, o.distance), state.mesh, frame.aspect);
  return frame;
}

function redraw() {
  if (!state.renderer || state.pending) return;
  state.pending = true;
  requestAnimationFrame(() => {
    state.pending = false;
    if (gl.isContextLost()) return;
    try {
      const {rgba, width, height} = state.renderer.render(currentFrame());
      ctx2d.putImageData(new ImageData(new Uint8ClampedArray(rgba.buffer), width, height), 0, 0);
    } catch (e) {
      showErrors([describe(e, state.names.model)]);
    }
  });
}

// Orbit and zoom.
let drag = null;
view.addEventListener('pointerdown', (e) => {
  drag = {x: e.clientX, y: e.clientY, moved: false};
  view.setPointerCapture(e.pointerId);
  view.classList.add('dragging');
});
view.addEventListener('pointermove', (e) => {
  if (!drag || !state.orbit) return;
  const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
  if (Math.abs(dx) + Math.abs(dy) > 2) drag.moved = true;
  state.orbit.yawDeg -= dx * 0.5;
  state.orbit.pitchDeg = Math.max(-89, Math.min(89, state.orbit.pitchDeg - dy * 0.5));
  drag.x = e.clientX;
  drag.y = e.clientY;
  redraw();
});
view.addEventListener('pointerup', (e) => {
  view.classList.remove('dragging');
  const click = drag && !drag.moved;
  drag = null;
  if (click && state.renderer) pick(e);
});
view.addEventListener('wheel', (e) => {
  if (!state.orbit) return;
  e.preventDefault();
  const o = state.orbit;
  o.distance = Math.max(o.min, Math.min(o.max, o.distance * Math.exp(e.deltaY * 0.001)));
  redraw();
}, {passive: false});

/** onPick: the node under the pointer, by the renderer's id pass. */
function pick(e) {
  const r = view.getBoundingClientRect();
  const x = Math.floor(((e.clientX - r.left) / r.width) * view.width), y = Math.floor(((e.clientY - r.top) / r.height) * view.height);
  const node = state.renderer.pick(currentFrame(), x, y);
  const text = node >= 0 ? `node ${node} "${state.mesh.nodes[node].name}"` : 'nothing';
  $('picks').textContent = `pick ${x},${y}: ${text}\n` + $('picks').textContent.split('\n').slice(0, 8).join('\n');
  console.log(`onPick: ${text}`);
  redraw();
}

for (const id of ['light-intensity', 'light-azimuth', 'light-elevation']) {
  const input = $(id), out = input.parentElement.querySelector('output');
  const show = () => (out.value = input.value);
  show();
  input.addEventListener('input', () => {
    show();
    redraw();
  });
}
$('background').addEventListener('change', redraw);

// Files: picker and drag and drop.
let chosen = {model: null, env: null};
$('model-file').addEventListener('change', (e) => {
  chosen.model = e.target.files[0] ?? null;
  if (chosen.model) open(chosen.model, chosen.env);
});
$('env-file').addEventListener('change', (e) => {
  chosen.env = e.target.files[0] ?? null;
  if (chosen.model) open(chosen.model, chosen.env);
});
const wrap = $('view-wrap');
wrap.addEventListener('dragover', (e) => {
  e.preventDefault();
  wrap.classList.add('over');
});
wrap.addEventListener('dragleave', () => wrap.classList.remove('over'));
wrap.addEventListener('drop', (e) => {
  e.preventDefault();
  wrap.classList.remove('over');
  const list = [...e.dataTransfer.files];
  chosen.env = list.find((f) => f.name.endsWith('.venv')) ?? chosen.env;
  chosen.model = list.find((f) => f.name.endsWith('.vmesh')) ?? chosen.model;
  if (chosen.model)
    open(chosen.model, chosen.env);
  else
    showErrors(list.map((f) => `${f.name}: not a .vmesh or .venv`));
});

// Context loss: rebuilt from the recorded scene, then the frame is drawn again.
handleContextLoss(glCanvas, () => state.renderer, {onRestored: redraw});

const params = new URLSearchParams(location.search);
if (params.get('src')) open(params.get('src'), params.get('env'));
window.verveViewer = {
  open,
  state,
  redraw,
  loseContext: () => gl.getExtension('WEBGL_lose_context')
};
