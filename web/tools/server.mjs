// A static file server on 127.0.0.1 for the pages of web/: the library (web/), the exported
// shaders (/shaders.json), npm meshoptimizer's modules (/node_modules/meshoptimizer/*.js) and the files a page loads (/files/NAME, from an explicit map, or a
// whole directory under /data/). Nothing outside those is served; nothing listens beyond loopback.
import {createReadStream, statSync} from 'node:fs';
import {createServer} from 'node:http';
import path from 'node:path';
import {fileURLToPath} from 'node:url';

const MIME = {
  '.js': 'text/javascript',
  '.mjs': 'text/javascript',
  '.html': 'text/html',
  '.json': 'application/json',
  '.css': 'text/css',
  '.png': 'image/png'
};
export const WEB_ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

/**
 * @param {{shaders: string, files?: Map<string, string>, dataDir?: string, port?: number}} options
 * @returns {Promise<{url: string, close: () => Promise<void>}>}
 */
export function startServer({shaders, files = new Map(), dataDir = null, port = 0}) {
  const inside = (root, rel) => {
    const p = path.resolve(root, '.' + path.sep + rel);
    return p === root || p.startsWith(root + path.sep) ? p : null;
  };
  const server = createServer((req, res) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    let name;
    try {
      name = decodeURIComponent(url.pathname);
    } catch {
      res.writeHead(400, {'Content-Type': 'text/plain'});
      res.end('malformed path');
      return;
    }
    let file = null;
    if (name === '/shaders.json')
      file = shaders;
    else if (name.startsWith('/files/'))
      file = files.get(name.slice(7)) ?? null;
    else if (name.startsWith('/data/') && dataDir)
      file = inside(dataDir, name.slice(6));
    else if (name === '/' || name === '') {
      res.writeHead(302, {Location: '/viewer/index.html' + url.search});
      res.end();
      return;
    } else if (/^\/node_modules\/meshoptimizer\/[\w.]+\.js$/.test(name))
      file = path.join(WEB_ROOT, name);  // the one npm module a page imports (import map)
    else if (!name.split('/').includes('node_modules'))
      file = inside(WEB_ROOT, name);
    let size = -1;
    try {
      size = file ? statSync(file).isFile() ? statSync(file).size : -1 : -1;
    } catch {
      size = -1;
    }
    if (size < 0) {
      res.writeHead(404, {'Content-Type': 'text/plain'});
      res.end(`not found: ${name}`);
      return;
    }
    res.writeHead(200, {'Content-Type': MIME[path.extname(file)] ?? 'application/octet-stream', 'Content-Length': size, 'Cache-Control': 'no-store'});
    createReadStream(file).pipe(res);
  });
  return new Promise((resolve, reject) => {
    server.on('error', reject);
    server.listen(port, '127.0.0.1', () => {
      const {port: p} = server.address();
      resolve({
        url: `http://127.0.0.1:${p}`,
        close: () => new Promise((r) => {
          server.closeAllConnections?.();
          server.close(() => r());
        })
      });
    });
  });
}
