// The browser tests (ctest label browser): one headless Chromium for the whole run.
//   - every sample-inputs scene (with lights, morphs, cameras that exercise it) and every corpus
//     model gl_asset_gen compiles, at its defaults (compact geometry, WebP/PNG textures): the
//     stream the JavaScript builds is vpreview --stream's, byte for byte, and the WebGL2 frame
//     agrees with the EGL one within PSNR_MIN dB (128x128; a few scenes have their own floor);
//   - damaged .vmesh, .venv and ltc.bin files fail in the browser with vinspect --verify's codes
//     (60 of each file's variants, spread over all kinds; node's readers.test.mjs checks them all),
//     and every WebP chunk-header field of a file of each layout at each bound, decoded here;
//   - a file of ~5500 records sharing one submesh's geometry under another position offset, one
//     past the 4 GiB bound on the positions C++ decodes again: refused as in C++
//     (kMaxSharedDecodedBytes) without decoding the shared geometry again;
//   - a context loss forced with WEBGL_lose_context: the next frame equals the one before;
//   - the GPU bytes each upload holds (coded morph atlases as codes, 1.2 shared data once) against
//     a count from vinspect --json's records.
// Environment (ctest sets it): VERVE_BIN, VERVE_SOURCE_DIR, VERVE_CORPUS_DIR, VERVE_WORK_DIR,
// VERVE_SHADERS; VERVE_WRITE_WEB_PNG=1 keeps the WebGL2 images beside the EGL ones.
// scripts/bench/web renders the same models at 256x256 and times them.
import assert from 'node:assert/strict';
import {execFileSync, spawnSync} from 'node:child_process';
import {mkdtempSync, readFileSync, rmSync, writeFileSync} from 'node:fs';
import path from 'node:path';
import test, {after, before} from 'node:test';

import {launchBrowser, openRenderPage} from '../tools/browser.mjs';
import {previewInPage} from '../tools/page_preview.mjs';
import {psnr, readPng, writePng} from '../tools/png.mjs';
import {startServer} from '../tools/server.mjs';

import {readAny} from '../src/read_any.js';

import {chunksOf, mutations, rehash, repeatLastSharingSubmesh, sharingRecordsWithinBound, webpHeaderMutations} from './mutations.js';
import {compile, corpusModels, eglRender, ensureDir, expectedGpuBytes, lighting, sampleCases, sharedGridSample, tools, verifyAllWithVinspect, webglConfig, webpLayoutsSample} from './scenes.mjs';

// Measured on SwiftShader against Mesa llvmpipe, 128x128 (docs/web.md, "Agreement"): 39..62 dB,
// except the 256 small cubes of instanced_grid at a distance (33.5 dB: the two rasterisers' edge
// coverage differs on every cube edge) and three corpus models (CORPUS_PSNR_MIN), with floors of
// their own. A shading difference (a wrong
// uniform, a missing map, a wrong colour space) costs far more than these margins.
export const PSNR_MIN = 38;
// Corpus models under PSNR_MIN at 128x128 (measured 2026-12-23; all are over 40 dB at 256x256 but
// the first, scripts/bench/web): 24_gpu_instancing (26.1 dB) for the same reason as
// instanced_grid, many instances a few pixels wide whose edges the two rasterisers cover
// differently; NormalTangentTest (37.8) and TextureSettingsTest (37.0), whose high-frequency
// textures (text, checkers) are minified there, where SwiftShader's and llvmpipe's mip-level
// selection differ slightly. The streams are identical for every model.
const CORPUS_PSNR_MIN = new Map([
  ['blender_24_gpu_instancing.gltf', 24],
  ['khronos_NormalTangentTest.glb', 35],
  ['khronos_TextureSettingsTest.glb', 35],
]);

const env = (name) => {
  const v = process.env[name];
  if (!v) throw new Error(`${name} is not set (ctest sets it; see web/README.md)`);
  return v;
};
const t = tools(env('VERVE_BIN'));
const work = ensureDir(env('VERVE_WORK_DIR'));
const files = new Map();
let server, browser, page, errors;

before(async () => {
  server = await startServer({shaders: env('VERVE_SHADERS'), files});
  browser = await launchBrowser();
  ({page, errors} = await openRenderPage(browser, server.url));
});
after(async () => {
  await browser?.close();
  await server?.close();
});

