// PNG in and out for the node tools (pngjs), written atomically: a temporary file beside the
// target, renamed over it, so a failed run never leaves half an image.
import {readFileSync, renameSync, unlinkSync, writeFileSync} from 'node:fs';
import pngjs from 'pngjs';

const {PNG} = pngjs;

export function writePng(file, {width, height, rgba}) {
  const bytes = PNG.sync.write({width, height, data: Buffer.from(rgba.buffer, rgba.byteOffset, rgba.byteLength)}, {colorType: 6});
  const tmp = `${file}.tmp-${process.pid}`;
  try {
    writeFileSync(tmp, bytes);
    renameSync(tmp, file);
  } catch (e) {
    try {
      unlinkSync(tmp);
    } catch {
    }
    throw e;
  }
}

/** @returns {{width: number, height: number, rgba: Uint8Array}} */
export function readPng(file) { return readPngBytes(readFileSync(file)); }

/** A PNG file's bytes as straight RGBA8 (pngjs expands palette, grey and tRNS). */
export function readPngBytes(bytes) {
  const png = PNG.sync.read(Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength));
  return {width: png.width, height: png.height, rgba: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.byteLength)};
}

/** PSNR in dB of the RGB channels of two same-size images (Infinity when identical). */
export function psnr(a, b) {
  if (a.width !== b.width || a.height !== b.height) throw new Error(`sizes differ: ${a.width}x${a.height} and ${b.width}x${b.height}`);
  let se = 0, n = 0;
  for (let i = 0; i < a.rgba.length; i += 4)
    for (let c = 0; c < 3; ++c) {
      const d = a.rgba[i + c] - b.rgba[i + c];
      se += d * d;
      ++n;
    }
  return se === 0 ? Infinity : 10 * Math.log10((255 * 255) / (se / n));
}
