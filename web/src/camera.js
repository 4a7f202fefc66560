// The preview camera (runtime/src/camera.cpp): an orbit around a target, its automatic framing,
// and vpreview's resolution of an explicit --camera YAW,PITCH,DISTANCE (runtime/src/preview.cpp).
import {add, length, lookAt, perspective, scale, sub, vec3} from './math.js';

const f = Math.fround;
const radians = (deg) => f(f(deg * f(Math.PI)) / 180);

/** @typedef {{target: number[], yawDeg: number, pitchDeg: number, distance: number, fovyDeg: number, near: number, far: number}} Camera */

export const defaultCamera = () => ({target: vec3(), yawDeg: 30, pitchDeg: -20, distance: 3, fovyDeg: 45, near: f(0.05), far: 100});

/** Union of the boxes of nodes that have submeshes; {empty: true} when none. */
export function sceneBounds(mesh) {
  const min = vec3(1e30, 1e30, 1e30), max = vec3(-1e30, -1e30, -1e30);
  for (const n of mesh.nodes) {
    if (n.submeshCount === 0) continue;
    for (let k = 0; k < 3; ++k) {
      min[k] = Math.min(min[k], n.aabbMin[k]);
      max[k] = Math.max(max[k], n.aabbMax[k]);
    }
  }
  const empty = min[0] > max[0];
  return {min, max, empty, center: scale(add(min, max), 0.5), radius: f(length(sub(max, min)) * 0.5)};
}

/** `--camera auto`: the bounding sphere in view with a 10% margin, clip planes around it. */
export function autoCamera(bounds, aspect) {
  const c = defaultCamera();
  if (bounds.empty) return c;
  c.target = bounds.center;
  const radius = Math.max(bounds.radius, f(1e-3));
  const halfV = f(radians(c.fovyDeg) / 2);
  const halfH = f(Math.atan(f(f(Math.tan(halfV)) * aspect)));
  const half = Math.min(halfV, halfH);
  c.distance = f(f(f(1.1) * radius) / f(Math.sin(half)));
  c.near = Math.max(f(c.distance - f(2 * radius)), f(c.distance * f(1e-3)));
  c.far = f(c.distance + f(2 * radius));
  return c;
}

/**
 * An explicit orbit looks at the scene's centre with the default clip planes; callers fit them to
 * the scene with clip_planes.js's fitClipPlanes (preview.cpp does so for every explicit view).
 */
export function orbitCamera(bounds, yawDeg, pitchDeg, distance) {
  const c = {...defaultCamera(), yawDeg: f(yawDeg), pitchDeg: f(pitchDeg), distance: f(distance)};
  if (!bounds.empty) c.target = bounds.center;
  return c;
}

export function eyePosition(c) {
  const yaw = radians(c.yawDeg), pitch = radians(c.pitchDeg);
  // Pitch < 0 puts the eye above the target, looking down.
  const cp = f(Math.cos(pitch));
  const offset = [f(f(Math.sin(yaw)) * cp), f(-f(Math.sin(pitch))), f(f(Math.cos(yaw)) * cp)];
  return add(c.target, scale(offset, c.distance));
}

export const viewMatrix = (c) => lookAt(eyePosition(c), c.target, [0, 1, 0]);
export const projectionMatrix = (c, aspect) => perspective(radians(c.fovyDeg), aspect, c.near, c.far);
export const rotated = (c, yawDeg) => ({...c, yawDeg: f(c.yawDeg + yawDeg)});
