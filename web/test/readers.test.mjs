// Unit tests of the JavaScript readers under node's test runner (ctest: web_reader_tests).
//   - xxh64 against the C++ library's output (xxh64_vectors.json, from libxxhash) and the
//     checksums the C++ writers stored in every file;
//   - every damaged variant of compiled files (mutations.js) fails with the code and byte offset
//     `vinspect --verify` prints for it, and valid files read.
// Inputs from the environment (ctest sets them): VERVE_BIN (the built tools: the files are
// compiled from sample-inputs/ into VERVE_WORK_DIR), VERVE_SOURCE_DIR; or VERVE_VINSPECT and
// VERVE_TEST_FILES (':'-separated) for other files. Without them only the self-contained tests run.
import assert from 'node:assert/strict';
import {execFileSync} from 'node:child_process';
import {mkdtempSync, readFileSync, rmSync, writeFileSync} from 'node:fs';
import {tmpdir} from 'node:os';
import path from 'node:path';
import test from 'node:test';
import {fileURLToPath} from 'node:url';

import {decodeTextures} from '../src/decoders.js';
import {FormatError} from '../src/errors.js';
import {readAny} from '../src/read_any.js';
import {xxh64} from '../src/xxh64.js';
import {readPngBytes} from '../tools/png.mjs';

import {chunksOf, mutations, webpFilesByLayout, webpHeaderMutations} from './mutations.js';
import {compile, ensureDir, lighting, RAW_LAYOUT_FLAGS, sharedTextureSample, tools, verifyAllWithVinspect, webpLayoutsSample} from './scenes.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));

test('xxh64 matches libxxhash on lengths 0..300 (every tail path)', () => {
  const vectors = JSON.parse(readFileSync(path.join(here, 'xxh64_vectors.json'), 'utf8'));
  const bytes = new Uint8Array(301);
  let s = 12345;
  for (let i = 0; i < 300; ++i) {
    s = (Math.imul(s, 1103515245) + 12345) >>> 0;
    bytes[i] = (s >>> 16) & 255;
  }
  const unaligned = new Uint8Array(302);
  unaligned.set(bytes, 1);
  for (const v of vectors) {
    assert.equal(xxh64(bytes.subarray(0, v.length)).toString(16).padStart(16, '0'), v.xxh64, `length ${v.length}`);
    assert.equal(xxh64(unaligned.subarray(1, 1 + v.length)).toString(16).padStart(16, '0'), v.xxh64, `unaligned length ${v.length}`);
  }
  assert.equal(xxh64(new TextEncoder().encode('abc')), 0x44bc2cf5ad770999n);
});

test('a tiny non-file fails with Truncated / BadMagic', () => {
  assert.throws(() => readAny(new Uint8Array(2), 'x.vmesh'), (e) => e instanceof FormatError && e.code === 'Truncated' && e.offset === 0);
  assert.throws(
      () => readAny(
          new TextEncoder().encode(
              'VMSX' +
              ' '.repeat(40)),
          'x.vmesh'),
      (e) => e.code === 'BadMagic' && e.offset === 0);
});

let vinspect = process.env.VERVE_VINSPECT;
let webpLayouts = null;  // a .vmesh with a WebP file of each chunk layout (webpLayoutsSample)
const files = (process.env.VERVE_TEST_FILES ?? '').split(':').filter(Boolean);
if (process.env.VERVE_BIN) {
  const t = tools(process.env.VERVE_BIN);
  const work = ensureDir(process.env.VERVE_WORK_DIR);
  vinspect = t.vinspect;
  const {venv, ltc} = lighting(t, work);
  // The default (compact: VENC, meshopt) geometry; png levels where there are textures, which
  // node decodes (pngjs; webp only the browser, browser.test.mjs); one raw file.
  const sample = (name) => path.join(process.env.VERVE_SOURCE_DIR, 'sample-inputs', `${name}.gltf`);
  files.push(compile(t, sample('mixed_materials'), path.join(work, 'mixed_materials.png.vmesh'), ['--texture-encoding', 'png']));
  for (const name of ['morph_cube', 'instanced_grid']) files.push(compile(t, sample(name), path.join(work, `${name}.vmesh`)));
  files.push(compile(t, sample('mixed_materials'), path.join(work, 'mixed_materials.raw.vmesh'), RAW_LAYOUT_FLAGS));
  // vmesh 1.2: its last texture shares the first's data (mutations.js damages the last TEXR record too).
  files.push(compile(t, sharedTextureSample(process.env.VERVE_SOURCE_DIR, work), path.join(work, 'shared.png.vmesh'), ['--texture-encoding', 'png', '--keep-nodes']));
  files.push(venv, ltc);
  webpLayouts = compile(t, webpLayoutsSample(process.env.VERVE_SOURCE_DIR, work), path.join(work, 'webp_layouts.vmesh'));
}

