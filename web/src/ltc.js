// ltc.bin reader (docs/formats/ltc.md), the checks of formats/src/ltc.cpp in the same order.
import {checkChunkRules, parseContainer} from './container.js';
import {fail} from './errors.js';
import {halfToFloat} from './half.js';
import {alignedBytes} from './vmesh.js';

export const LTC_VERSION = {
  major: 1,
  minor: 0
};
const RULES = [['LTCH', true], ['LTC1', true], ['LTC2', true], ['LTCS', false]].map(([type, required]) => ({type, required}));

/**
 * @param {ArrayBuffer | Uint8Array} input
 * @returns {{size: number, encoding: number, ltc1: Float32Array, ltc2: Float32Array, minAlpha: number, maxThetaDeg: number}}
 *   tables as N x N RGBA float32 texels (half storage widened)
 */
export function readLtc(input) {
  const bytes = alignedBytes(input);
  const file = parseContainer(bytes, 'VLTC', LTC_VERSION.major);
  checkChunkRules(file, RULES, LTC_VERSION.minor);
  const [ltch, c1, c2, cs] = ['LTCH', 'LTC1', 'LTC2', 'LTCS'].map(file.find);
  if (ltch.size !== 32) fail('BadLayout', ltch.offset, 'LTCH must be 32 bytes');
  const h = ltch.view, u = (o) => h.getUint32(o, true);
  const t = {
    size: u(0),
    encoding: u(4),
    roughnessAxis: u(8),
    thetaAxis: u(12),
    ltc1Layout: u(16),
    ltc2Layout: u(20),
    minAlpha: h.getFloat32(24, true),
    maxThetaDeg: h.getFloat32(28, true)
  };
  if (t.size < 2 || t.size > 1024) fail('BadValue', ltch.offset, `table size ${t.size} is outside 2..1024`);
  if (t.encoding !== 1 && t.encoding !== 2) fail('BadValue', ltch.offset + 4, 'unknown encoding');
  const cells = t.size * t.size, vb = t.encoding === 2 ? 2 : 4;
  const table = (chunk) => {
    if (chunk.size !== cells * 4 * vb) fail('BadLayout', chunk.offset, `chunk ${chunk.type} does not hold N x N texels`);
    if (vb === 4) return new Float32Array(bytes.buffer, bytes.byteOffset + chunk.offset, cells * 4);
    const out = new Float32Array(cells * 4);
    for (let i = 0; i < out.length; ++i) out[i] = halfToFloat(chunk.view.getUint16(2 * i, true));
    return out;
  };
  t.ltc1 = table(c1);
  t.ltc2 = table(c2);
  t.stats = null;
  if (cs) {
    if (cs.size !== cells * 16) fail('BadLayout', cs.offset, 'LTCS does not hold one record per cell');
    t.stats = new Float32Array(bytes.buffer, bytes.byteOffset + cs.offset, cells * 4);
  }
  const at = {header: ltch.offset, ltc1: c1.offset, ltc2: c2.offset, stats: cs ? cs.offset : 0};
  if (t.roughnessAxis !== 1 || t.thetaAxis !== 1 || t.ltc1Layout !== 1 || t.ltc2Layout !== 1)
    fail('BadValue', at.header + 8, 'unknown axis or channel layout');
  if (!Number.isFinite(t.minAlpha) || t.minAlpha < 0 || t.minAlpha > 1 || !Number.isFinite(t.maxThetaDeg) || t.maxThetaDeg <= 0 || t.maxThetaDeg > 90)
    fail('BadValue', at.header + 24, 'clamps are outside their domain');
  for (let i = 0; i < cells; ++i) {
    const m = t.ltc1.subarray(4 * i, 4 * i + 4);
    if (!m.every(Number.isFinite)) fail('BadValue', at.ltc1 + i * 4 * vb, `ltc1 texel ${i} is not finite`);
    // Inverse matrix [[m00 0 m02] [0 1 0] [m20 0 m22]]: its determinant must be positive.
    if (!(m[0] * m[3] - m[1] * m[2] > 0)) fail('BadValue', at.ltc1 + i * 4 * vb, `ltc1 texel ${i} has a non-positive determinant`);
    if (!t.ltc2.subarray(4 * i, 4 * i + 4).every(Number.isFinite)) fail('BadValue', at.ltc2 + i * 4 * vb, `ltc2 texel ${i} is not finite`);
  }
  if (t.stats)
    for (let i = 0; i < cells; ++i)
      if (!t.stats.subarray(4 * i, 4 * i + 4).every((v) => Number.isFinite(v) && v >= 0))
        fail('BadValue', at.stats + i * 16, `statistics of cell ${i} are negative or not finite`);
  return t;
}
