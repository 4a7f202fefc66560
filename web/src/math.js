// Vectors and column-major 4x4 matrices in float32 arithmetic (every operation rounded with
// Math.fround), as runtime/include/verve/runtime/math.h computes them in C++ float: culling
// decisions and the stream built from them then agree with the C++ runtime's bit for bit in all
// but pathological cases (sin/cos may differ in the last bit between libm and V8).
const f = Math.fround;

export const vec3 = (x = 0, y = 0, z = 0) => [f(x), f(y), f(z)];
export const add = (a, b) => [f(a[0] + b[0]), f(a[1] + b[1]), f(a[2] + b[2])];
export const sub = (a, b) => [f(a[0] - b[0]), f(a[1] - b[1]), f(a[2] - b[2])];
export const scale = (a, s) => [f(a[0] * s), f(a[1] * s), f(a[2] * s)];
export const dot = (a, b) => f(f(f(a[0] * b[0]) + f(a[1] * b[1])) + f(a[2] * b[2]));
export const cross = (a, b) => [f(f(a[1] * b[2]) - f(a[2] * b[1])), f(f(a[2] * b[0]) - f(a[0] * b[2])), f(f(a[0] * b[1]) - f(a[1] * b[0])), ];
export const length = (a) => f(Math.sqrt(dot(a, a)));
export function normalize(a) {
  const l = length(a);
  return l > 0 ? scale(a, f(1 / l)) : a;
}

export const identity = () => new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);

/** a * b (column-major: element (row r, column c) at m[c * 4 + r]). */
export function multiply(a, b) {
  const r = new Float32Array(16);
  for (let c = 0; c < 4; ++c)
    for (let row = 0; row < 4; ++row) {
      let s = 0;
      for (let k = 0; k < 4; ++k) s = f(s + f(a[k * 4 + row] * b[c * 4 + k]));
      r[c * 4 + row] = s;
    }
  return r;
}

/** Right-handed view matrix (camera looks down -z), as gluLookAt. */
export function lookAt(eye, target, up) {
  const fw = normalize(sub(target, eye));
  const s = normalize(cross(fw, up));
  const u = cross(s, fw);
  return new Float32Array([s[0], u[0], -fw[0], 0, s[1], u[1], -fw[1], 0, s[2], u[2], -fw[2], 0, -dot(s, eye), -dot(u, eye), dot(fw, eye), 1]);
}

/** OpenGL clip space (z in [-1, 1]); fovy in radians. */
export function perspective(fovy, aspect, near, far) {
  const t = f(1 / f(Math.tan(f(fovy / 2))));
  return new Float32Array(
      [f(t / aspect), 0, 0, 0, 0, t, 0, 0, 0, 0, f(f(far + near) / f(near - far)), -1, 0, 0, f(f(f(2 * far) * near) / f(near - far)), 0]);
}

export function orthographic(l, r, b, t, n, fa) {
  return new Float32Array([
    f(2 / f(r - l)), 0, 0, 0, 0, f(2 / f(t - b)), 0, 0, 0, 0, f(-2 / f(fa - n)), 0, f(-f(r + l) / f(r - l)), f(-f(t + b) / f(t - b)),
    f(-f(fa + n) / f(fa - n)), 1
  ]);
}

/** Inverse by cofactors (renderer.cpp's inverse, for the background's inverse view-projection). */
export function invert(m) {
  const inv = new Float64Array(16);
  inv[0] = m[5] * m[10] * m[15] - m[5] * m[11] * m[14] - m[9] * m[6] * m[15] + m[9] * m[7] * m[14] + m[13] * m[6] * m[11] - m[13] * m[7] * m[10];
  inv[4] = -m[4] * m[10] * m[15] + m[4] * m[11] * m[14] + m[8] * m[6] * m[15] - m[8] * m[7] * m[14] - m[12] * m[6] * m[11] + m[12] * m[7] * m[10];
  inv[8] = m[4] * m[9] * m[15] - m[4] * m[11] * m[13] - m[8] * m[5] * m[15] + m[8] * m[7] * m[13] + m[12] * m[5] * m[11] - m[12] * m[7] * m[9];
  inv[12] = -m[4] * m[9] * m[14] + m[4] * m[10] * m[13] + m[8] * m[5] * m[14] - m[8] * m[6] * m[13] - m[12] * m[5] * m[10] + m[12] * m[6] * m[9];
  inv[1] = -m[1] * m[10] * m[15] + m[1] * m[11] * m[14] + m[9] * m[2] * m[15] - m[9] * m[3] * m[14] - m[13] * m[2] * m[11] + m[13] * m[3] * m[10];
  inv[5] = m[0] * m[10] * m[15] - m[0] * m[11] * m[14] - m[8] * m[2] * m[15] + m[8] * m[3] * m[14] + m[12] * m[2] * m[11] - m[12] * m[3] * m[10];
  inv[9] = -m[0] * m[9] * m[15] + m[0] * m[11] * m[13] + m[8] * m[1] * m[15] - m[8] * m[3] * m[13] - m[12] * m[1] * m[11] + m[12] * m[3] * m[9];
  inv[13] = m[0] * m[9] * m[14] - m[0] * m[10] * m[13] - m[8] * m[1] * m[14] + m[8] * m[2] * m[13] + m[12] * m[1] * m[10] - m[12] * m[2] * m[9];
  inv[2] = m[1] * m[6] * m[15] - m[1] * m[7] * m[14] - m[5] * m[2] * m[15] + m[5] * m[3] * m[14] + m[13] * m[2] * m[7] - m[13] * m[3] * m[6];
  inv[6] = -m[0] * m[6] * m[15] + m[0] * m[7] * m[14] + m[4] * m[2] * m[15] - m[4] * m[3] * m[14] - m[12] * m[2] * m[7] + m[12] * m[3] * m[6];
  inv[10] = m[0] * m[5] * m[15] - m[0] * m[7] * m[13] - m[4] * m[1] * m[15] + m[4] * m[3] * m[13] + m[12] * m[1] * m[7] - m[12] * m[3] * m[5];
  inv[14] = -m[0] * m[5] * m[14] + m[0] * m[6] * m[13] + m[4] * m[1] * m[14] - m[4] * m[2] * m[13] - m[12] * m[1] * m[6] + m[12] * m[2] * m[5];
  inv[3] = -m[1] * m[6] * m[11] + m[1] * m[7] * m[10] + m[5] * m[2] * m[11] - m[5] * m[3] * m[10] - m[9] * m[2] * m[7] + m[9] * m[3] * m[6];
  inv[7] = m[0] * m[6] * m[11] - m[0] * m[7] * m[10] - m[4] * m[2] * m[11] + m[4] * m[3] * m[10] + m[8] * m[2] * m[7] - m[8] * m[3] * m[6];
  inv[11] = -m[0] * m[5] * m[11] + m[0] * m[7] * m[9] + m[4] * m[1] * m[11] - m[4] * m[3] * m[9] - m[8] * m[1] * m[7] + m[8] * m[3] * m[5];
  inv[15] = m[0] * m[5] * m[10] - m[0] * m[6] * m[9] - m[4] * m[1] * m[10] + m[4] * m[2] * m[9] + m[8] * m[1] * m[6] - m[8] * m[2] * m[5];
  const det = m[0] * inv[0] + m[1] * inv[4] + m[2] * inv[8] + m[3] * inv[12];
  return Float32Array.from(inv, (v) => v / det);
}
