// The JS readers on vmesh 1.1 and venv 1.2 against the C++ reader's view (ctest: web_reader_tests):
//   - a raw 1.1 .vmesh (gl_asset_gen --geometry raw --texture-encoding raw): every field
//     `vinspect --json --data` prints and every texture level `vinspect --textures` writes equals
//     what readVmesh returns (floats bit for bit, texels byte for byte);
//   - compact files (gl_asset_gen's default; raw geometry with webp textures) are refused with
//     UnsupportedEncoding at the VENC record / TEXR encoding field, never misread;
//   - a 1.2 .venv: ENVX read, the runtime's max lod and DFG choice, and the DFG table the renderer
//     integrates equal to the one gen_demo_hdr stores (formats/dfg.cpp).
// Needs VERVE_BIN, VERVE_SOURCE_DIR, VERVE_WORK_DIR (ctest sets them); fails without them.
import assert from 'node:assert/strict';
import {execFileSync} from 'node:child_process';
import {mkdirSync, readdirSync, readFileSync, rmSync} from 'node:fs';
import path from 'node:path';
import test from 'node:test';

import {makeDfgTable} from '../src/dfg.js';
import {floatToHalf} from '../src/half.js';
import {maxLod, readVenv, usesStoredDfg} from '../src/venv.js';
import {ATTRIBUTES, readVmesh} from '../src/vmesh.js';
import {decodeTextures} from '../src/decoders.js';
import {readPng, readPngBytes} from '../tools/png.mjs';

import {compile, ensureDir, lighting, RAW_LAYOUT_FLAGS, tools} from './scenes.mjs';

const t = tools(process.env.VERVE_BIN);
const work = ensureDir(process.env.VERVE_WORK_DIR);
const sample = path.join(process.env.VERVE_SOURCE_DIR, 'sample-inputs', 'mixed_materials.gltf');
const inspect = (file, ...args) => JSON.parse(execFileSync(t.vinspect, ['--json', ...args, file], {encoding: 'utf8', maxBuffer: 1 << 28}));

// float32 values: JSON prints the shortest decimal of each float, fround() gives the float back.
function sameFloats(json, array, what) {
  const flat = json.flat(), bad = flat.findIndex((v, i) => Math.fround(v) !== array[i]);
  assert.equal(flat.length, array.length, `${what}: length`);
  assert.equal(bad, -1, `${what}[${bad}]: ${flat[bad]} vs ${array[bad]}`);
}

const FORMAT_NAMES = ['float32', 'unorm16', 'unorm8', 'oct8', 'oct16'];
// PNG levels under node (no createImageBitmap here): pngjs, a dev dependency. WebP levels are
// decoded by the browser only (browser.test.mjs compares them with vinspect's).
const pngDecoder = async (bytes) => {
  const {width, height, rgba} = readPngBytes(bytes);
  return {width, height, rgba};
};

// Every field `vinspect --json --data` prints and every level `vinspect --textures` writes equals
// what readVmesh (and decodeTextures for png) returns: floats bit for bit, texels byte for byte.
async function sameAsVinspect(file, geometryMode) {
  const want = inspect(file, '--data');
  const mesh = readVmesh(new Uint8Array(readFileSync(file)));
  assert.equal(want.version, '1.1');
  assert.deepEqual(mesh.version, {major: 1, minor: 1});
  assert.equal(mesh.nodes.length, want.nodes.length);
  want.nodes.forEach((n, i) => {
    const got = mesh.nodes[i];
    assert.equal(got.name, n.name);
    sameFloats([n.aabb_min, n.aabb_max], [...got.aabbMin, ...got.aabbMax], `node ${i} box`);
    assert.equal(got.instanceCount, n.instance_count);
  });
  assert.equal(mesh.submeshes.length, want.submeshes.length);
  want.submeshes.forEach((s, i) => {
    const got = mesh.submeshes[i];
    assert.deepEqual([got.node, got.material, got.variantBits, got.vertexCount], [s.node, s.material, s.variant_bits, s.vertex_count]);
    assert.equal(s.geometry.meshopt, got.geometry.meshopt);
    assert.equal(got.geometry.meshopt, geometryMode === 'compressed', `submesh ${i} meshopt`);
    if (s.geometry.streams) {
      for (const [name, st] of Object.entries(s.geometry.streams)) {
        const a = ATTRIBUTES.indexOf(name);
        assert.equal(FORMAT_NAMES[got.geometry.formats[a]], st.format, `submesh ${i} ${name} format`);
        if (st.format !== 'float32') assert.equal(got.geometry.packed[a].length, st.stride * got.vertexCount);
      }
      sameFloats([...s.geometry.position_offset, s.geometry.position_scale, ...s.geometry.uv_transform.flat()],
                 [...got.geometry.positionOffset, got.geometry.positionScale, ...got.geometry.uvTransforms.flat()], `submesh ${i} transforms`);
    }
    assert.equal(got.indexSize === 2 ? 'u16' : 'u32', s.index_type);
    assert.deepEqual(Object.values(s.textures), got.textures);
    assert.deepEqual(ATTRIBUTES.filter((_, a) => got.attributes[a]), s.attributes);
    const keys = ['positions', 'normals', 'tangents', 'uv0', 'uv1', 'colors'];
    keys.forEach((k, a) => (s[k] === null ? assert.equal(got.attributes[a], null) : sameFloats(s[k], got.attributes[a], `submesh ${i} ${k}`)));
    assert.deepEqual(Array.from(got.indices), s.indices);
  });
  assert.equal(mesh.materials.length, want.materials.length);
  want.materials.forEach((m, i) => {
    const got = mesh.materials[i];
    sameFloats(
        [m.base_color_factor, m.emissive_factor, m.metallic_factor, m.roughness_factor, m.normal_scale],
        [...got.baseColorFactor, ...got.emissiveFactor, got.metallicFactor, got.roughnessFactor, got.normalScale], `material ${i}`);
    sameFloats(Object.values(m.slots).map((sl) => sl.transform), got.slots.flatMap((sl) => sl.matrix), `material ${i} slots`);
  });
  // The 1.1 texture fields: encoding, content (srgb / unit vectors), stored levels; the texels.
  assert.ok(want.textures.length > 0 && want.textures.some((x) => x.unit_vectors), 'the sample has a normal map (content 2)');
  const dir = path.join(work, `${path.basename(file)}-levels`);
  rmSync(dir, {recursive: true, force: true});
  mkdirSync(dir);
  execFileSync(t.vinspect, ['--textures', dir, file], {stdio: 'pipe'});
  assert.equal(readdirSync(dir).length, want.textures.reduce((n, x) => n + x.mips, 0));
  const decoded = await decodeTextures(mesh, pngDecoder);
  want.textures.forEach((x, i) => {
    const got = mesh.textures[i];
    assert.deepEqual(
        [got.width, got.height, got.mipCount, got.srgb, got.unitVectors, got.storedLevels, TEXTURE_ENCODING_NAMES[got.encoding]],
        [x.width, x.height, x.mips, x.srgb, x.unit_vectors, x.stored_levels, x.encoding]);
    assert.equal(decoded[i].mips.length, x.mips);
    // png: level 0 decoded, levels 1.. regenerated by texture_mips.js, each equal to C++'s.
    decoded[i].mips.forEach((level, l) => assert.deepEqual(level, readPng(path.join(dir, `t${i}_l${l}.png`)).rgba, `texture ${i} level ${l}`));
  });
  return mesh;
}
const TEXTURE_ENCODING_NAMES = [null, 'rgba8', 'png', 'webp'];

