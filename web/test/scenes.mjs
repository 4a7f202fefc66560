// The scenes both backends render in the browser tests and the web benchmark: sample-inputs
// compiled by gl_asset_gen, the demo's environment and LTC tables (small builds), corpus models.
// vpreview's own option parsing makes the WebGL2 configuration: vpreview --backend webgl2 is run
// with VERVE_NODE pointing at a script that only keeps the JSON it is handed.
import {execFileSync} from 'node:child_process';
import {chmodSync, cpSync, existsSync, mkdirSync, readdirSync, readFileSync, writeFileSync} from 'node:fs';
import path from 'node:path';

import {writePng} from '../tools/png.mjs';

export function tools(bin) {
  const t = {};
  for (const name of ['gl_asset_gen', 'vinspect', 'vpreview', 'gen_demo_hdr', 'ltc_fit']) {
    t[name] = path.join(bin, name);
    if (!existsSync(t[name])) throw new Error(`${t[name]} is not built`);
  }
  return t;
}

/**
 * The raw vmesh 1.1 layout (float32 streams, RGBA8 texture levels, no VENC). The tests compile
 * with gl_asset_gen's default (meshopt-coded unorm16/oct8 geometry, webp levels) and keep one
 * raw case each, so both paths of the readers and the renderer stay covered.
 */
export const RAW_LAYOUT_FLAGS = ['--geometry', 'raw', '--texture-encoding', 'raw'];

/**
 * sample-inputs/mixed_materials.gltf with a second sampler (nearest, clamp / mirror) on its base
 * colour image, sampled by its second material: two textures of one image, which gl_asset_gen
 * stores once (vmesh 1.2, shared texture data); and a third node drawing a copy of the second
 * mesh 2 units higher (shared geometry). Written with its buffer and images into
 * `work`/shared_textures; returns the .gltf's path.
 */
export function sharedTextureSample(sourceDir, work) {
  const src = path.join(sourceDir, 'sample-inputs'), dir = ensureDir(path.join(work, 'shared_textures'));
  cpSync(path.join(src, 'textures'), path.join(dir, 'textures'), {recursive: true});
  cpSync(path.join(src, 'mixed_materials.bin'), path.join(dir, 'mixed_materials.bin'));
  const gltf = JSON.parse(readFileSync(path.join(src, 'mixed_materials.gltf'), 'utf8'));
  const base = gltf.materials[1].pbrMetallicRoughness.baseColorTexture;
  gltf.samplers.push({magFilter: 9728, minFilter: 9729, wrapS: 33071, wrapT: 33648});
  gltf.textures.push({sampler: gltf.samplers.length - 1, source: gltf.textures[base.index].source});
  base.index = gltf.textures.length - 1;
  // Shared geometry: a copy of mesh 1 (same accessors and material, another mesh, so no instancing)
  // on a node 2 units above node 1: the same codes under another position offset. Compile it with
  // --keep-nodes: by default the small copy merges across nodes instead of being shared.
  gltf.meshes.push(structuredClone(gltf.meshes[1]));
  gltf.nodes.push({mesh: gltf.meshes.length - 1, name: 'BaseOnlyCubeAbove', translation: [0.8, 2, 0]});
  gltf.scenes[0].nodes.push(gltf.nodes.length - 1);
  const file = path.join(dir, 'shared.gltf');
  writeFileSync(file, JSON.stringify(gltf));
  return file;
}

/**
 * sample-inputs/mixed_materials.gltf with noisy base colour maps, so that its WebP files have each
 * chunk layout libwebp writes: an opaque one (lossy: "VP8 "), one with varying alpha on a BLEND
 * material (lossy with alpha: "VP8X ALPH VP8 "), and the sample's flat data maps (lossless:
 * "VP8L"). Deterministic (an LCG); written into `work`/webp_layouts; returns the .gltf's path.
 */
