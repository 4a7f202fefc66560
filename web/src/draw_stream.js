// The draw-command stream (runtime/src/draw_stream.cpp), built by the same rules: per-node
// frustum culling first; visible submeshes grouped by variant in increasing bits (one
// SET_PIPELINE each) after the shadow plan (shadow_plan.js), SET_LIGHTS and BIND_IBL after every switch (program state), opaque draws in
// file order then blended ones farthest first; instanced nodes give one instanced draw. `dump`
// prints the same text as `vpreview --stream`.
import {boxVisible, frustumFromMatrix} from './cull.js';
import {hasAreaLight} from './lights.js';
import {dot, sub} from './math.js';
import {MAX_CASCADES, planShadows} from './shadow_plan.js';
import {variantText} from './vmesh.js';

const f = Math.fround;

/**
 * @param {{mesh: object, viewProjection: Float32Array, eye: number[], lights: object[], iblLevels: number, cull?: boolean,
 *   camera?: object, aspect?: number, shadowTileSize?: number, maxCascades?: number, fog?: boolean}} input
 */
export function buildStream(input) {
  const {mesh, lights} = input;
  const shadows = planShadows({
    mesh,
    lights,
    camera: input.camera ?? null,
    aspect: input.aspect ?? 1,
    tileSize: input.shadowTileSize ?? 1024,
    maxCascades: input.maxCascades ?? MAX_CASCADES,
    cull: input.cull !== false
  });
  const stream = {
    commands: [],
    programs: [],
    lights,
    iblLevels: input.iblLevels,
    culledNodes: 0,
    shadows,
    features: {areaLight: hasAreaLight(lights), shadow: shadows.depthTiles > 0, pointShadow: shadows.pointCasters > 0, fog: !!input.fog}
  };
  const frustum = frustumFromMatrix(input.viewProjection);
  const visible = mesh.nodes.map((node) => {
    if (input.cull === false) return true;
    const v = boxVisible(frustum, node.aabbMin, node.aabbMax);
    if (!v) ++stream.culledNodes;
    return v;
  });
  const groups = new Map();
  mesh.submeshes.forEach((s, i) => {
    if (s.node < visible.length && visible[s.node]) {
      if (!groups.has(s.variantBits)) groups.set(s.variantBits, []);
      groups.get(s.variantBits).push(i);
    }
  });
  const distance2 = (s) => {
    const n = mesh.nodes[mesh.submeshes[s].node];
    const c = [0, 1, 2].map((k) => f(f(n.aabbMin[k] + n.aabbMax[k]) / 2));
    const d = sub(c, input.eye);
    return dot(d, d);
  };
  const blended = (s) => mesh.materials[mesh.submeshes[s].material].alphaMode === 2;
  for (const list of groups.values())
    list.sort((a, b) => {
      // Array.prototype.sort is stable (ES2019), as std::stable_sort.
      if (blended(a) !== blended(b)) return blended(a) ? 1 : -1;
      if (!blended(a)) return 0;
      const da = distance2(a), db = distance2(b);
      return da > db ? -1 : db > da ? 1 : 0;
    });
  for (const bits of [...groups.keys()].sort((a, b) => a - b)) {
    const program = stream.programs.length;
    stream.programs.push(bits);
    stream.commands.push({op: 'SET_PIPELINE', variantBits: bits, program});
    stream.commands.push({op: 'SET_LIGHTS', variantBits: bits, program});
    stream.commands.push({op: 'BIND_IBL', variantBits: bits, program});
    for (const s of groups.get(bits)) {
      const sub_ = mesh.submeshes[s], node = mesh.nodes[sub_.node];
      const draw = {
        op: node.instanceCount > 0 ? 'DRAW_PBR_INSTANCED' : 'DRAW_PBR',
        variantBits: bits,
        program,
        node: sub_.node,
        submesh: s,
        indexCount: sub_.indices.length,
        firstInstance: node.firstInstance,
        instanceCount: node.instanceCount
      };
      stream.commands.push(draw);
    }
  }
  return stream;
}

function quoted(s) {
  let out = '"';
  for (const c of s) {
    if (c === '\n') {
      out += '\\n';
      continue;
    }
    if (c === '"' || c === '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

const FACES = ['+x', '-x', '+y', '-y', '+z', '-z'];

/** The shadow passes (SHADOW_PASS lines), then one command per line: the text of `vpreview --stream` (draw_stream.cpp's dump). */
export function dump(stream, mesh) {
  let out = '';
  for (const p of stream.shadows.passes) {
    out += `SHADOW_PASS light=${p.light} kind=${p.kind}`;
    if (p.cascade >= 0) out += ` cascade=${p.cascade}/${p.cascadeCount}`;
    if (p.face >= 0) out += ` face=${FACES[p.face]}`;
    out += ` tile=${p.tile} culled=${p.culledNodes} draws=${p.draws}\n`;
  }
  for (const c of stream.commands) {
    out += c.op;
    if (c.op === 'SET_PIPELINE')
      out += ` program=${c.program} variant=${variantText(c.variantBits)}`;
    else if (c.op === 'SET_LIGHTS') {
      const kinds = stream.lights.map((l) => l.kind).join(',');
      out += ` count=${stream.lights.length} kinds=${kinds || 'none'} shadow=${stream.shadows.casters} area=${stream.features.areaLight ? 1 : 0}`;
    } else if (c.op === 'BIND_IBL')
      out += ` levels=${stream.iblLevels}`;
    else {
      out += ` node=${c.node} name=${quoted(mesh.nodes[c.node].name)} submesh=${c.submesh} indices=${c.indexCount}`;
      if (c.op === 'DRAW_PBR_INSTANCED') out += ` instances=${c.instanceCount}`;
    }
    out += '\n';
  }
  return out;
}
