// Per-node frustum culling (runtime/src/cull.cpp): the six planes of a view-projection matrix
// (Gribb and Hartmann 2001, section 2, OpenGL clip space) and the p-vertex box test.
const f = Math.fround;

export function frustumFromMatrix(m) {
  const row = (r) => [m[r], m[4 + r], m[8 + r], m[12 + r]];
  const r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
  const planes = [];
  for (const [r, sign] of [[r0, 1], [r0, -1], [r1, 1], [r1, -1], [r2, 1], [r2, -1]]) planes.push(r3.map((v, i) => f(v + sign * r[i])));
  return planes;
}

export function boxVisible(planes, lo, hi) {
  for (const p of planes) {
    const x = p[0] >= 0 ? hi[0] : lo[0], y = p[1] >= 0 ? hi[1] : lo[1], z = p[2] >= 0 ? hi[2] : lo[2];
    if (f(f(f(f(p[0] * x) + f(p[1] * y)) + f(p[2] * z)) + p[3]) < 0) return false;
  }
  return true;
}
