// XXH64 (seed 0), the checksum of every chunk and of the chunk directory (docs/formats/container.md).
// Written from Yann Collet's specification (xxHash, doc/xxhash_spec.md, "XXH64 algorithm") with
// 64-bit lanes held as two unsigned 32-bit halves: BigInt arithmetic is ~50x slower, and a
// DamagedHelmet .vmesh hashes ~100 MB before its first frame.

const P1H = 0x9e3779b1, P1L = 0x85ebca87;
const P2H = 0xc2b2ae3d, P2L = 0x27d4eb4f;
const P3H = 0x165667b1, P3L = 0x9e3779f9;
const P4H = 0x85ebca77, P4L = 0xc2b2ae63;
const P5H = 0x27d4eb2f, P5L = 0x165667c5;

const LITTLE_ENDIAN = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

// Results of the helpers below (no allocation in the hot loop).
let RH = 0, RL = 0;

function mul(ah, al, bh, bl) {
  // Low 64 bits of (ah:al) * (bh:bl): al*bl in full, plus the cross terms shifted by 32.
  const a0 = al & 0xffff, a1 = al >>> 16, b0 = bl & 0xffff, b1 = bl >>> 16;
  const p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  const mid = (p00 >>> 16) + (p01 & 0xffff) + (p10 & 0xffff);
  RL = ((mid << 16) | (p00 & 0xffff)) >>> 0;
  RH = (p11 + (p01 >>> 16) + (p10 >>> 16) + (mid >>> 16) + Math.imul(ah, bl) + Math.imul(al, bh)) >>> 0;
}

function add(ah, al, bh, bl) {
  const lo = al + bl;
  RL = lo >>> 0;
  RH = (ah + bh + (lo > 0xffffffff ? 1 : 0)) >>> 0;
}

function rotl(h, l, r) {
  if (r >= 32) {
    const t = h;
    h = l;
    l = t;
    r -= 32;
  }
  if (r === 0) {
    RH = h >>> 0;
    RL = l >>> 0;
    return;
  }
  RH = ((h << r) | (l >>> (32 - r))) >>> 0;
  RL = ((l << r) | (h >>> (32 - r))) >>> 0;
}

// round(acc, lane) = rotl(acc + lane * P2, 31) * P1
function round(ah, al, lh, ll) {
  mul(lh, ll, P2H, P2L);
  add(ah, al, RH, RL);
  rotl(RH, RL, 31);
  mul(RH, RL, P1H, P1L);
}


// v[k], v[k + 1] = round(v[k]:v[k + 1], lh:ll), all in locals: the loop over the stripes.
function stripeLane(v, k, lh, ll) {
  // lane * P2 (low 64 bits)
  let a0 = ll & 0xffff, a1 = ll >>> 16;
  let p00 = a0 * 0xeb4f, p01 = a0 * 0x27d4, p10 = a1 * 0xeb4f, p11 = a1 * 0x27d4;
  let mid = (p00 >>> 16) + (p01 & 0xffff) + (p10 & 0xffff);
  let ml = ((mid << 16) | (p00 & 0xffff)) >>> 0;
  let mh = (p11 + (p01 >>> 16) + (p10 >>> 16) + (mid >>> 16) + Math.imul(lh, P2L) + Math.imul(ll, P2H)) >>> 0;
  // acc + that
  const lo = v[k + 1] + ml;
  let sl = lo >>> 0;
  let sh = (v[k] + mh + (lo > 0xffffffff ? 1 : 0)) >>> 0;
  // rotl 31
  const rh = ((sh << 31) | (sl >>> 1)) >>> 0;
  const rl = ((sl << 31) | (sh >>> 1)) >>> 0;
  // * P1
  a0 = rl & 0xffff;
  a1 = rl >>> 16;
  p00 = a0 * (P1L & 0xffff);
  p01 = a0 * (P1L >>> 16);
  p10 = a1 * (P1L & 0xffff);
  p11 = a1 * (P1L >>> 16);
  mid = (p00 >>> 16) + (p01 & 0xffff) + (p10 & 0xffff);
  v[k + 1] = (mid << 16) | (p00 & 0xffff);
  v[k] = p11 + (p01 >>> 16) + (p10 >>> 16) + (mid >>> 16) + Math.imul(rh, P1L) + Math.imul(rl, P1H);
}

/**
 * XXH64 of `bytes` with seed 0, as a BigInt (the u64 the container stores little-endian).
 * @param {Uint8Array} bytes
 * @returns {bigint}
 */
