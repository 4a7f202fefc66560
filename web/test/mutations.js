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

/**
 * The WebP files of a .vmesh's TEXD, each the first of its chunk layout ("VP8 ", "VP8X ALPH VP8 ",
 * "VP8L", ...): {offset (in the .vmesh), bytes, layout}. Stored files start at 16-byte boundaries.
 */
export function webpFilesByLayout(good) {
  const texd = chunksOf(good).find((c) => c.type === 'TEXD'), seen = new Map();
  if (!texd) return [];
  const dv = new DataView(good.buffer, good.byteOffset, good.byteLength);
  const tagAt = (at) => String.fromCharCode(...good.subarray(at, at + 4));
  for (let at = texd.offset; at + 20 <= texd.offset + texd.size; at += 16) {
    if (tagAt(at) !== 'RIFF' || tagAt(at + 8) !== 'WEBP') continue;
    const end = at + 8 + dv.getUint32(at + 4, true);
    if (end > texd.offset + texd.size) continue;
    const tags = [];
    for (let c = at + 12; c + 8 <= end; c += 8 + dv.getUint32(c + 4, true) + (dv.getUint32(c + 4, true) & 1)) tags.push(tagAt(c));
    const layout = tags.join(' ');
    if (!seen.has(layout)) seen.set(layout, {offset: at, bytes: good.subarray(at, end), layout});
  }
  return [...seen.values()];
}

/**
 * Every chunk-header field of one WebP file of each layout in a .vmesh (webpFilesByLayout), set to
 * the values at and around each bound libwebp's WebPGetFeatures and the C++ framing check test
 * (image_checks.js lists them), behind recomputed checksums: the RIFF size; each chunk's tag and
 * size; VP8X's flags and canvas size; a VP8 frame tag's key-frame, show and first-partition fields
 * and its start code; a VP8L header's signature and version bits. Not sampled: each case is one
 * rule's boundary. Each case names the file's offset (`webpAt`), where a decode failure is reported.
 */
export function webpHeaderMutations(good) {
  const out = [];
  for (const file of webpFilesByLayout(good)) {
    const F = file.offset, dv = new DataView(good.buffer, good.byteOffset, good.byteLength);
    const riffSize = dv.getUint32(F + 4, true), riffEnd = F + 8 + riffSize;
    const add = (name, edit) => {
      const b = good.slice();
      edit(new DataView(b.buffer), b);
      out.push({name: `webp ${file.layout} at ${F}: ${name} (rehashed)`, bytes: rehash(b), webpAt: F});
    };
    const sizes = (at, v, room) => {
      const values = [0, 1, 4, 5, 9, 10, 11, 12, 13, v - 2, v - 1, v + 1, v + 2, room - 2, room - 1, room, room + 1, room + 2,
        riffSize - 13, riffSize - 12, riffSize - 11, 0x7fffffff, 0x80000000, 0xfffffff5, 0xfffffff6, 0xfffffff7, 0xffffffff];
      for (const x of new Set(values.filter((x) => x >= 0 && x <= 0xffffffff && x !== v)))
        add(`u32 at +${at - F} = ${x} (was ${v})`, (d) => d.setUint32(at, x, true));
    };
    sizes(F + 4, riffSize, good.length - F - 8);
    for (let c = F + 12; c + 8 <= riffEnd;) {
      const size = dv.getUint32(c + 4, true), chunk = String.fromCharCode(...good.subarray(c, c + 4)), p = c + 8;
      sizes(c + 4, size, riffEnd - p);
      for (const other of ['VP8 ', 'VP8L', 'VP8X', 'ALPH', 'ZZZZ'])
        if (other !== chunk) add(`tag at +${c - F} = '${other}' (was '${chunk}')`, (d, b) => b.set([...other].map((ch) => ch.charCodeAt(0)), c));
      if (chunk === 'VP8X') {
        for (const [bit, what] of [[0x02, 'animation'], [0x10, 'alpha']]) add(`VP8X ${what} flag toggled`, (d, b) => (b[p] ^= bit));
        for (const [k, what] of [[4, 'width'], [7, 'height']])
          for (const delta of [-1, 1, 0xffffff])
            add(`VP8X canvas ${what} field + ${delta}`, (d, b) => {
              const v = (b[p + k] | (b[p + k + 1] << 8) | (b[p + k + 2] << 16)) + delta;
              b.set([v & 255, (v >> 8) & 255, (v >> 16) & 255], p + k);
            });
      }
      if (chunk === 'VP8 ' && size >= 10) {
        const frameTag = good[p] | (good[p + 1] << 8) | (good[p + 2] << 16);
        const withPartition = (n) => (frameTag & 0x1f) | (n << 5);
        const edits = [['key-frame bit set', frameTag | 1], ['show bit cleared', frameTag & ~0x10], ['profile 4', (frameTag & ~0xe) | 8],
          ...[0, size - 11, size - 10, size - 9, size - 1, size].map((n) => [`first partition ${n} bytes`, withPartition(n)])];
        for (const [what, value] of edits)
          if (value !== frameTag && value >= 0 && value < 1 << 24)
            add(`VP8 frame tag: ${what}`, (d, b) => b.set([value & 255, (value >> 8) & 255, (value >> 16) & 255], p));
        add('VP8 start code damaged', (d, b) => (b[p + 4] ^= 1));
      }
      if (chunk === 'VP8L' && size >= 5) {
        add('VP8L signature damaged', (d, b) => (b[p] ^= 1));
        add('VP8L version bits set', (d, b) => (b[p + 4] |= 0x20));
      }
      c = p + size + (size & 1);
    }
  }
  return out;
}

