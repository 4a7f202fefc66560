// The shadow passes of one frame (runtime/src/shadow_plan.cpp, pure, no GL), in the same float32
// steps: which lights cast, the camera of each depth pass (the sun's cascades over the camera's
// view depths, one orthographic tile per other directional, a perspective tile per spot and rect
// light, six 90-degree faces per point light), its atlas tile and the nodes it culls. `dump`
// prints them as SHADOW_PASS lines, the renderer draws them.
import {eyePosition, sceneBounds, viewMatrix} from './camera.js';
import {farthestViewDepth} from './clip_planes.js';
import {boxVisible, frustumFromMatrix} from './cull.js';
import {MAX_PUNCTUAL_LIGHTS, shadowCasters} from './lights.js';
import {add, cross, dot, length, lookAt, multiply, normalize, orthographic, perspective, scale, sub} from './math.js';

const f = Math.fround;
const DEG = f(f(3.14159265) / 180);
const RECT_SHADOW_FOV_DEG = 120;
const MAX_ATLAS_SIDE = 8192;
export const MAX_CASCADES = 4;
export const MAX_POINT_CASTERS = 4;
export const POINT_TILE_SIZE = 512;
/** A cascade covers at most this ratio of far to near view depth. */
export const CASCADE_DEPTH_RATIO = 8;
/** Weight of the logarithmic split in the practical split scheme (PSSM, Zhang et al. 2006). */
export const CASCADE_LAMBDA = f(0.75);

/** The six faces' view directions and up vectors (+x, -x, +y, -y, +z, -z), as look_at takes them. */
export const CUBE_FACES = [
  {forward: [1, 0, 0], up: [0, -1, 0]}, {forward: [-1, 0, 0], up: [0, -1, 0]}, {forward: [0, 1, 0], up: [0, 0, 1]},
  {forward: [0, -1, 0], up: [0, 0, -1]}, {forward: [0, 0, 1], up: [0, -1, 0]}, {forward: [0, 0, -1], up: [0, -1, 0]}
];

/** The first directional light is the sun, the last rect light the area light, the next four others the punctual slots. */
export function lightSlots(lights) {
  const s = {sun: -1, rect: -1, punctual: []};
  lights.forEach((l, i) => {
    if (l.kind === 'directional' && s.sun < 0)
      s.sun = i;
    else if (l.kind === 'rect')
      s.rect = i;
    else if (s.punctual.length < MAX_PUNCTUAL_LIGHTS)
      s.punctual.push(i);
  });
  return s;
}

function sceneSphere(mesh) {
  const b = sceneBounds(mesh);
  return {centre: b.empty ? [0, 0, 0] : b.center, radius: Math.max(b.empty ? 1 : b.radius, f(1e-3))};
}

const upFor = (dir) => (Math.abs(dir[1]) > f(0.99) ? [0, 0, 1] : [0, 1, 0]);

function transformPoint(m, p) {
  const r = [0, 0];
  for (let row = 0; row < 2; ++row) r[row] = f(f(f(f(m[row] * p[0]) + f(m[4 + row] * p[1])) + f(m[8 + row] * p[2])) + m[12 + row]);
  return r;
}

// An orthographic camera along `dir` around the sphere `s`, deep enough for the whole scene; its
// box across is the sphere's square or, given `fit` points, their light-space bounds inside it.
function orthoAround(dir, s, scene, fit, pass) {
  const reach = f(f(1.05) * scene.radius);
  const back = f(length(sub(s.centre, scene.centre)) + f(2 * Math.max(s.radius, reach)));
  const eye = sub(s.centre, scale(dir, back));
  const sceneDepth = dot(sub(scene.centre, eye), dir);
  pass.near = Math.max(f(f(1e-3) * back), f(sceneDepth - f(f(1.5) * reach)));
  pass.far = Math.max(f(sceneDepth + f(f(1.5) * reach)), f(back + s.radius));
  const view = lookAt(eye, s.centre, upFor(dir));
  let l = -s.radius, r = s.radius, b = -s.radius, t = s.radius;
  if (fit.length) {
    let x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
    for (const p of fit) {
      const q = transformPoint(view, p);
      x0 = Math.min(x0, q[0]);
      x1 = Math.max(x1, q[0]);
      y0 = Math.min(y0, q[1]);
      y1 = Math.max(y1, q[1]);
    }
    const margin = f(f(0.025) * Math.max(f(x1 - x0), f(y1 - y0)));  // PCF taps at the edge
    l = Math.max(l, f(x0 - margin));
    r = Math.min(r, f(x1 + margin));
    b = Math.max(b, f(y0 - margin));
    t = Math.min(t, f(y1 + margin));
    if (!(l < r && b < t)) {  // the slice misses the scene's square: keep the square
      l = b = -s.radius;
      r = t = s.radius;
    }
  }
  pass.texelWorld = Math.max(f(r - l), f(t - b));  // / tile size later
  return multiply(orthographic(l, r, b, t, pass.near, pass.far), view);
}

