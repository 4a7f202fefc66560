// The loopback server of the pages (tools/server.mjs): only web/, the shaders, the mapped files
// the data directory and npm meshoptimizer's modules are served; traversal, the rest of
// node_modules and malformed paths are refused.
import assert from 'node:assert/strict';
import {mkdtempSync, rmSync, writeFileSync} from 'node:fs';
import {request} from 'node:http';
import {tmpdir} from 'node:os';
import path from 'node:path';
import test from 'node:test';

import {startServer} from '../tools/server.mjs';

// Raw request paths (fetch would normalise them).
const get = (url, p) => new Promise((resolve, reject) => {
  const u = new URL(url);
  request({host: u.hostname, port: u.port, path: p}, (res) => {
    let body = '';
    res.on('data', (c) => (body += c));
    res.on('end', () => resolve({status: res.statusCode, body}));
  }).on('error', reject).end();
});

test('serves what it maps and nothing else, on 127.0.0.1', async () => {
  const dir = mkdtempSync(path.join(tmpdir(), 'verve-serve-'));
  writeFileSync(path.join(dir, 'shaders.json'), '{}');
  writeFileSync(path.join(dir, 'a.vmesh'), 'VMSH');
  const server = await startServer({shaders: path.join(dir, 'shaders.json'), files: new Map([['m.vmesh', path.join(dir, 'a.vmesh')]]), dataDir: dir});
  try {
    assert.match(server.url, /^http:\/\/127\.0\.0\.1:\d+$/);
    assert.equal((await get(server.url, '/shaders.json')).body, '{}');
    assert.equal((await get(server.url, '/files/m.vmesh')).body, 'VMSH');
    assert.equal((await get(server.url, '/data/a.vmesh')).body, 'VMSH');
    assert.equal((await get(server.url, '/src/index.js')).status, 200);
    // The one npm module pages import (the import map's meshoptimizer/), and only its .js files.
    assert.equal((await get(server.url, '/node_modules/meshoptimizer/meshopt_decoder.module.js')).status, 200);
    for (const bad
             of ['/files/other', '/data/../../etc/passwd', '/data/%2e%2e/%2e%2e/etc/passwd', '/../../etc/passwd', '/node_modules/pngjs/package.json',
                 '/node_modules/meshoptimizer/package.json', '/node_modules/meshoptimizer/../pngjs/lib/png.js',
                 '/src/nothing.js'])
      assert.equal((await get(server.url, bad)).status, 404, bad);
    assert.equal((await get(server.url, '/%E0%A4%A')).status, 400);
    assert.equal((await get(server.url, '/?src=x')).status, 302);
  } finally {
    await server.close();
    rmSync(dir, {recursive: true, force: true});
  }
});
