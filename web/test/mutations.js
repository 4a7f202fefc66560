// Damaged variants of a valid verve file, for the tests that check the JavaScript readers fail as
// the C++ ones do (`vinspect --verify`): truncations, trailing bytes, flipped bytes caught by the
// checksums, and semantic damage behind recomputed checksums (which only the invariants catch).
// Pure: bytes in, named byte arrays out; runs in node and in the browser.
import {xxh64} from '../src/xxh64.js';

const align16 = (n) => Math.ceil(n / 16) * 16;

/** Directory entries of a container: {type, entryAt, offset, size}. */
export function chunksOf(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const n = dv.getUint32(8, true), out = [];
  for (let i = 0; i < n; ++i) {
    const at = 32 + 32 * i;
    out.push({
      type: String.fromCharCode(...bytes.subarray(at, at + 4)),
      entryAt: at,
      offset: Number(dv.getBigUint64(at + 8, true)),
      size: Number(dv.getBigUint64(at + 16, true))
    });
  }
  return out;
}

/** Recomputes every chunk hash and the directory hash in place (a writer's last step). */
export function rehash(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const chunks = chunksOf(bytes);
  for (const c of chunks) dv.setBigUint64(c.entryAt + 24, xxh64(bytes.subarray(c.offset, c.offset + c.size)), true);
  const tableEnd = 32 + 32 * chunks.length;
  const hashed = new Uint8Array(24 + tableEnd - 32);
  hashed.set(bytes.subarray(0, 24), 0);
  hashed.set(bytes.subarray(32, tableEnd), 24);
  dv.setBigUint64(24, xxh64(hashed), true);
  return bytes;
}

/**
 * @param {Uint8Array} good a valid file
 * @returns {{name: string, bytes: Uint8Array}[]}
 */
export function mutations(good) {
  const out = [];
  const copy = () => good.slice();
  const add = (name, bytes) => out.push({name, bytes});
  const chunks = chunksOf(good);
  for (const n of [0, 3, 4, 20, 31, 40, 100, good.length - 1])
    if (n < good.length) add(`truncated to ${n}`, good.slice(0, n));
  const longer = new Uint8Array(good.length + 16);
  longer.set(good);
  add('16 trailing bytes', longer);
  let b = copy();
  b[0] = 0x58;
  add('bad magic', b);
  b = copy();
  b[4] = 9;
  add('major 9', b);
  b = copy();
  b[33] ^= 1;
  add('directory byte flipped', b);
  b = copy();
  b[12] = 1;
  add('header flags set (rehashed)', rehash(b));
  for (const c of chunks) {
    if (c.size === 0) continue;
    b = copy();
    b[c.offset + (c.size >> 1)] ^= 0x40;
    add(`${c.type} byte flipped`, b);
    const pad = align16(c.offset + c.size);
    if (pad > c.offset + c.size) {
      b = copy();
      b[pad - 1] = 7;
      add(`padding after ${c.type} not zero`, b);
    }
  }
  if (chunks.length >= 2) {
    b = copy();
    b.set(good.subarray(chunks[0].entryAt, chunks[0].entryAt + 4), chunks[1].entryAt);
    add('duplicate chunk tag (rehashed)', rehash(b));
  }
  b = copy();
  b.set([0x5a, 0x5a, 0x5a, 0x5a], chunks[chunks.length - 1].entryAt);
  add('unknown last chunk (rehashed)', rehash(b));
  // Semantic damage: every u32 / f32 field of the first records of each record chunk, set to values
  // outside its domain, behind valid checksums.
  const magic = String.fromCharCode(...good.subarray(0, 4));
  const fields = {
    VMSH: {
      NODE: [8, 20, 32, 36, 44],
      SUBM: [0, 4, 8, 12, 16, 20, 24, 28, 32, 40, 44, 52, 64, 76, 100],
      MATL: [0, 28, 52, 56, 60, 64, 68],
      TEXR: [0, 8, 12, 16, 20, 24, 28, 36, 40, 44],
      MRPH: [0, 8, 12, 24],
      INST: [0, 40, 68, 72],
      STRS: [0],
      PROV: [0, 4, 24],
      INDX: [0, 4],
      VTXD: [0, 8],
      // A compact file's: formats, coded sizes, index coded size, flags, position transform,
      // uv0 transform, bits, reserved; TEXD: a png/webp texture's level directory, then in its
      // first file the signature, RIFF size (png: IHDR length), first chunk's size (png: IHDR
      // width), VP8X flags or frame tag (png: height), canvas size (png: bit depth, colour type).
      VENC: [0, 4, 24, 28, 48, 52, 56, 68, 76, 104, 112],
      TEXD: [0, 16, 20, 32, 36, 40],
      // An int16-meshopt atlas (one target, one submesh): a step, the block's size, its coded bytes.
      MRPD: [0, 8, 12, 16, 20, 28]
    },
    VENV: {ENVH: [0, 4, 8, 12, 16, 20, 44, 56, 60], ENVX: [0, 4, 8, 12], LVLS: [0, 4, 12, 16], SPEC: [0, 6], SHIR: [0, 16], DFGL: [0]},
    VLTC: {LTCH: [0, 4, 8, 20, 24, 28], LTC1: [0, 4, 12], LTC2: [8], LTCS: [0, 4]},
  }[magic] ??
      {};
  // TEXR: the last record's fields too; in a vmesh 1.2 file (which shares texture data or
  // geometry) also SUBM's (with geometry_source, +88) and VENC's: there the last record shares.
  const lastRecord = {TEXR: 48};
  if (magic === 'VMSH' && good[6] >= 2) {
    Object.assign(lastRecord, {SUBM: 128, VENC: 128});
    fields.SUBM = [...fields.SUBM, 88];
  }
  for (const c of chunks) {
    const starts = [0];
    if (lastRecord[c.type] && c.size > lastRecord[c.type]) starts.push(c.size - lastRecord[c.type]);
    for (const field of starts.flatMap((r) => (fields[c.type] ?? []).map((f) => r + f))) {
      if (field + 4 > c.size) continue;
      for (const [label, value] of [['0xffffffff', 0xffffffff], ['NaN', 0x7fc00000], ['7', 7], ['0', 0]]) {
        b = copy();
        const dv = new DataView(b.buffer);
        if (dv.getUint32(c.offset + field, true) === value) continue;
        dv.setUint32(c.offset + field, value, true);
        add(`${c.type}+${field} = ${label} (rehashed)`, rehash(b));
      }
    }
  }
  return out;
}