// The sampled sweep above damages one field of the first WebP file; here every chunk-header field
// of a file of each layout, at each bound (mutations.js, webpHeaderMutations). Node has no WebP
// decoder: a case the header checks pass and libwebp's decode refuses (BadValue at the file's
// first byte) is left to the browser suite, which decodes the same cases (browser.test.mjs).
test('webp chunk headers: every field at each bound fails as vinspect --verify says', {skip: webpLayouts ? false : 'VERVE_BIN not set'}, () => {
  const good = new Uint8Array(readFileSync(webpLayouts));
  assert.deepEqual(webpFilesByLayout(good).map((f) => f.layout).sort(), ['VP8 ', 'VP8L', 'VP8X ALPH VP8 ']);
  const cases = webpHeaderMutations(good);
  const dir = mkdtempSync(path.join(tmpdir(), 'verve-webp-'));
  let decodeOnly = 0;
  try {
    const expected = verifyAllWithVinspect(vinspect, cases, dir, '.vmesh');
    cases.forEach((m, i) => {
      let got = {code: 'ok'};
      try {
        readAny(m.bytes, 'webp_layouts.vmesh');
      } catch (e) {
        if (!(e instanceof FormatError)) throw e;
        got = {code: e.code, offset: e.offset};
      }
      if (got.code === 'ok' && expected[i].code === 'BadValue' && expected[i].offset === m.webpAt) ++decodeOnly;
      else assert.deepEqual(got, expected[i], m.name);
    });
  } finally {
    rmSync(dir, {recursive: true, force: true});
  }
  assert.ok(cases.length > 200, `only ${cases.length} cases`);
  assert.ok(decodeOnly < cases.length / 10, `${decodeOnly} of ${cases.length} cases left to the decoder`);
});

for (const file of files) {
  test(`${path.basename(file)}: stored checksums equal xxh64 of each chunk, the file reads`, () => {
    const bytes = new Uint8Array(readFileSync(file));
    const dv = new DataView(bytes.buffer);
    for (const c of chunksOf(bytes)) assert.equal(xxh64(bytes.subarray(c.offset, c.offset + c.size)), dv.getBigUint64(c.entryAt + 24, true), c.type);
    readAny(bytes, file);
  });
  test(`${path.basename(file)}: damaged variants fail like vinspect --verify`, {skip: vinspect ? false : 'VERVE_VINSPECT not set'}, async () => {
    const dir = mkdtempSync(path.join(tmpdir(), 'verve-web-'));
    const ext = path.extname(file);
    let checked = 0;
    try {
      const cases = mutations(new Uint8Array(readFileSync(file)));
      const expected = verifyAllWithVinspect(vinspect, cases, dir, ext);
      for (const [i, m] of cases.entries()) {
        const want = expected[i];
        let got = {code: 'ok'};
        try {
          const read = readAny(m.bytes, file);
          // As vinspect, the png levels decoded too (pngjs here; the browser: createImageBitmap).
          if (read.kind === 'vmesh') await decodeTextures(read.model, async (bytes) => readPngBytes(bytes));
        } catch (e) {
          if (!(e instanceof FormatError)) throw e;
          got = {code: e.code, offset: e.offset};
        }
        assert.deepEqual(got, want, `${m.name}`);
        ++checked;
      }
    } finally {
      rmSync(dir, {recursive: true, force: true});
    }
    assert.ok(checked > 20, `only ${checked} cases`);
  });
}
