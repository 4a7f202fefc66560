// Clip planes fitted to the scene (runtime/src/camera.cpp's farthest_view_depth and
// fit_clip_planes), in the same float32 steps: an explicit orbit's near and far hug what it sees,
// so the depth buffer and the sun's cascades spend their precision on the scene.
import {eyePosition, projectionMatrix, viewMatrix} from './camera.js';
import {frustumFromMatrix} from './cull.js';
import {add, cross, dot, length, multiply, normalize, scale, sub} from './math.js';

const f = Math.fround;
/** The near plane is at least far times this (the eye inside a box asks for near = 0). */
export const MIN_NEAR_OVER_FAR = f(1e-5);

const corner = (n, k) => [(k & 1) ? n.aabbMax[0] : n.aabbMin[0], (k & 2) ? n.aabbMax[1] : n.aabbMin[1], (k & 4) ? n.aabbMax[2] : n.aabbMin[2]];

/** The largest view depth of any box corner of a node that has submeshes (0: none in front). */
export function farthestViewDepth(camera, mesh) {
  const eye = eyePosition(camera), forward = normalize(sub(camera.target, eye));
  let far = 0;
  for (const n of mesh.nodes) {
    if (n.submeshCount === 0) continue;
    for (let k = 0; k < 8; ++k) far = Math.max(far, dot(sub(corner(n, k), eye), forward));
  }
  return far;
}

// The smallest view depth over the part of the box [lo, hi] inside the pyramid of the frustum's
// four side planes, or null when empty: a linear program in three variables solved by visiting
// the vertices of the region (every feasible intersection of three of its ten planes).
function nearestDepthInView(frustum, lo, hi, eye, forward) {
  const planes = [[1, 0, 0, -lo[0]], [-1, 0, 0, hi[0]], [0, 1, 0, -lo[1]], [0, -1, 0, hi[1]], [0, 0, 1, -lo[2]], [0, 0, -1, hi[2]]];
  for (let k = 0; k < 4; ++k) {
    const p = frustum[k];
    const n = f(Math.sqrt(f(f(f(p[0] * p[0]) + f(p[1] * p[1])) + f(p[2] * p[2]))));
    planes.push([f(p[0] / n), f(p[1] / n), f(p[2] / n), f(p[3] / n)]);
  }
  const tolerance = f(f(-1e-5) * Math.max(length(sub(hi, lo)), length(sub(eye, lo)), f(1e-3)));
  let best = null;
  for (let a = 0; a < 10; ++a)
    for (let b = a + 1; b < 10; ++b)
      for (let c = b + 1; c < 10; ++c) {
        const na = planes[a].slice(0, 3), nb = planes[b].slice(0, 3), nc = planes[c].slice(0, 3);
        const bc = cross(nb, nc), ca = cross(nc, na), ab = cross(na, nb);
        const det = dot(na, bc);
        if (Math.abs(det) < f(1e-6)) continue;
        // n_i . p = -d_i for the three planes (Cramer's rule as cross products).
        const p = scale(add(add(scale(bc, -planes[a][3]), scale(ca, -planes[b][3])), scale(ab, -planes[c][3])), f(1 / det));
        if (planes.some((q) => f(f(f(f(q[0] * p[0]) + f(q[1] * p[1])) + f(q[2] * p[2])) + q[3]) < tolerance)) continue;
        const d = dot(sub(p, eye), forward);
        if (best === null || d < best) best = d;
      }
  return best;
}

/** camera.cpp's fit_clip_planes: far 1% past the farthest box corner, near 1% before the nearest visible box point. */
export function fitClipPlanes(camera, mesh, aspect) {
  const c = {...camera};
  const eye = eyePosition(c), forward = normalize(sub(c.target, eye));
  let far = farthestViewDepth(c, mesh);
  if (far <= 0) return c;  // empty, or everything behind the camera: nothing to keep
  far = f(far * f(1.01));
  const floor = f(far * MIN_NEAR_OVER_FAR);
  c.near = floor;
  c.far = far;
  const frustum = frustumFromMatrix(multiply(projectionMatrix(c, aspect), viewMatrix(c)));
  let near = far;
  for (const n of mesh.nodes) {
    if (n.submeshCount === 0) continue;
    const d = nearestDepthInView(frustum, n.aabbMin, n.aabbMax, eye, forward);
    if (d !== null) near = Math.min(near, d);
  }
  c.near = Math.max(floor, f(f(0.99) * near));
  return c;
}
