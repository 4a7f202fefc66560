// The stream the web library builds in node (no browser, no GL) is `vpreview --stream`'s byte for
// byte, SHADOW_PASS lines included, for every sample scene under lighting that exercises the
// shadow plan: the default lights, explicit orbits (clip planes fitted to the scene, the sun's
// cascades), `,shadow` markers on every light kind (point faces, rect and extra directional
// tiles). ctest: web_reader_tests (label web).
import assert from 'node:assert/strict';
import {execFileSync} from 'node:child_process';
import {readdirSync, readFileSync} from 'node:fs';
import path from 'node:path';
import test from 'node:test';

import {buildStream, dump} from '../src/draw_stream.js';
import {constantEnvironment} from '../src/environment.js';
import {frameView, resolveFrame} from '../src/frame.js';
import {readVenv} from '../src/venv.js';
import {readVmesh} from '../src/vmesh.js';

import {compile, ensureDir, lighting, tools, webglConfig} from './scenes.mjs';

const t = tools(process.env.VERVE_BIN);
const work = ensureDir(path.join(process.env.VERVE_WORK_DIR, 'stream_parity'));
const samples = path.join(process.env.VERVE_SOURCE_DIR, 'sample-inputs');
const {venv, ltc} = lighting(t, work);

const lightSets = [
  [],
  ['--camera', '30,-25,2.5'],
  ['--camera', '200,-10,9', '--size', '160x90'],
  ['--camera', '-45,-70,1.2', '--light', 'dir:0.3,-1,-0.4,2', '--light', 'spot:1.5,2.5,1.5,-0.5,-1,-0.5,12,15,30'],
  [
    '--light', 'dir:0.3,-1,-0.4,2,shadow', '--light', 'dir:-1,-1,0,1,shadow', '--light', 'point:-1,1,1,3,shadow@1,0.6,0.3', '--light',
    'point:1,1,-1,3,4,shadow', '--light', 'spot:1.5,2.5,1.5,-0.5,-1,-0.5,12,15,30'
  ],
  ['--env', venv, '--ltc', ltc, '--light', 'rect:0,1.2,1.5,0,0.3,0,1,0,0,8,shadow', '--light', 'spot:0,3,0,0,-1,0,5,10,20,6,shadow'],
  ['--camera', '90,-5,6', '--light', 'point:0,0.5,0,3', '--light', 'point:0,2,0,3,shadow'],
  // Close orbits: far / near > 8 inside the scene, so the sun gets 2 to 4 cascades, each culled.
  ['--camera', '30,-10,0.6'],
  ['--camera', '45,-20,1.5', '--size', '200x100', '--light', 'dir:-0.2,-1,0.3,2', '--light', 'spot:0,2,1,0,-1,-0.2,8,20,35'],
];

// Every set on shadow.gltf (it has casters and receivers); on the other scenes
// a close orbit with cascades (the browser tests compare their default streams; each EGL run
// costs ~0.7 s of CPU and CI's budget is tight).
const everySet = 'shadow.gltf', someSets = [7];
const sizeOf = (args) => (args.includes('--size') ? args[args.indexOf('--size') + 1] : '128x128');
const withoutSize = (args) => {
  const at = args.indexOf('--size');
  return at < 0 ? args : args.filter((_, i) => i !== at && i !== at + 1);
};
// vpreview's own parsing of each set, captured once (the options do not depend on the model).
const configs = new Map();
const configFor = (k, model) => {
  if (!configs.has(k)) configs.set(k, webglConfig(t, work, model, withoutSize(lightSets[k]), sizeOf(lightSets[k])));
  return configs.get(k);
};

const models = readdirSync(samples).filter((n) => /\.(gltf|glb)$/.test(n)).sort();
for (const name of models) {
  const model = compile(t, path.join(samples, name), path.join(work, name.replace(/\.(gltf|glb)$/, '.vmesh')));
  const mesh = readVmesh(new Uint8Array(readFileSync(model)));
  lightSets.forEach((args, k) => {
    if (name !== everySet && !someSets.includes(k)) return;
    test(`${name} #${k}: the web stream is vpreview --stream's`, () => {
      const egl = execFileSync(
          t.vpreview, [model, ...withoutSize(args), '--size', sizeOf(args), '--stream'], {encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe']});
      const config = configFor(k, model);
      const frame = resolveFrame(mesh, config);
      const env = config.env ? readVenv(new Uint8Array(readFileSync(config.env))) : constantEnvironment(0.5);
      const stream = buildStream({
        mesh,
        lights: frame.lights,
        iblLevels: env.levels.length,
        cull: frame.cull,
        camera: frame.camera,
        aspect: frame.aspect,
        shadowTileSize: frame.shadowMapSize,
        maxCascades: frame.maxCascades,
        ...frameView(frame),
      });
      assert.equal(dump(stream, mesh), egl);
    });
  });
}
