// The invariants of a .vmesh model (docs/formats/vmesh.md, "Invariants"), checked in the order of
// formats/src/vmesh_model.cpp's validate(), each error located at the offending record.
import {fail} from './errors.js';
import {halfIsFinite} from './half.js';
import {ownPositions, sharedPositionsFinite} from './vmesh_geometry.js';

const KNOWN_VARIANT_BITS = 31;
const allFinite = (values) => {
  for (let i = 0; i < values.length; ++i)
    if (!Number.isFinite(values[i])) return false;
  return true;
};
const maxMipCount = (w, h) => {
  let n = 1;
  for (let m = Math.max(w, h); m > 1; m >>>= 1) ++n;
  return n;
};
const knownFilter = (f, min) => f === 0x2600 || f === 0x2601 || (min && f >= 0x2700 && f <= 0x2703);
const knownWrap = (w) => w === 0x2901 || w === 0x812f || w === 0x8370;
function det3(m) {
  // The upper-left 3x3 of a column-major 4x4, in double as the C++ reader computes it.
  const a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
  return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
}

/** The variant bits a submesh must carry (vmesh.md, "Variant bits"). */
export function deriveVariant(mesh, s) {
  let bits = 1;
  if (s.textures[2] !== -1) bits |= 2;
  if (s.textures[3] !== -1) bits |= 4;
  if (s.node < mesh.nodes.length && mesh.nodes[s.node].instanceCount > 0) bits |= 8;
  if (s.morphTargetCount > 0) bits |= 16;
  return bits;
}