const lights = lighting(t, work);
const cases = sampleCases(t, env('VERVE_SOURCE_DIR'), work, lights);
const corpus = corpusModels(env('VERVE_CORPUS_DIR'));
if (corpus.reason) console.log(`# skipped the corpus models: ${corpus.reason}`);
for (const gltf of corpus.models) {
  // "khronos_DamagedHelmet.gltf": the corpus folder and the file name (a file name of its own).
  const folder = path.relative(path.join(env('VERVE_CORPUS_DIR'), 'models'), gltf).split(path.sep)[0];
  const name = `${folder}_${path.basename(gltf)}`;
  const model = path.join(work, name + '.vmesh');
  // The default (compact) compile, as gl_asset_gen writes it. A model it refuses (the corpus lacks
  // the negative-scale models' textures) is the conformance test's to judge, not this one's.
  const run = spawnSync(t.gl_asset_gen, [gltf, '-o', model], {encoding: 'utf8'});
  if (run.status !== 0) {
    console.log(`# not rendered: ${name}, which gl_asset_gen refuses: ${run.stderr.trim().split('\n').pop()}`);
    continue;
  }
  cases.push({name, model, args: ['--env', lights.venv], psnrMin: CORPUS_PSNR_MIN.get(name)});
}
const measured = [];

for (const c of cases) {
  test(`${c.name}: WebGL2 stream and frame match the EGL backend`, async () => {
    const egl = eglRender(t, work, c.name, c.model, c.args, c.size);
    const out = await previewInPage(page, files, webglConfig(t, work, c.model, c.args, c.size));
    assert.equal(out.error, undefined, JSON.stringify(out.error));
    assert.equal(out.stream, egl.stream);
    // The compact uploads: coded morph codes, vmesh 1.2 shared textures and geometry once.
    assert.deepEqual(out.timings.gpuBytes, expectedGpuBytes(t, c.model));
    const db = psnr(out.image, readPng(egl.png));
    measured.push(`${c.name} ${db.toFixed(1)}`);
    if (process.env.VERVE_WRITE_WEB_PNG) writePng(path.join(work, `${c.name}.webgl2.png`), out.image);
    const floor = c.psnrMin ?? PSNR_MIN;
    assert.ok(db >= floor, `PSNR ${db.toFixed(2)} dB < ${floor}`);
  });
}

test('option errors found after loading: the same code, message and exit code as EGL', async () => {
  const model = path.join(work, 'morph_cube.vmesh');
  for (const args of [['--morph', '1,2'], ['--morph', 'nothing=1'], ['--pick', '900,3'], ['--light', 'rect:0,1,0,1,0,0,0,1,0,3']]) {
    const egl = spawnSync(t.vpreview, [model, ...args, '--size', '128x128', '-o', path.join(work, 'error.png')], {encoding: 'utf8'});
    const out = await previewInPage(page, files, webglConfig(t, work, model, args));
    assert.ok(out.error, `no error for ${args.join(' ')}`);
    assert.equal(`vpreview: error[${out.error.code}]: ${out.error.message}\n`, egl.stderr);
    assert.equal(out.error.exit, egl.status);
  }
});

/** Reads (and decodes) each case ({bytes}) in the page: [{code, offset} or {code: 'ok'}]. */
const readDamagedInPage = (cases) =>
    page.evaluate(async (b64) => (await import('/test/browser_checks.js')).readDamaged(b64),
                  cases.map((m) => Buffer.from(m.bytes).toString('base64')));

test('damaged files fail in the browser with vinspect --verify codes and offsets', async () => {
  const dir = mkdtempSync(path.join(work, 'damaged-'));
  try {
    for (const file of [cases[0].model, lights.venv, lights.ltc, path.join(work, 'morph_cube.vmesh')]) {
      const every = mutations(new Uint8Array(readFileSync(file)));
      const all = every.filter((_, i) => i % Math.ceil(every.length / 60) === 0);
      const want = verifyAllWithVinspect(t.vinspect, all, dir, path.extname(file));
      const got = await readDamagedInPage(all);
      all.forEach((m, i) => assert.deepEqual(got[i], want[i], `${path.basename(file)}: ${m.name}`));
      assert.ok(all.length >= 40);
    }
  } finally {
    rmSync(dir, {recursive: true, force: true});
  }
});