function perspectivePlanes(pos, range, scene, pass) {
  let far = range > 0 ? range : f(length(sub(scene.centre, pos)) + scene.radius);
  pass.near = Math.max(f(0.05), f(far / 1000));
  pass.far = Math.max(far, f(2 * pass.near));
}

function cascadeSplits(n, fa, count) {
  const d = [];
  for (let i = 0; i <= count; ++i) {
    const t = f(i / count);
    d.push(f(f(f(CASCADE_LAMBDA * n) * f(Math.pow(f(fa / n), t))) + f(f(1 - CASCADE_LAMBDA) * f(n + f(f(fa - n) * t)))));
  }
  d[0] = n;
  d[count] = fa;
  return d;
}

function sliceCorners(cam, aspect, a, b) {
  const eye = eyePosition(cam), v = viewMatrix(cam);
  const right = [v[0], v[4], v[8]], up = [v[1], v[5], v[9]], fwd = [-v[2], -v[6], -v[10]];
  const t = f(Math.tan(f(f(cam.fovyDeg * DEG) / 2)));
  const corners = [];
  for (let k = 0; k < 8; ++k) {
    const d = (k & 4) ? b : a, sx = (k & 1) ? 1 : -1, sy = (k & 2) ? 1 : -1;
    corners.push(add(add(add(eye, scale(fwd, d)), scale(right, f(f(f(sx * d) * t) * aspect))), scale(up, f(f(sy * d) * t))));
  }
  return corners;
}

function boundingSphere(points) {
  let mean = [0, 0, 0];
  const w = f(1 / points.length);
  for (const p of points) mean = add(mean, scale(p, w));
  let r = 0;
  for (const p of points) r = Math.max(r, length(sub(p, mean)));
  return {centre: mean, radius: r};
}

function finishPass(p, mesh, cull) {
  const frustum = frustumFromMatrix(p.viewProjection);
  p.culledNodes = 0;
  p.visible = mesh.nodes.map((n) => {
    if (!cull) return true;
    const v = boxVisible(frustum, n.aabbMin, n.aabbMax);
    if (!v) ++p.culledNodes;
    return v;
  });
  p.draws = 0;
  for (const s of mesh.submeshes)
    if (s.node < p.visible.length && p.visible[s.node] && mesh.materials[s.material].alphaMode !== 2) ++p.draws;
}

const newPass = (light, kind) => ({
  light,
  kind,
  cascade: -1,
  cascadeCount: 0,
  face: -1,
  tile: 0,
  viewProjection: null,
  eye: [0, 0, 0],
  near: 0,
  far: 0,
  splitNear: 0,
  splitFar: 0,
  texelWorld: 0
});

/**
 * @param {{mesh: object, lights: object[], camera?: object|null, aspect?: number, tileSize?: number, maxCascades?: number, cull?: boolean}} input
 * @returns the plan: passes (the sun's cascades, the other depth passes in light order, the point
 *   faces), depthTiles, depthColumns, depthTileSize, pointCasters, slots, slotTile, slotPoint,
 *   sunCascades, rectTile, casters (lights with a pass)
 */