/** `good` with some chunk payloads replaced ({TYPE: bytes}), laid out and hashed as a writer does. */
export function rebuildContainer(good, payloads) {
  const chunks = chunksOf(good), tableEnd = 32 + 32 * chunks.length;
  let end = align16(tableEnd);
  const placed = chunks.map((c) => {
    const bytes = payloads[c.type] ?? good.subarray(c.offset, c.offset + c.size), offset = end;
    end = align16(offset + bytes.length);
    return {c, bytes, offset};
  });
  const out = new Uint8Array(end), dv = new DataView(out.buffer);
  out.set(good.subarray(0, tableEnd));
  dv.setBigUint64(16, BigInt(end), true);
  for (const {c, bytes, offset} of placed) {
    out.set(bytes, offset);
    dv.setBigUint64(c.entryAt + 8, BigInt(offset), true);
    dv.setBigUint64(c.entryAt + 16, BigInt(bytes.length), true);
  }
  return rehash(out);
}

/** A record chunk's payload with its last `size`-byte record repeated to `copies` in all. */
function repeatLastRecord(payload, size, copies) {
  const out = new Uint8Array(payload.length + (copies - 1) * size);
  out.set(payload);
  for (let k = 1; k < copies; ++k) out.set(payload.subarray(payload.length - size), payload.length + (k - 1) * size);
  return out;
}

/** A vmesh 1.2 file whose last texture shares data, with that TEXR record repeated to `copies` in all. */
export function repeatLastSharingTexture(good, copies) {
  const texr = chunksOf(good).find((c) => c.type === 'TEXR');
  return rebuildContainer(good, {TEXR: repeatLastRecord(good.subarray(texr.offset, texr.offset + texr.size), 48, copies)});
}

/**
 * A vmesh 1.2 file whose last submesh shares geometry (and is its node's only one), with that
 * SUBM record and its VENC record repeated to `copies` in all, the node's range grown to match:
 * a few hundred bytes a copy, each asking a reader that decodes shared geometry again for the
 * source's positions under its own offset. `sourceOffset`: the copies take the source's
 * position_offset instead (VENC + 56..67), so they have no positions of their own.
 */
export function repeatLastSharingSubmesh(good, copies, {sourceOffset = false} = {}) {
  const chunks = Object.fromEntries(chunksOf(good).map((c) => [c.type, good.subarray(c.offset, c.offset + c.size)]));
  const last = chunks.SUBM.length - 128, dv = (b) => new DataView(b.buffer, b.byteOffset, b.byteLength);
  const node = dv(chunks.SUBM).getUint32(last, true), source = dv(chunks.SUBM).getUint32(last + 88, true) - 1;
  if (source < 0) throw new Error('the last submesh does not share geometry');
  const repeat = (payload) => repeatLastRecord(payload, 128, copies);
  const nodes = chunks.NODE.slice();
  if (dv(nodes).getUint32(node * 48 + 32, true) !== last / 128 || dv(nodes).getUint32(node * 48 + 36, true) !== 1)
    throw new Error('the last submesh is not its node\'s only one');
  dv(nodes).setUint32(node * 48 + 36, copies, true);
  const venc = chunks.VENC.slice();
  if (sourceOffset) venc.copyWithin(last + 56, 128 * source + 56, 128 * source + 68);
  return rebuildContainer(good, {NODE: nodes, SUBM: repeat(chunks.SUBM), VENC: repeat(venc)});
}

/**
 * How many records may share `source`'s geometry under another position offset before the
 * positions C++ decodes again for them (12 bytes a vertex each, vmesh.md "Invariants") exceed
 * 4 GiB; one more is refused. Records under the source's own offset count nothing.
 */
export function sharingRecordsWithinBound(source) {
  return Math.floor(2 ** 32 / (12 * source.vertexCount));
}