// Whether a WebP file's chunks tile its RIFF exactly, as the container spec lays them out: the
// RIFF ends where the file does, the padded chunks end where the RIFF does, one VP8X at most.
function webpTilesExactly(b, at) {
  const dv = new DataView(b.buffer, b.byteOffset, b.byteLength), end = at + 8 + dv.getUint32(at + 4, true);
  let c = at + 12, vp8x = 0;
  for (; c + 8 <= end; c += 8 + dv.getUint32(c + 4, true) + (dv.getUint32(c + 4, true) & 1))
    vp8x += String.fromCharCode(...b.subarray(c, c + 4)) === 'VP8X';
  return c === end && vp8x <= 1;
}

// Node's readers test checks these cases up to the decode; here each is decoded too (Chromium's
// libwebp, through its demuxer), so a header the checks pass and the decoder refuses is compared
// as well. Known difference (docs/web.md, "png and webp levels"): C++'s WebPDecode also decodes a
// file whose chunks do not tile its RIFF exactly (a VP8/VP8L chunk or the RIFF a byte or two
// short, a second VP8X); Chromium refuses those (BadValue at the file's first byte here).
test('every WebP chunk-header field at each bound (not sampled) fails in the page as in vinspect --verify', async () => {
  const good = new Uint8Array(readFileSync(compile(t, webpLayoutsSample(env('VERVE_SOURCE_DIR'), work), path.join(work, 'webp_layouts.vmesh'))));
  const cases = webpHeaderMutations(good);
  const dir = mkdtempSync(path.join(work, 'webp-headers-'));
  try {
    const want = verifyAllWithVinspect(t.vinspect, cases, dir, '.vmesh');
    const got = await readDamagedInPage(cases);
    const stricter = (m, g, w) => w.code === 'ok' && g.code === 'BadValue' && g.offset === m.webpAt && !webpTilesExactly(m.bytes, m.webpAt);
    const differ = cases.map((m, i) => [m, got[i], want[i]]).filter(([, g, w]) => JSON.stringify(g) !== JSON.stringify(w));
    const unexplained = differ.filter((d) => !stricter(...d));
    assert.deepEqual(unexplained.map(([m, g, w]) => `${m.name}: page ${JSON.stringify(g)}, vinspect ${JSON.stringify(w)}`), []);
    measured.push(`webp header cases: ${cases.length}, ${differ.length} refused only by Chromium's stricter decoder`);
    assert.ok(cases.length > 200);
  } finally {
    rmSync(dir, {recursive: true, force: true});
  }
});

test('a file of many records sharing one large submesh: the one past the 4 GiB bound fails in the page as in C++', async () => {
  const good = new Uint8Array(readFileSync(compile(t, sharedGridSample(work), path.join(work, 'shared_grid.vmesh'), ['--keep-nodes'])));
  const over = repeatLastSharingSubmesh(good, 1 + sharingRecordsWithinBound(readAny(good).model.submeshes[0]));
  const subm = chunksOf(over).find((c) => c.type === 'SUBM');
  const [got] = await readDamagedInPage([{bytes: over}]);
  assert.deepEqual(got, {code: 'BadValue', offset: subm.offset + subm.size - 128 + 88});
});

test('webp levels decoded in the page equal those of the C++ decoder (vinspect --textures), mips regenerated', async () => {
  const file = path.join(work, 'mixed_materials.vmesh');
  files.set('levels.vmesh', file);
  const dir = mkdtempSync(path.join(work, 'levels-'));
  try {
    execFileSync(t.vinspect, ['--textures', dir, file], {stdio: 'pipe'});
    const got = await page.evaluate(async () => (await import('/test/browser_checks.js')).decodedLevels('/files/levels.vmesh'));
    let worst = 0, differing = 0, total = 0;
    got.forEach((mips, i) => mips.forEach((b64, l) => {
      const mine = Buffer.from(b64, 'base64'), theirs = readPng(path.join(dir, `t${i}_l${l}.png`)).rgba;
      assert.equal(mine.length, theirs.length, `texture ${i} level ${l} size`);
      for (let k = 0; k < mine.length; ++k) {
        const d = Math.abs(mine[k] - theirs[k]);
        worst = Math.max(worst, d);
        differing += d !== 0;
      }
      total += mine.length;
    }));
    measured.push(`webp levels: ${differing} of ${total} values differ, by at most ${worst}`);
    // Chromium decodes WebP with libwebp, as formats/ does: the same texels, the same mips.
    assert.equal(worst, 0);
  } finally {
    rmSync(dir, {recursive: true, force: true});
  }
});