export function webpLayoutsSample(sourceDir, work) {
  const src = path.join(sourceDir, 'sample-inputs'), dir = ensureDir(path.join(work, 'webp_layouts'));
  cpSync(path.join(src, 'textures'), path.join(dir, 'textures'), {recursive: true});
  cpSync(path.join(src, 'mixed_materials.bin'), path.join(dir, 'mixed_materials.bin'));
  let seed = 7;
  const noise = (alpha) => {
    const rgba = new Uint8Array(64 * 64 * 4);
    for (let i = 0; i < rgba.length; ++i) {
      seed = (Math.imul(seed, 1103515245) + 12345) >>> 0;
      rgba[i] = i % 4 === 3 && !alpha ? 255 : seed >>> 24;
    }
    return {width: 64, height: 64, rgba};
  };
  writePng(path.join(dir, 'textures', 'noise_opaque.png'), noise(false));
  writePng(path.join(dir, 'textures', 'noise_alpha.png'), noise(true));
  const gltf = JSON.parse(readFileSync(path.join(src, 'mixed_materials.gltf'), 'utf8'));
  gltf.images[0].uri = 'textures/noise_opaque.png';
  gltf.images.push({uri: 'textures/noise_alpha.png'});
  gltf.textures.push({sampler: 0, source: gltf.images.length - 1});
  gltf.materials[1].pbrMetallicRoughness.baseColorTexture.index = gltf.textures.length - 1;
  gltf.materials[1].alphaMode = 'BLEND';
  const file = path.join(dir, 'webp_layouts.gltf');
  writeFileSync(file, JSON.stringify(gltf));
  return file;
}

/**
 * `vinspect --verify` on every case ({name, bytes}, written into `dir` as case<i><ext>) in one
 * shell loop (one process start per case, not one node child process each: that costs ~50 ms a
 * case). Returns {code, offset} or {code: 'ok'} per case.
 */
export function verifyAllWithVinspect(vinspect, cases, dir, ext) {
  const names = cases.map((c, i) => {
    const file = path.join(dir, `case${i}${ext}`);
    writeFileSync(file, c.bytes);
    return file;
  });
  const script = 'for f in "$@"; do "$0" --verify "$f" 2>&1 >/dev/null; echo "@@$?"; done';
  const out = execFileSync('sh', ['-c', script, vinspect, ...names], {encoding: 'utf8', maxBuffer: 1 << 26});
  return out.split(/@@\d+\n/).slice(0, cases.length).map((text, i) => {
    if (text.trim() === '') return {code: 'ok'};
    const m = /error\[(\w+)\]: byte (\d+)/.exec(text);
    if (!m) throw new Error(`vinspect printed no diagnostic for ${cases[i].name}: ${text}`);
    return {code: m[1], offset: Number(m[2])};
  });
}

/**
 * A 255 x 255 vertex grid (positions, normals, uvs; u32 indices, 387096 of them) and a copy of it
 * 1000 units higher, on nodes of their own: compiled with --keep-nodes, the copy shares the grid's
 * geometry under another position offset (integer positions: the translated copy quantises to
 * the same codes). Each such sharing record asks a reader for its own positions, 12 bytes a
 * vertex (~0.8 MB; C++ decodes them, vmesh_read.cpp's own_positions). Returns the .gltf's path.
 */
export function sharedGridSample(work) {
  const n = 255, vertices = n * n, triangles = 2 * (n - 1) * (n - 1);
  const positions = new Float32Array(3 * vertices), normals = new Float32Array(3 * vertices), uvs = new Float32Array(2 * vertices);
  for (let j = 0; j < n; ++j)
    for (let i = 0; i < n; ++i) {
      const v = j * n + i;
      positions.set([i, j, (i * j) % 7], 3 * v);
      normals.set([0, 0, 1], 3 * v);
      uvs.set([i / (n - 1), j / (n - 1)], 2 * v);
    }
  const indices = new Uint32Array(3 * triangles);
  let k = 0;
  for (let j = 0; j + 1 < n; ++j)
    for (let i = 0; i + 1 < n; ++i) {
      const v = j * n + i;
      indices.set([v, v + 1, v + n, v + 1, v + n + 1, v + n], k);
      k += 6;
    }
  const parts = [positions, normals, uvs, indices];
  const buffer = Buffer.concat(parts.map((p) => Buffer.from(p.buffer)));
  let offset = 0;
  const views = parts.map((p) => ({buffer: 0, byteOffset: (offset += p.byteLength) - p.byteLength, byteLength: p.byteLength}));
  const accessor = (view, count, type, componentType, extra = {}) => ({bufferView: view, count, type, componentType, ...extra});
  const primitive = {attributes: {POSITION: 0, NORMAL: 1, TEXCOORD_0: 2}, indices: 3, material: 0};
  const gltf = {
    asset: {version: '2.0'},
    buffers: [{byteLength: buffer.length, uri: `data:application/octet-stream;base64,${buffer.toString('base64')}`}],
    bufferViews: views,
    accessors: [
      accessor(0, vertices, 'VEC3', 5126, {min: [0, 0, 0], max: [n - 1, n - 1, 6]}), accessor(1, vertices, 'VEC3', 5126),
      accessor(2, vertices, 'VEC2', 5126), accessor(3, 3 * triangles, 'SCALAR', 5125)
    ],
    materials: [{name: 'grid', pbrMetallicRoughness: {baseColorFactor: [0.8, 0.8, 0.8, 1]}}],
    meshes: [{name: 'grid', primitives: [primitive]}, {name: 'gridCopy', primitives: [primitive]}],
    nodes: [{name: 'grid', mesh: 0}, {name: 'gridAbove', mesh: 1, translation: [0, 0, 1000]}],
    scenes: [{nodes: [0, 1]}],
    scene: 0,
  };
  const file = path.join(ensureDir(path.join(work, 'shared_grid')), 'shared_grid.gltf');
  writeFileSync(file, JSON.stringify(gltf));
  return file;
}

