// Split-sum DFG table (runtime/src/dfg.cpp: Karis 2013, "Real Shading in Unreal Engine 4",
// "Environment BRDF"; height-correlated Smith G2, Heitz 2014 eq. 99; GGX importance sampling,
// Walter et al. 2007 eq. 35-36, over a Hammersley set), computed in double as the C++ one, for
// environments whose .venv stores no DFGL chunk.
function radicalInverse(bits) {
  bits = ((bits << 16) | (bits >>> 16)) >>> 0;
  bits = (((bits & 0x55555555) << 1) | ((bits & 0xaaaaaaaa) >>> 1)) >>> 0;
  bits = (((bits & 0x33333333) << 2) | ((bits & 0xcccccccc) >>> 2)) >>> 0;
  bits = (((bits & 0x0f0f0f0f) << 4) | ((bits & 0xf0f0f0f0) >>> 4)) >>> 0;
  bits = (((bits & 0x00ff00ff) << 8) | ((bits & 0xff00ff00) >>> 8)) >>> 0;
  return Math.fround(bits * 2.3283064365386963e-10);
}

function smithLambda(cosTheta, alpha) {
  const c2 = cosTheta * cosTheta;
  const tan2 = Math.max(0, 1 - c2) / Math.max(c2, 1e-12);
  return 0.5 * (Math.sqrt(1 + alpha * alpha * tan2) - 1);
}

export function integrateDfg(nDotV, roughness, samples) {
  const alpha = Math.max(1e-4, roughness * roughness);
  const nv = Math.min(Math.max(nDotV, 1e-4), 1);
  const vx = Math.sqrt(1 - nv * nv), vz = nv;
  let scale = 0, bias = 0;
  for (let i = 0; i < samples; ++i) {
    const u1 = (i + 0.5) / samples, u2 = radicalInverse(i);
    const cosH = Math.sqrt((1 - u1) / (1 + (alpha * alpha - 1) * u1));
    const sinH = Math.sqrt(Math.max(0, 1 - cosH * cosH));
    const phi = 2 * Math.PI * u2;
    const hx = sinH * Math.cos(phi), hz = cosH;
    const vh = vx * hx + vz * hz;
    const lz = 2 * vh * hz - vz;
    if (lz <= 0 || vh <= 0) continue;
    const g2 = 1 / (1 + smithLambda(nv, alpha) + smithLambda(lz, alpha));
    const gVis = (g2 * vh) / (hz * nv);
    const fc = Math.pow(1 - vh, 5);
    scale += (1 - fc) * gVis;
    bias += fc * gVis;
  }
  return [Math.fround(scale / samples), Math.fround(bias / samples)];
}

/** size x size (scale, bias) pairs, x = N.V, y = roughness at texel centres, row 0 first. */
export function makeDfgTable(size, samples) {
  const out = new Float32Array(size * size * 2);
  for (let y = 0; y < size; ++y)
    for (let x = 0; x < size; ++x) {
      const [s, b] = integrateDfg(Math.fround((x + 0.5) / size), Math.fround((y + 0.5) / size), samples);
      out[2 * (x + size * y)] = s;
      out[2 * (x + size * y) + 1] = b;
    }
  return out;
}