test('a damaged webp level (behind valid checksums) fails in the page as in vinspect --verify', async () => {
  const good = new Uint8Array(readFileSync(path.join(work, 'mixed_materials.vmesh')));
  const texd = chunksOf(good).find((c) => c.type === 'TEXD');
  const bad = good.slice();
  bad[texd.offset + 16 + 8] ^= 0x20;  // the first file's 'WEBP' tag (after its 4-byte directory)
  rehash(bad);
  const where = path.join(work, 'bad-webp.vmesh');
  writeFileSync(where, bad);
  const v = spawnSync(t.vinspect, ['--verify', where], {encoding: 'utf8'});
  const m = /error\[(\w+)\]: byte (\d+)/.exec(v.stderr + v.stdout);
  assert.ok(m, v.stderr);
  const got = await readDamagedInPage([{bytes: bad}]);
  assert.deepEqual(got[0], {code: m[1], offset: Number(m[2])});
  assert.equal(got[0].offset, texd.offset + 16);
});

test('context loss: resources recreated from the record, the next frame is the same', async () => {
  files.set('loss.vmesh', path.join(work, 'mixed_materials.vmesh'));  // compact: packed streams, decoded webp
  const r = await page.evaluate(async () => (await import('/test/browser_checks.js')).contextLossRoundTrip('/files/loss.vmesh', window.verveShaders));
  assert.equal(r.lost, true);
  assert.equal(r.restoredEvents, 1);
  assert.equal(r.restores, 1);
  assert.ok(r.lit > 500, `only ${r.lit} pixels differ from the corner`);
  assert.equal(r.differing, 0);
  assert.equal(r.error, 0);
});

test('viewer page: ?src= renders, a click picks the node, a damaged file shows its diagnostic', async () => {
  files.set('viewer.vmesh', path.join(work, 'morph_cube.vmesh'));
  const damaged = readFileSync(path.join(work, 'morph_cube.vmesh'));
  damaged[damaged.length >> 1] ^= 1;
  writeFileSync(path.join(work, 'viewer-damaged.vmesh'), damaged);
  files.set('viewer-damaged.vmesh', path.join(work, 'viewer-damaged.vmesh'));
  const viewer = await browser.newPage({viewport: {width: 900, height: 600}});
  const viewerErrors = [];
  viewer.on('pageerror', (e) => viewerErrors.push(String(e)));
  try {
    await viewer.goto(`${server.url}/viewer/index.html?src=/files/viewer.vmesh`);
    await viewer.waitForFunction(() => document.getElementById('info').textContent.includes('1 nodes'), null, {timeout: 60000});
    // Morph controls exist for the cube's target; the centre of the view is the cube.
    assert.equal(await viewer.locator('#morphs input').count(), 1);
    const box = await viewer.locator('#view').boundingBox();
    await viewer.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
    await viewer.waitForFunction(() => document.getElementById('picks').textContent.startsWith('pick '), null, {timeout: 30000});
    assert.match(await viewer.locator('#picks').textContent(), /^pick 256,256: node 0 "/);
    await viewer.goto(`${server.url}/viewer/index.html?src=/files/viewer-damaged.vmesh`);
    await viewer.waitForFunction(() => !document.getElementById('errors-section').hidden, null, {timeout: 30000});
    assert.match(
        await viewer.locator('#errors').textContent(),
        /^\/files\/viewer-damaged\.vmesh: error\[BadChecksum\]: byte \d+: chunk \w+ does not match its checksum$/);
    assert.deepEqual(viewerErrors, []);
  } finally {
    await viewer.close();
  }
});

test('no page errors', () => {
  console.log(`# PSNR (dB): ${measured.join(', ')}`);
  assert.deepEqual(errors, []);
});
