// The mip filter of .vmesh textures (docs/formats/vmesh.md, "Mip levels"): a port of
// formats/src/texture_mips.cpp, which is the reference, in the same float32 steps (Math.fround
// after every operation the C++ does in float; the transfer functions in double, as there). A
// png/webp texture's levels from stored_levels on are regenerated with it. Math.pow may differ
// from libm's pow in its last bit, so a value on a rounding boundary may land one unit apart
// (the spec allows it); on the tested files the levels are byte for byte those of C++.
const f = Math.fround;
const F_04045 = f(0.04045), F_1292 = f(12.92), F_0031308 = f(0.0031308);
export const MIP_FILTER = {linear: 0, srgb: 1, unitVector: 2};

const srgbToLinear = (c) => (c <= F_04045 ? f(c / F_1292) : f(Math.pow((c + 0.055) / 1.055, 2.4)));
const linearToSrgb = (c) => (c <= F_0031308 ? f(c * F_1292) : f(1.055 * Math.pow(c, 1 / 2.4) - 0.055));
const clamp01 = (v) => Math.min(Math.max(v, 0), 1);
// round(255 c) half away from zero; c >= 0, so Math.round (half up) is the same.
const quantizeUnorm8 = (v) => Math.round(f(clamp01(v) * 255));

/**
 * box_taps: for each of `d` destination texels, the source texels and their weights, flat:
 * destination i's taps are first[i] .. first[i + 1] - 1 of src / weight.
 */
function boxTaps(s, d) {
  const src = [], weight = [], first = [0];
  const ratio = s / d;
  for (let i = 0; i < d; ++i) {
    const lo = i * ratio, hi = (i + 1) * ratio;
    for (let k = Math.floor(lo); k < s && k < hi; ++k) {
      const w = Math.min(hi, k + 1) - Math.max(lo, k);
      if (w > 1e-9) {
        src.push(k);
        weight.push(f(w / ratio));
      }
    }
    first.push(src.length);
  }
  return {src: Int32Array.from(src), weight: Float32Array.from(weight), first: Int32Array.from(first)};
}

// sRGB encoding then 8-bit quantisation, q(c) = round(255 linear_to_srgb(clamp(c))), is a
// non-decreasing step function of the float c: the smallest float reaching each step, found once
// by bisection over the float32 bit patterns of [0, 1], turns it into 8 comparisons per value with
// exactly the same result (no Math.pow per texel).
let srgbSteps = null;
function srgbQuantizer() {
  if (srgbSteps) return srgbSteps;
  const exact = (c) => quantizeUnorm8(linearToSrgb(clamp01(c)));
  const bits = new Uint32Array(1), asFloat = new Float32Array(bits.buffer);
  const fromBits = (b) => {
    bits[0] = b;
    return asFloat[0];
  };
  const one = 0x3f800000;  // the bits of 1.0f; below it, float order is integer order
  srgbSteps = new Float32Array(256);
  for (let q = 1; q < 256; ++q) {
    let lo = 0, hi = one;  // exact(fromBits(hi)) >= q
    while (lo < hi) {
      const mid = (lo + hi) >>> 1;
      if (exact(fromBits(mid)) >= q) hi = mid; else lo = mid + 1;
    }
    srgbSteps[q] = fromBits(lo);
  }
  return srgbSteps;
}
const quantizeSrgb = (steps, c) => {
  let q = 0;
  for (let step = 128; step > 0; step >>= 1)
    if (q + step < 256 && c >= steps[q + step]) q += step;
  return q;
};

/** The texture's mip filter from its content (0 linear, 1 sRGB, 2 unit vectors). */
export const mipFilterOf = (t) => (t.srgb ? MIP_FILTER.srgb : t.unitVectors ? MIP_FILTER.unitVector : MIP_FILTER.linear);

/**
 * Level l + 1 from level l (`width` x `height` RGBA8 texels, rows top first).
 * @param {Uint8Array} level
 * @returns {Uint8Array} max(1, width >> 1) x max(1, height >> 1) texels
 */
export function nextMipLevel(level, width, height, filter) {
  const rgb = new Float32Array(256), alpha = new Float32Array(256);
  for (let i = 0; i < 256; ++i) {
    const c = f(i / 255);
    alpha[i] = c;
    rgb[i] = filter === MIP_FILTER.srgb ? srgbToLinear(c) : filter === MIP_FILTER.unitVector ? f(c * 2 - 1) : c;
  }
  const dw = Math.max(1, width >>> 1), dh = Math.max(1, height >>> 1);
  const tx = boxTaps(width, dw), ty = boxTaps(height, dh);
  const out = new Uint8Array(dw * dh * 4);
  const source = new Float32Array(width * 4), row = new Float32Array(dw * 4), sum = new Float32Array(dw * 4);
  for (let y = 0; y < dh; ++y) {
    sum.fill(0);
    for (let v = ty.first[y]; v < ty.first[y + 1]; ++v) {
      // The source row in working space, filtered horizontally (rows first, then columns).
      const base = ty.src[v] * width * 4, vw = ty.weight[v];
      for (let i = 0; i < source.length; i += 4) {
        source[i] = rgb[level[base + i]];
        source[i + 1] = rgb[level[base + i + 1]];
        source[i + 2] = rgb[level[base + i + 2]];
        source[i + 3] = alpha[level[base + i + 3]];
      }
      row.fill(0);
      for (let x = 0; x < dw; ++x) {
        const o = x * 4;
        for (let h = tx.first[x]; h < tx.first[x + 1]; ++h) {
          const i = tx.src[h] * 4, w = tx.weight[h];
          row[o] = row[o] + f(w * source[i]);
          row[o + 1] = row[o + 1] + f(w * source[i + 1]);
          row[o + 2] = row[o + 2] + f(w * source[i + 2]);
          row[o + 3] = row[o + 3] + f(w * source[i + 3]);
        }
      }
      for (let k = 0; k < sum.length; ++k) sum[k] = sum[k] + f(vw * row[k]);
    }
    encodeWorkingRow(sum, dw, filter, out, y * dw * 4);
  }
  return out;
}

function encodeWorkingRow(working, texels, filter, out, at) {
  const v = new Float32Array(3), steps = filter === MIP_FILTER.srgb ? srgbQuantizer() : null;
  for (let t = 0; t < texels; ++t) {
    const w = t * 4, o = at + t * 4;
    v[0] = working[w];
    v[1] = working[w + 1];
    v[2] = working[w + 2];
    if (filter === MIP_FILTER.unitVector) {
      const len = Math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (len > 1e-12) {
        for (let c = 0; c < 3; ++c) v[c] = v[c] / len;
      } else {
        v.set([0, 0, 1]);
      }
      for (let c = 0; c < 3; ++c) v[c] = f(v[c] * 0.5) + 0.5;
    } else if (filter === MIP_FILTER.srgb) {
      for (let c = 0; c < 3; ++c) out[o + c] = quantizeSrgb(steps, v[c]);
      out[o + 3] = quantizeUnorm8(working[w + 3]);
      continue;
    }
    for (let c = 0; c < 3; ++c) out[o + c] = quantizeUnorm8(v[c]);
    out[o + 3] = quantizeUnorm8(working[w + 3]);
  }
}