export function planShadows(input) {
  const {mesh, lights} = input;
  const aspect = input.aspect ?? 1, tileSize = input.tileSize ?? 1024, cull = input.cull ?? true;
  const plan = {
    passes: [],
    depthTiles: 0,
    depthColumns: 0,
    depthTileSize: 0,
    pointCasters: 0,
    slots: lightSlots(lights),
    slotTile: [-1, -1, -1, -1],
    slotPoint: [-1, -1, -1, -1],
    sunCascades: 0,
    rectTile: -1,
    casters: 0
  };
  const casts = shadowCasters(lights);
  const scene = sceneSphere(mesh);
  const depth = [], point = [];

  // The sun: cascades over the camera's view depths inside the scene.
  if (plan.slots.sun >= 0 && casts[plan.slots.sun]) {
    const sun = lights[plan.slots.sun], cam = input.camera ?? null;
    let n = 0, fa = 0, count = 1;
    if (cam) {
      n = cam.near;
      fa = Math.min(cam.far, farthestViewDepth(cam, mesh));
      if (fa > n && n > 0 && f(fa / n) > CASCADE_DEPTH_RATIO)
        count = Math.min(
            Math.min(Math.max(input.maxCascades ?? MAX_CASCADES, 1), MAX_CASCADES),
            Math.ceil(f(f(Math.log(f(fa / n))) / f(Math.log(CASCADE_DEPTH_RATIO)))));
    }
    const splits = count > 1 ? cascadeSplits(n, fa, count) : [n, fa];
    for (let c = 0; c < count; ++c) {
      const p = newPass(plan.slots.sun, 'directional');
      p.cascade = c;
      p.cascadeCount = count;
      p.splitNear = splits[c];
      p.splitFar = splits[c + 1];
      let s = scene, fit = [];
      if (count > 1) {
        fit = sliceCorners(cam, aspect, p.splitNear, p.splitFar);
        s = boundingSphere(fit);
        if (s.radius >= scene.radius) s = scene;  // a slice wider than the scene: the scene's box
      }
      s = {centre: s.centre, radius: f(s.radius * f(1.05))};
      p.viewProjection = orthoAround(sun.direction, s, scene, fit, p);
      depth.push(p);
    }
    plan.sunCascades = count;
  }

  // The punctual slots, then the rect light.
  const order = [...plan.slots.punctual];
  if (plan.slots.rect >= 0) order.push(plan.slots.rect);
  order.forEach((li, k) => {
    if (!casts[li]) return;
    const l = lights[li], isSlot = k < plan.slots.punctual.length;
    const p = newPass(li, l.kind);
    p.eye = l.position;
    if (l.kind === 'point') {
      if (plan.pointCasters >= MAX_POINT_CASTERS) return;
      const caster = plan.pointCasters++;
      plan.slotPoint[k] = caster;
      perspectivePlanes(l.position, l.range, scene, p);
      p.texelWorld = f(2 / POINT_TILE_SIZE);
      CUBE_FACES.forEach((cf, face) => {
        const q = {...p, face, tile: caster * 6 + face};
        q.viewProjection = multiply(perspective(f(90 * DEG), 1, q.near, q.far), lookAt(l.position, add(l.position, cf.forward), cf.up));
        point.push(q);
      });
      return;
    }
    if (l.kind === 'directional') {
      p.viewProjection = orthoAround(l.direction, {centre: scene.centre, radius: f(scene.radius * f(1.05))}, scene, [], p);
    } else {
      const spot = l.kind === 'spot';
      const axis = spot ? l.direction : normalize(cross(l.ex, l.ey));
      perspectivePlanes(l.position, spot ? l.range : 0, scene, p);
      const fov = spot ? f(Math.min(f(2 * l.outerDeg), 170) * DEG) : f(RECT_SHADOW_FOV_DEG * DEG);
      p.viewProjection = multiply(perspective(fov, 1, p.near, p.far), lookAt(l.position, add(l.position, axis), upFor(axis)));
      p.texelWorld = f(2 * f(Math.tan(f(fov / 2))));
    }
    if (isSlot)
      plan.slotTile[k] = depth.length;
    else
      plan.rectTile = depth.length;
    depth.push(p);
  });

  plan.depthTiles = depth.length;
  if (depth.length > 0) {
    plan.depthColumns = Math.ceil(Math.sqrt(depth.length));
    plan.depthTileSize = Math.min(tileSize, Math.floor(MAX_ATLAS_SIDE / plan.depthColumns));
  }
  depth.forEach((p, i) => {
    p.tile = i;
    p.texelWorld = f(p.texelWorld / plan.depthTileSize);
  });
  for (const p of depth) finishPass(p, mesh, cull);
  for (const p of point) finishPass(p, mesh, cull);
  plan.passes = [...depth, ...point];
  plan.casters = new Set(plan.passes.map((p) => p.light)).size;
  return plan;
}
