// Split-sum DFG table as formats/src/dfg.cpp defines it (Karis 2013, "Real Shading in Unreal
// Engine 4", "Environment BRDF"; height-correlated Smith G2, Heitz 2014 eq. 99; GGX importance
// sampling, Walter et al. 2007 eq. 35-36, over a Hammersley set), in double as the C++ one: the
// table the renderer uses when the .venv carries no height-correlated table (venv.js usesStoredDfg).

/** formats/include/verve/formats/dfg.h: kTableSize, kTableSamples (what gen_demo_hdr stores). */
export const DFG_TABLE_SIZE = 64;
export const DFG_TABLE_SAMPLES = 256;

function radicalInverse(bits) {
  bits = ((bits << 16) | (bits >>> 16)) >>> 0;
  bits = (((bits & 0x55555555) << 1) | ((bits & 0xaaaaaaaa) >>> 1)) >>> 0;
  bits = (((bits & 0x33333333) << 2) | ((bits & 0xcccccccc) >>> 2)) >>> 0;
  bits = (((bits & 0x0f0f0f0f) << 4) | ((bits & 0xf0f0f0f0) >>> 4)) >>> 0;
  bits = (((bits & 0x00ff00ff) << 8) | ((bits & 0xff00ff00) >>> 8)) >>> 0;
  return bits * 2.3283064365386963e-10;
}

function smithLambda(c, alpha2) {
  const c2 = c * c;
  const tan2 = Math.max(0, 1 - c2) / Math.max(c2, 1e-12);
  return 0.5 * (Math.sqrt(1 + alpha2 * tan2) - 1);
}

// The GGX half vectors of one roughness (n = +z, view in the xz plane): shared by a table row.
function halfVectors(roughness, samples) {
  const r = Math.min(Math.max(roughness, 0), 1);
  const alpha = Math.max(1e-4, r * r);
  const alpha2 = alpha * alpha, hx = new Float64Array(samples), hz = new Float64Array(samples);
  for (let i = 0; i < samples; ++i) {
    const u1 = (i + 0.5) / samples, u2 = radicalInverse(i);
    const cosH = Math.sqrt((1 - u1) / (1 + (alpha2 - 1) * u1));
    const sinH = Math.sqrt(Math.max(0, 1 - cosH * cosH));
    hx[i] = sinH * Math.cos(2 * Math.PI * u2);
    hz[i] = cosH;
  }
  return {alpha2, hx, hz};
}

function integrateWith(nDotV, h) {
  const nv = Math.min(Math.max(nDotV, 1e-4), 1);
  const vx = Math.sqrt(1 - nv * nv), vz = nv;
  const lambdaV = smithLambda(nv, h.alpha2);
  let scale = 0, bias = 0;
  for (let i = 0; i < h.hx.length; ++i) {
    const hx = h.hx[i], hz = h.hz[i];
    const vh = vx * hx + vz * hz;
    const lz = 2 * vh * hz - vz;  // l = reflect(-v, h)
    if (lz <= 0 || vh <= 0) continue;
    const g2 = 1 / (1 + lambdaV + smithLambda(lz, h.alpha2));
    const gVis = (g2 * vh) / (hz * nv);
    const m = 1 - vh, m2 = m * m;
    const fc = m2 * m2 * m;
    scale += (1 - fc) * gVis;
    bias += fc * gVis;
  }
  return [scale / h.hx.length, bias / h.hx.length];
}

/** (scale, bias) of the split-sum integral at one (n.v, roughness), in double. */
export function integrateDfg(nDotV, roughness, samples) { return integrateWith(nDotV, halfVectors(roughness, samples)); }

/** size x size (scale, bias) float pairs, x = N.V, y = roughness at texel centres, row 0 first. */
export function makeDfgTable(size = DFG_TABLE_SIZE, samples = DFG_TABLE_SAMPLES) {
  const out = new Float32Array(size * size * 2);
  for (let y = 0; y < size; ++y) {
    const h = halfVectors((y + 0.5) / size, samples);
    for (let x = 0; x < size; ++x) {
      const [s, b] = integrateWith((x + 0.5) / size, h);
      out[2 * (x + size * y)] = s;
      out[2 * (x + size * y) + 1] = b;
    }
  }
  return out;
}