/** Compiles `src` to `out` with gl_asset_gen, its default encodings unless `flags` say (errors: its stderr). */
export function compile(t, src, out, flags = []) {
  execFileSync(t.gl_asset_gen, [src, '-o', out, ...flags], {stdio: 'pipe'});
  return out;
}

/** The environment and LTC tables the scenes use: small and quick (~3 s of CPU together). */
export function lighting(t, work) {
  const venv = path.join(work, 'studio.venv'), ltc = path.join(work, 'ltc.bin');
  if (!existsSync(venv)) execFileSync(t.gen_demo_hdr, ['--fast', '--size', '32', '-q', '-o', venv], {stdio: 'pipe'});
  if (!existsSync(ltc)) execFileSync(t.ltc_fit, ['--size', '16', '--samples', '64', '--max-evals', '100', '-o', ltc], {stdio: 'pipe'});
  return {venv, ltc};
}

/** Sample scenes, each with the options that exercise what it has (lights, morphs, cameras). */
export function sampleCases(t, source, work, {venv, ltc}) {
  const sample = (name, flags = [], suffix = '') => {
    const gltf = path.join(source, 'sample-inputs', name + '.gltf');
    return compile(t, existsSync(gltf) ? gltf : gltf.replace(/\.gltf$/, '.glb'), path.join(work, name + suffix + '.vmesh'), flags);
  };
  return [
    {name: 'mixed_materials', model: sample('mixed_materials'), args: ['--env', venv]},
    // The one raw-layout render (float32 streams, RGBA8 levels with their stored mips).
    {name: 'mixed_materials_raw', model: sample('mixed_materials', RAW_LAYOUT_FLAGS, '.raw'), args: ['--env', venv]},
    {
      name: 'shadow',
      model: sample('shadow'),
      args: ['--light', 'dir:0.3,-1,-0.4,2', '--light', 'spot:1.5,2.5,1.5,-0.5,-1,-0.5,12,15,30', '--light', 'point:-1,1,1,3@1,0.6,0.3'],
      // Measured 56.3 dB; with the shadow lookups off 38.2, which the general bound would pass.
      psnrMin: 50
    },
    {name: 'morph_cube', model: sample('morph_cube'), args: ['--morph', '0.8', '--camera', '40,-25,5']},
    {name: 'instanced_grid', model: sample('instanced_grid'), args: ['--env', venv], psnrMin: 30},
    {name: 'instanced_grid_close', model: sample('instanced_grid'), args: ['--camera', '10,-60,4']},
    {
      name: 'area_light',
      model: sample('area_light'),
      // Both cast: the rect light's perspective tile beside the sun's in the depth atlas.
      args: ['--env', venv, '--ltc', ltc, '--light', 'rect:0,1.2,1.5,0,0.3,0,1,0,0,8,shadow', '--light', 'dir:0.4,-1,-0.5,1.5,shadow'],
      psnrMin: 55  // measured 59.7 dB; with the shadow lookups off 50.0
    },
    {name: 'hierarchy', model: sample('hierarchy'), args: []},
    // A close orbit: the sun's 4 cascades (fitted clip planes, far / near > 8^3) and the spot's tile.
    // Measured 62.0 dB; with the shadow lookups off 58.6.
    {
      name: 'shadow_cascades',
      model: sample('shadow'),
      args: ['--camera', '30,-10,0.6', '--light', 'dir:0.3,-1,-0.4,2', '--light', 'spot:1.5,2.5,1.5,-0.5,-1,-0.5,12,15,30'],
      psnrMin: 60
    },
    // Both atlases: a casting point light's six faces (the RGBA8 distance atlas) and the sun's depth
    // tile. Measured 59.9 dB; with the point light's shadow left out of the EGL frame 32.2.
    {
      name: 'point_shadow',
      model: sample('shadow'),
      args: ['--camera', '30,-35,5', '--light', 'point:1.2,1.6,0.8,12,shadow', '--light', 'dir:-0.5,-1,0.3,1,shadow'],
      psnrMin: 50
    },
    // --debug: the depth + normal prepass (measured 48.4 and 42.9 dB: silhouette pixels, black
    // background against a face, are most of the difference).
    {name: 'debug_depth', model: sample('mixed_materials'), args: ['--debug', 'depth']},
    {name: 'debug_normals', model: sample('mixed_materials'), args: ['--debug', 'normals']},
    {name: 'shadow_fog', model: sample('shadow'), args: ['--camera', '20,-25,5', '--fog', 'exp2,0.6,0.65,0.7,0,1,0.25']},
    {name: 'shadow_turntable', model: sample('shadow'), args: ['--turntable', '4', '--camera', '0,-30,4'], size: '48x48'},
  ];
}