export function validateMesh(mesh, at) {
  const ATTR = ['position', 'normal', 'tangent', 'uv0', 'uv1', 'color'], COMP = [3, 3, 4, 2, 2, 4];
  const SLOTS = ['base', 'metallic_roughness', 'normal', 'emissive', 'occlusion'];
  const nodeCount = mesh.nodes.length, submeshCount = mesh.submeshes.length;
  mesh.nodes.forEach((node, n) => {
    const who = `node ${n}`;
    if (node.firstSubmesh + node.submeshCount > submeshCount) fail('BadReference', at.node(n), `${who}: submesh range runs past the submesh table`);
    if (node.firstInstance + node.instanceCount > mesh.instances.length)
      fail('BadReference', at.node(n), `${who}: instance range runs past the instance table`);
    if (!allFinite(node.aabbMin) || !allFinite(node.aabbMax)) fail('BadValue', at.node(n), `${who}: bounding box is not finite`);
    for (let k = 0; k < 3; ++k)
      if (node.aabbMin[k] > node.aabbMax[k]) fail('BadValue', at.node(n), `${who}: bounding box min exceeds max`);
    for (let s = node.firstSubmesh; s < node.firstSubmesh + node.submeshCount; ++s)
      if (mesh.submeshes[s].node !== n)
        fail('BadReference', at.submesh(s), `submesh ${s} lies in the range of ${who} but names node ${mesh.submeshes[s].node}`);
  });

  mesh.submeshes.forEach((s, i) => {
    const bad = (code, what) => fail(code, at.submesh(i), `submesh ${i}: ${what}`);
    if (s.node >= nodeCount) bad('BadReference', `node ${s.node} does not exist`);
    const node = mesh.nodes[s.node];
    if (i < node.firstSubmesh || i >= node.firstSubmesh + node.submeshCount) bad('BadReference', 'is not in the submesh range of its node');
    if (s.material >= mesh.materials.length) bad('BadReference', `material ${s.material} does not exist`);
    if (s.vertexCount === 0) bad('BadValue', 'has no vertices');
    // A sharing submesh's arrays are its (earlier, checked) source's, of the same vertex count, so
    // they pass again; but for positions of its own (ownPositions), checked without computing them.
    const source = s.geometrySource >= 0 ? mesh.submeshes[s.geometrySource] : null;
    (source ?? s).attributes.forEach((stream, a) => {
      if (!stream) return;
      if (source) {
        if (a === 0 && ownPositions(s, source) && !sharedPositionsFinite(s)) bad('BadValue', `${ATTR[a]} stream holds NaN or Inf`);
        return;
      }
      if (stream.length !== s.vertexCount * COMP[a])
        bad('BadValue', `${ATTR[a]} stream has ${stream.length} floats, expected ${s.vertexCount} x ${COMP[a]}`);
      if (!allFinite(stream)) bad('BadValue', `${ATTR[a]} stream holds NaN or Inf`);
    });
    if (!(source ?? s).attributes[0]) bad('BadValue', 'has no position stream');
    if ((s.variantBits & ~KNOWN_VARIANT_BITS) !== 0) bad('BadValue', 'unknown variant bits set');
    const want = deriveVariant(mesh, s);
    if (s.variantBits !== want) bad('BadValue', `variant bits ${s.variantBits} do not match its textures, instances and morphs (${want})`);
    const hasTangent = !!s.attributes[2];
    if (hasTangent !== ((s.variantBits & 2) !== 0)) bad('BadValue', 'a tangent stream is stored exactly when the submesh has a normal map');
    // 65535 is the primitive-restart index WebGL2 always enables for u16 indices.
    if (s.indexSize === 2 && s.vertexCount > 65535) bad('BadValue', 'u16 indices need at most 65535 vertices');
    if (s.indices.length === 0 || s.indices.length % 3 !== 0) bad('BadValue', `index count ${s.indices.length} is not a positive multiple of 3`);
    const ix = s.indices, vc = s.vertexCount;
    for (let k = 0; !source && k < ix.length; ++k)
      if (ix[k] >= vc) bad('BadReference', `index ${k} is ${ix[k]}, but the submesh has ${vc} vertices`);
    s.textures.forEach((tex, t) => {
      if (tex === -1) return;
      if (tex < 0 || tex >= mesh.textures.length)
        bad('BadReference', `${SLOTS[t]} texture is ${tex}, but the file has ${mesh.textures.length} textures`);
      const set = mesh.materials[s.material].slots[t].texcoord;
      if (!s.attributes[set === 0 ? 3 : 4]) bad('BadValue', `${SLOTS[t]} texture samples uv${set}, which the submesh does not store`);
    });
    if (s.morphTargetCount === 0) {
      if (s.morphFirstTarget !== 0 || s.morphBaseTexel !== 0 || s.morphTexelsPerVertex !== 0)
        bad('BadValue', 'morph fields must be zero without morph targets');
    } else {
      if (s.morphFirstTarget + s.morphTargetCount > mesh.morph.targets.length) bad('BadReference', 'morph targets run past the target table');
      if (s.morphTexelsPerVertex !== 2 && s.morphTexelsPerVertex !== 3) bad('BadValue', 'morph texels per vertex must be 2 or 3');
      if (s.morphTexelsPerVertex === 3 && !hasTangent) bad('BadValue', 'tangent morph deltas without a tangent stream');
      const end = s.morphBaseTexel + s.morphTargetCount * s.vertexCount * s.morphTexelsPerVertex;
      if (end > mesh.morph.width * mesh.morph.height) bad('BadReference', 'morph deltas run past the atlas');
    }
  });

  mesh.materials.forEach((m, i) => {
    const bad = (what) => fail('BadValue', at.material(i), `material ${i}: ${what}`);
    const scalars = [m.emissiveStrength, m.metallicFactor, m.roughnessFactor, m.normalScale, m.occlusionStrength, m.alphaCutoff];
    if (!allFinite(m.baseColorFactor) || !allFinite(m.emissiveFactor) || !allFinite(scalars)) bad('a factor is NaN or Inf');
    if (m.alphaMode > 2) bad('unknown alpha mode');
    for (const slot of m.slots) {
      if (slot.texcoord > 1) bad('texcoord set must be 0 or 1');
      if (!allFinite(slot.matrix)) bad('texture transform is NaN or Inf');
    }
  });

  mesh.textures.forEach((t, i) => {
    const bad = (what) => fail('BadValue', at.texture(i), `texture ${i}: ${what}`);
    if (t.width === 0 || t.height === 0 || t.width > 16384 || t.height > 16384) bad(`size ${t.width}x${t.height} is outside 1..16384`);
    const encoded = t.encoding === 2 || t.encoding === 3;
    if (t.encoding !== 1 && !encoded) bad('unknown encoding');
    if (t.srgb && t.unitVectors) bad('a normal map (unit vectors) cannot be sRGB');
    const levels = t.mipCount;
    if (levels === 0 || levels > maxMipCount(t.width, t.height)) bad(`${levels} mip levels for ${t.width}x${t.height}`);
    // png/webp: the stored files (their levels are decoded at upload, decoders.js).
    if (encoded && (t.files.length === 0 || t.files.length > levels)) bad(`${t.files.length} stored files for ${levels} levels`);
    if (encoded && t.encoding === 3 && Math.max(t.width, t.height) > 16383) bad('WebP levels are at most 16383 texels wide');
    t.mips.forEach((mip, l) => {
      if (mip.length !== Math.max(1, t.width >>> l) * Math.max(1, t.height >>> l) * 4) bad(`mip ${l} has the wrong size`);
    });
    const s = t.sampler;
    if (!knownFilter(s.magFilter, false) || !knownFilter(s.minFilter, true) || !knownWrap(s.wrapS) || !knownWrap(s.wrapT))
      bad('sampler holds an enum WebGL2 does not take');
  });

  const morph = mesh.morph;
  if (morph.targets.length === 0) {
    if (morph.width !== 0 || morph.height !== 0 || morph.texels.length !== 0) fail('BadValue', at.morph(0), 'morph atlas without targets');
  } else {
    if (morph.width === 0 || morph.height === 0 || morph.width > 16384 || morph.height > 16384)
      fail('BadValue', at.morph(0), 'morph atlas size is outside 1..16384');
    if (morph.encoding !== 1 && morph.encoding !== 2 && morph.encoding !== 3) fail('BadValue', at.morph(0), 'unknown morph encoding');
    // int16-meshopt (3): vmesh_morph.js decoded the texels from the codes, checking them there.
    const texelBytes = morph.encoding === 1 ? 8 : 16;
    if (morph.texels.length !== morph.width * morph.height * texelBytes) fail('BadValue', at.morph(0), 'morph atlas data has the wrong size');
    const b = morph.texels;
    // Every stored value (a half every 2 bytes, a float every 4), as the C++ loop steps.
    for (let k = 0; k < b.length; k += texelBytes / 4) {
      let finite;
      if (texelBytes === 8)
        finite = halfIsFinite(b[k] | (b[k + 1] << 8));
      else
        finite = ((b[k] | (b[k + 1] << 8) | (b[k + 2] << 16) | (b[k + 3] << 24)) & 0x7f800000) !== 0x7f800000;
      if (!finite) fail('BadValue', at.morphData(k), 'morph atlas holds NaN or Inf');
    }
    morph.targets.forEach((t, i) => {
      if (!Number.isFinite(t.defaultWeight) || !Number.isFinite(t.maxError))
        fail('BadValue', at.morphTarget(i), `morph target ${i}: weight or error is NaN or Inf`);
    });
  }

  mesh.instances.forEach((inst, k) => {
    const bad = (what) => fail('BadValue', at.instance(k), `instance ${k}: ${what}`);
    if (!allFinite(inst.world)) bad('matrix holds NaN or Inf');
    if ((inst.flags & ~1) !== 0) bad('unknown flags set');
    if (((inst.flags & 1) !== 0) !== det3(inst.world) < 0) bad('mirrored flag does not match the sign of the matrix determinant');
  });
}
