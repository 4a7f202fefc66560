// Headless Chromium for the tests and vpreview's WebGL2 backend: Debian's chromium (or
// VERVE_CHROMIUM) driven by playwright-core, WebGL2 through ANGLE on SwiftShader (no GPU needed).
// One launch costs ~3 s: callers keep one browser for a whole run.
import {chromium} from 'playwright-core';

export const CHROMIUM = process.env.VERVE_CHROMIUM || '/usr/bin/chromium';

export async function launchBrowser() {
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--no-sandbox', '--disable-dev-shm-usage'],
  });
}

/** A page of `url` with the library loaded (tools/render.html), console errors collected. */
export async function openRenderPage(browser, url) {
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(`${url}/tools/render.html`);
  await page.waitForFunction(() => window.verveReady === true || window.verveLoadError, null, {timeout: 30000});
  const loadError = await page.evaluate(() => window.verveLoadError ?? null);
  if (loadError) throw new Error(`the render page failed to load: ${loadError}`);
  return {page, errors};
}