/** The corpus's glTF models (plain glTF or GLB variants), compiled; [] with a reason when absent. */
export function corpusModels(corpus) {
  const models = path.join(corpus, 'models');
  if (!existsSync(models)) return {models: [], reason: `${models} is absent`};
  const out = [];
  const walk = (dir) => {
    for (const e of readdirSync(dir, {withFileTypes: true})) {
      const p = path.join(dir, e.name);
      if (e.isDirectory())
        walk(p);
      else if (/\.(gltf|glb)$/.test(e.name))
        out.push(p);
    }
  };
  walk(models);
  return {models: out.sort()};
}

/** vpreview's options for `args` as its WebGL2 backend hands them over (the same parsing). */
export function webglConfig(t, work, model, args, size = '128x128') {
  const capture = path.join(work, 'capture-config.sh');
  if (!existsSync(capture)) {
    writeFileSync(capture, '#!/bin/sh\ncp "$2" "$VERVE_CAPTURE_TO"\n');
    chmodSync(capture, 0o755);
  }
  const to = path.join(work, 'captured.json');
  execFileSync(
      t.vpreview, [model, ...args, '--size', size, '--backend', 'webgl2', '--stream', '-o', path.join(work, 'unused.png')],
      {env: {...process.env, VERVE_NODE: capture, VERVE_CAPTURE_TO: to}, stdio: 'pipe'});
  return JSON.parse(readFileSync(to, 'utf8'));
}

/** The EGL backend's stream and image of the same options. */
export function eglRender(t, work, name, model, args, size = '128x128') {
  const png = path.join(work, `${name}.egl.png`);
  const stream =
      execFileSync(t.vpreview, [model, ...args, '--size', size, '--stream', '-o', png], {encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe']});
  return {stream, png};
}

export function ensureDir(d) {
  mkdirSync(d, {recursive: true});
  return d;
}

/**
 * The GPU bytes the renderers' upload holds (docs/runtime.md, "GPU memory"), counted from
 * vinspect --json's records rather than from the upload: each texture and submesh that stores
 * its own data (vmesh 1.2 sharing ones take their owner's), the morph atlas at 8 bytes a texel
 * for rgba16f and the coded int16-meshopt (its codes), 16 for rgba32f.
 */
export function expectedGpuBytes(t, model) {
  const j = JSON.parse(execFileSync(t.vinspect, ['--json', model], {encoding: 'utf8', maxBuffer: 1 << 26}));
  const own = j.submeshes.filter((s) => s.geometry_source === null);
  const vertex = own.reduce((n, s) => n + s.vertex_count * Object.values(s.geometry.streams).reduce((k, st) => k + st.stride, 0), 0);
  const index = own.reduce((n, s) => n + s.index_count * (s.index_type === 'u16' ? 2 : 4), 0);
  const textures = (j.textures ?? []).filter((x) => x.shares_data_of === null).reduce((n, x) => n + x.bytes, 0);
  const m = j.morph;
  const morphAtlas = m ? m.atlas_width * m.atlas_height * (m.encoding === 'rgba32f' ? 16 : 8) : 0;
  const instances = j.gpu_bytes.instances;
  return {vertex, index, textures, morphAtlas, instances, total: vertex + index + textures + morphAtlas + instances};
}
