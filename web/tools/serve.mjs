#!/usr/bin/env node
// scripts/serve-web [DIR] [--port N] [--shaders FILE]: serves the viewer (web/viewer/) and the
// demo page on 127.0.0.1 for a person to open, with DIR's files under /data/ (default: the
// demo's build/out). Prints the addresses and runs until interrupted.
import {existsSync} from 'node:fs';
import path from 'node:path';
import {startServer, WEB_ROOT} from './server.mjs';

const args = process.argv.slice(2);
const take = (flag, fallback) => {
  const i = args.indexOf(flag);
  if (i < 0) return fallback;
  const v = args[i + 1];
  args.splice(i, 2);
  return v;
};
const root = path.resolve(WEB_ROOT, '..');
const port = Number(take('--port', '8080'));
const shaders = path.resolve(take('--shaders', path.join(root, 'build/release/web/shaders.json')));
const dataDir = path.resolve(args[0] ?? path.join(root, 'build/out'));
if (!Number.isInteger(port) || port < 0 || port > 65535) {
  console.error(`serve-web: error[BadOption]: --port ${port} is not a port number`);
  process.exit(2);
}
for (const [what, p] of [['shaders (build runtime/ first: scripts/build)', shaders], ['data directory', dataDir]])
  if (!existsSync(p)) {
    console.error(`serve-web: error[IoError]: ${p}: no such ${what}`);
    process.exit(3);
  }
const server = await startServer({shaders, dataDir, port});
console.log(`serve-web: serving ${dataDir} on 127.0.0.1 (Ctrl-C stops)`);
console.log(`  demo scenes: ${server.url}/viewer/demo.html`);
console.log(`  viewer:      ${server.url}/viewer/index.html?src=/data/NAME.vmesh&env=/data/studio.venv`);
process.on('SIGINT', async () => {
  await server.close();
  process.exit(0);
});
