// scripts/bench/size's image comparison (node + sharp, the oracle glTF-Transform installs):
//   node size_psnr.mjs REFERENCE_PNG CANDIDATE...   prints one JSON line per candidate:
//   {"file", "psnr_db" (over R, G, B, 8-bit), "max_error", "width", "height"}; candidates of
//   another size are reported with "size_mismatch": true. Any format sharp reads (PNG, WebP).
import { createRequire } from "node:module";
import path from "node:path";

// sharp from glTF-Transform's npm prefix (VERVE_NPM_PREFIX, default build/npm of the checkout).
const prefix = process.env.VERVE_NPM_PREFIX || path.join(path.dirname(new URL(import.meta.url).pathname), "..", "..", "build", "npm");
const sharp = createRequire(path.join(prefix, "node_modules", "index.js"))("sharp");

async function rgba(file) {
  const { data, info } = await sharp(file).ensureAlpha().raw().toBuffer({ resolveWithObject: true });
  return { data, width: info.width, height: info.height };
}

const [reference, ...candidates] = process.argv.slice(2);
const ref = await rgba(reference);
for (const file of candidates) {
  const c = await rgba(file);
  if (c.width !== ref.width || c.height !== ref.height) {
    console.log(JSON.stringify({ file, size_mismatch: true, width: c.width, height: c.height }));
    continue;
  }
  let sum = 0, max = 0;
  for (let i = 0; i < ref.data.length; i++) {
    const d = Math.abs(ref.data[i] - c.data[i]);
    if (i % 4 !== 3) sum += d * d;
    if (d > max) max = d;
  }
  const mse = sum / ((ref.data.length / 4) * 3);
  const psnr = mse === 0 ? null : 10 * Math.log10((255 * 255) / mse);
  console.log(JSON.stringify({ file, psnr_db: psnr, max_error: max, width: c.width, height: c.height }));
}
