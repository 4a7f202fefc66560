// vpreview --backend webgl2 end to end (ctest: web_vpreview_backend_test, label browser): the
// command line, the JSON hand-over, the node driver, the PNG written, the stream and pick lines
// printed as the EGL backend prints them, and a damaged file's diagnostic and exit code. The model
// is gl_asset_gen's default compile (meshopt-coded compact geometry).
import assert from 'node:assert/strict';
import {spawnSync} from 'node:child_process';
import {readFileSync, writeFileSync} from 'node:fs';
import path from 'node:path';
import test from 'node:test';

import {psnr, readPng} from '../tools/png.mjs';

import {compile, ensureDir, tools} from './scenes.mjs';

const t = tools(process.env.VERVE_BIN);
const work = ensureDir(process.env.VERVE_WORK_DIR);
const model = compile(t, path.join(process.env.VERVE_SOURCE_DIR, 'sample-inputs', 'morph_cube.gltf'), path.join(work, 'morph_cube.vmesh'));
const vpreview = (args) => spawnSync(t.vpreview, args, {encoding: 'utf8'});

test('webgl2 and egl print the same stream and pick, and render the same frame', () => {
  const args = [model, '--size', '96x64', '--morph', '0.6', '--stream', '--pick', '48,32'];
  const egl = vpreview([...args, '-o', path.join(work, 'egl.png')]);
  const web = vpreview([...args, '--backend', 'webgl2', '-o', path.join(work, 'webgl2.png')]);
  assert.equal(egl.status, 0, egl.stderr);
  assert.equal(web.status, 0, web.stderr);
  assert.equal(web.stdout, egl.stdout);
  assert.match(web.stdout, /pick 48,32: node 0 /);
  const a = readPng(path.join(work, 'egl.png')), b = readPng(path.join(work, 'webgl2.png'));
  assert.equal(b.width, 96);
  assert.equal(b.height, 64);
  assert.ok(psnr(a, b) >= 38, `PSNR ${psnr(a, b)}`);
});

test('a damaged model: the same diagnostic and exit code 1 from both backends', () => {
  const bytes = readFileSync(model);
  bytes[bytes.length >> 1] ^= 0x10;
  const bad = path.join(work, 'damaged.vmesh');
  writeFileSync(bad, bytes);
  const egl = vpreview([bad, '-o', path.join(work, 'x.png')]);
  const web = vpreview([bad, '--backend', 'webgl2', '-o', path.join(work, 'x.png')]);
  assert.equal(egl.status, 1);
  assert.equal(web.status, 1);
  assert.equal(web.stderr, egl.stderr);
});

test('an unknown backend is a command-line error', () => {
  const r = vpreview([model, '--backend', 'vulkan', '-o', path.join(work, 'x.png')]);
  assert.equal(r.status, 2);
});