export function xxh64(bytes) {
  const n = bytes.length;
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let p = 0;
  let hh, hl;
  if (n >= 32) {
    // v1 = P1 + P2, v2 = P2, v3 = 0, v4 = -P1 (seed 0), as (high, low) pairs.
    const v = new Uint32Array([0, 0, P2H, P2L, 0, 0, 0, 0]);
    add(P1H, P1L, P2H, P2L);
    v[0] = RH;
    v[1] = RL;
    v[6] = (~P1H + (P1L === 0 ? 1 : 0)) >>> 0;
    v[7] = (-P1L) >>> 0;
    const limit = n - 32;
    if (LITTLE_ENDIAN && bytes.byteOffset % 4 === 0) {
      // Chunk payloads are 16-byte aligned: read the lanes through a Uint32Array view.
      const w = new Uint32Array(bytes.buffer, bytes.byteOffset, n >>> 2);
      for (; p <= limit; p += 32) {
        const i = p >>> 2;
        stripeLane(v, 0, w[i + 1], w[i]);
        stripeLane(v, 2, w[i + 3], w[i + 2]);
        stripeLane(v, 4, w[i + 5], w[i + 4]);
        stripeLane(v, 6, w[i + 7], w[i + 6]);
      }
    } else {
      for (; p <= limit; p += 32)
        for (let k = 0; k < 8; k += 2) stripeLane(v, k, dv.getUint32(p + 4 * k + 4, true), dv.getUint32(p + 4 * k, true));
    }
    const v1h = v[0], v1l = v[1], v2h = v[2], v2l = v[3], v3h = v[4], v3l = v[5], v4h = v[6], v4l = v[7];
    // h = rotl(v1, 1) + rotl(v2, 7) + rotl(v3, 12) + rotl(v4, 18)
    hh = 0;
    hl = 0;
    for (const [vh, vl, r] of [[v1h, v1l, 1], [v2h, v2l, 7], [v3h, v3l, 12], [v4h, v4l, 18]]) {
      rotl(vh, vl, r);
      add(hh, hl, RH, RL);
      hh = RH;
      hl = RL;
    }
    for (const [vh, vl] of [[v1h, v1l], [v2h, v2l], [v3h, v3l], [v4h, v4l]]) {
      // mergeRound: (h ^ round(0, v)) * P1 + P4
      round(0, 0, vh, vl);
      mul((hh ^ RH) >>> 0, (hl ^ RL) >>> 0, P1H, P1L);
      add(RH, RL, P4H, P4L);
      hh = RH;
      hl = RL;
    }
  } else {
    hh = P5H;
    hl = P5L;
  }
  // h += length (lengths stay below 2^53)
  add(hh, hl, Math.floor(n / 4294967296) >>> 0, n >>> 0);
  hh = RH;
  hl = RL;
  while (p + 8 <= n) {
    round(0, 0, dv.getUint32(p + 4, true), dv.getUint32(p, true));
    rotl((hh ^ RH) >>> 0, (hl ^ RL) >>> 0, 27);
    mul(RH, RL, P1H, P1L);
    add(RH, RL, P4H, P4L);
    hh = RH;
    hl = RL;
    p += 8;
  }
  if (p + 4 <= n) {
    mul(0, dv.getUint32(p, true), P1H, P1L);
    rotl((hh ^ RH) >>> 0, (hl ^ RL) >>> 0, 23);
    mul(RH, RL, P2H, P2L);
    add(RH, RL, P3H, P3L);
    hh = RH;
    hl = RL;
    p += 4;
  }
  while (p < n) {
    mul(0, bytes[p], P5H, P5L);
    rotl((hh ^ RH) >>> 0, (hl ^ RL) >>> 0, 11);
    mul(RH, RL, P1H, P1L);
    hh = RH;
    hl = RL;
    p += 1;
  }
  // Avalanche.
  hl = (hl ^ (hh >>> 1)) >>> 0;  // h ^= h >> 33
  mul(hh, hl, P2H, P2L);
  hh = RH;
  hl = RL;
  hl = (hl ^ ((hl >>> 29) | (hh << 3))) >>> 0;  // h ^= h >> 29
  hh = (hh ^ (hh >>> 29)) >>> 0;
  mul(hh, hl, P3H, P3L);
  hh = RH;
  hl = RL;
  hl = (hl ^ hh) >>> 0;  // h ^= h >> 32
  return (BigInt(hh) << 32n) | BigInt(hl);
}
