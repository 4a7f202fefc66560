#!/usr/bin/env node
// vpreview --backend webgl2's driver: vpreview writes its options as JSON
// (runtime/webgl2_backend.cpp) and runs `node vpreview_webgl2.mjs CONFIG.json`; this serves the
// files on 127.0.0.1, renders in headless Chromium through the web library, writes the PNG and
// prints what vpreview prints (the stream, the pick line, diagnostics as "FILE: error[Code]: byte
// N: ..." for a damaged file and "vpreview: error[Code]: ..." otherwise), exiting with vpreview's codes.
import {readFileSync} from 'node:fs';
import {startServer} from './server.mjs';
import {previewInPage} from './page_preview.mjs';

// playwright-core and pngjs come from web/node_modules (scripts/setup-web): loaded here so that
// their absence is BackendUnavailable with a hint, not a stack trace.
async function dependencies() {
  try {
    return {...(await import('./browser.mjs')), ...(await import('./png.mjs'))};
  } catch (e) {
    throw new Error(`${e.message} (run scripts/setup-web to install web/'s npm packages)`);
  }
}

async function main() {
  const {launchBrowser, openRenderPage, writePng} = await dependencies();
  const config = JSON.parse(readFileSync(process.argv[2], 'utf8'));
  const files = new Map();
  const server = await startServer({shaders: config.shaders, files});
  let browser = null;
  try {
    browser = await launchBrowser();
    const {page} = await openRenderPage(browser, server.url);
    const out = await previewInPage(page, files, config);
    if (out.error) {
      const {code, message, place} = out.error;  // a damaged file's line names the file, as EGL's does
      process.stderr.write(place ? `${place.file}: error[${code}]: byte ${place.offset}: ${place.message}\n` : `vpreview: error[${code}]: ${message}\n`);
      return out.error.exit;
    }
    if (config.printStream) process.stdout.write(out.stream);
    if (config.pick) {
      const [x, y] = config.pick;
      process.stdout.write(out.picked.node >= 0 ? `pick ${x},${y}: node ${out.picked.node} "${out.picked.name}"\n` : `pick ${x},${y}: none\n`);
    }
    if (config.output) {
      try {
        writePng(config.output, out.image);
      } catch (e) {
        process.stderr.write(`vpreview: error[IoError]: ${config.output}: ${e.message}\n`);
        return 3;
      }
    }
    if (process.env.VERVE_WEB_TIMINGS) process.stderr.write(`timings: ${JSON.stringify(out.timings)}\n`);
    return 0;
  } finally {
    await browser?.close();
    await server.close();
  }
}

main().then(
    (code) => process.exit(code),
    (e) => {
      process.stderr.write(`vpreview: error[BackendUnavailable]: the browser backend failed: ${e.message}\n`);
      process.exit(4);
    },
);
