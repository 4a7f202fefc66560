// Runs one vpreview configuration in an open render page: the files are served under /files/,
// the result comes back as {stream, picked, image: {width, height, rgba}, timings} or {error}.
import path from 'node:path';

/**
 * @param {import('playwright-core').Page} page
 * @param {Map<string, string>} files the server's /files/ map (entries are added)
 * @param {object} config vpreview's options with file paths (webgl2_backend.cpp's JSON)
 */
export async function previewInPage(page, files, config) {
  const serve = (p, key) => {
    if (!p) return null;
    const name = `${files.size}-${key}${path.extname(p)}`;
    files.set(name, p);
    return `/files/${name}`;
  };
  const pageConfig = {
    ...config,
    model: serve(config.model, 'model'),
    modelName: config.modelName ?? config.model,
    env: serve(config.env, 'env'),
    envName: config.envName ?? config.env,
    ltc: serve(config.ltc, 'ltc'),
    ltcName: config.ltcName ?? config.ltc,
    output: !!config.output,
  };
  const out = await page.evaluate((c) => window.vervePreview(c), pageConfig);
  if (out.image) {
    const bytes = Buffer.from(out.image.base64, 'base64');
    out.image = {width: out.image.width, height: out.image.height, rgba: new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength)};
  }
  return out;
}