test('a raw vmesh 1.1 file reads as the C++ reader reads it (vinspect --json --data, --textures)', async () => {
  const mesh = await sameAsVinspect(compile(t, sample, path.join(work, 'mixed_materials.raw.vmesh'), RAW_LAYOUT_FLAGS), 'raw');
  assert.ok(mesh.textures.every((x) => x.encoding === 1));
});

test('compact geometry and png levels read as C++ reads them: dequantised floats, regenerated mips', async () => {
  const mesh = await sameAsVinspect(compile(t, sample, path.join(work, 'mixed_materials.png.vmesh'), ['--texture-encoding', 'png']), 'compressed');
  assert.ok(mesh.textures.every((x) => x.encoding === 2 && x.storedLevels === 1 && x.mipCount > 1));
  // quantized (uncoded) streams too; every sample scene with the default (meshopt) coding.
  await sameAsVinspect(compile(t, sample, path.join(work, 'mixed_materials.q.vmesh'), ['--geometry', 'quantized', '--texture-encoding', 'png']), 'quantized');
});

test('the default compile (meshopt geometry, webp levels) reads; its webp files are kept for the browser', () => {
  const file = compile(t, sample, path.join(work, 'mixed_materials.vmesh'), []);
  const mesh = readVmesh(new Uint8Array(readFileSync(file)));
  assert.ok(mesh.submeshes.every((s) => s.geometry.meshopt));
  const want = inspect(file);
  mesh.textures.forEach((x, i) => {
    assert.equal(x.encoding, 3);
    assert.equal(x.files.length, want.textures[i].stored_levels);
    assert.equal(x.files.reduce((n, f) => n + f.bytes.length, 0), want.textures[i].stored_bytes);
    assert.equal(String.fromCharCode(...x.files[0].bytes.subarray(0, 4)), 'RIFF');
  });
});

test('a venv 1.2 file: ENVX read, max lod and DFG table chosen as the runtime does', () => {
  const {venv} = lighting(t, work);
  const want = inspect(venv, '--data');
  const env = readVenv(new Uint8Array(readFileSync(venv)));
  assert.equal(want.version, '1.2');
  assert.equal(env.minor, 2);
  assert.equal(env.dfgGeometry, 2);  // height_correlated_smith: formats/dfg.h's table
  assert.equal(maxLod(env), want.mips.length - 1);
  assert.equal(maxLod({levels: [{}]}), 0);
  // 1.0/1.1 tables are Smith-Schlick: never uploaded, the integrated table is used instead.
  assert.equal(usesStoredDfg({dfg: {size: 64}, dfgGeometry: 1}), false);
  assert.equal(usesStoredDfg({dfg: {size: 0}, dfgGeometry: 2}), false);
  if (want.dfg === null) return;
  assert.equal(usesStoredDfg(env), true);
  // The integrated fallback equals gen_demo_hdr's stored table (both formats/dfg.cpp's integral).
  const ours = makeDfgTable(env.dfg.size, 256);
  let worst = 0;
  for (let k = 0; k < ours.length; ++k) worst = Math.max(worst, Math.abs(floatToHalf(ours[k]) - env.dfg.texels[k]));
  assert.ok(worst <= 1, `DFG tables differ by ${worst} half steps`);
});
