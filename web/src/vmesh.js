// .vmesh reader (docs/formats/vmesh.md): ArrayBuffer in, plain objects and typed-array views out
// (no copies: every payload is 16-byte aligned). The checks and their order are those of
// formats/src/vmesh_read.cpp and vmesh_model.cpp, so a bad file fails with the same code at the
// same byte offset as `vinspect --verify`.
//
// vmesh 1.2 adds shared texture data (a TEXR record pointing at an earlier texture's data) and
// shared geometry (a SUBM record using an earlier submesh's streams): both decoded once here, the
// sharing record given the owner's arrays, within C++'s bound on what sharing may repeat.
// vmesh 1.1: the raw layout reads exactly as in C++; compact geometry (VENC: unorm16/oct
// streams, meshopt coding) is decoded here by vmesh_geometry.js, with C++'s checks; png/webp
// texture levels are checked here (directory, layout, PNG header) and decoded at upload
// (decoders.js: decodeTextures), since a browser decodes images asynchronously.
import {align16, checkChunkRules, parseContainer, recordCount} from './container.js';
import {morphEncodings, textureEncodings} from './decoders.js';
import {loadMorphData} from './vmesh_morph.js';
import {fail} from './errors.js';
import {checkPngData, checkWebpLevel} from './image_checks.js';
import {StringCursor} from './strings.js';
import {ATTRIBUTES, GEOMETRY_RECORD_SIZE, isPlain, loadIndices, loadStream, narrowIndices, ownPositions, plainGeometry, readGeometryRecord, shareGeometry, storedIndexBytes, storedStreamBytes} from './vmesh_geometry.js';
import {validateMesh} from './vmesh_validate.js';

export const VMESH_VERSION = {
  major: 1,
  minor: 2
};
/** The first minor whose TEXR records may share an earlier texture's data (vmesh.md, "Shared texture data"). */
const MINOR_SHARED = 2;
export {ATTRIBUTES} from './vmesh_geometry.js';
export const TEXTURE_SLOTS = ['base', 'metallic_roughness', 'normal', 'emissive', 'occlusion'];
export const VARIANT = {
  pbr: 1,
  normal_map: 2,
  emissive: 4,
  instanced: 8,
  morph: 16
};
export const VARIANT_NAMES = ['pbr', 'normal_map', 'emissive', 'instanced', 'morph'];
export const MAX_TEXTURE_SIZE = 16384;
export const INSTANCE_STRIDE = 80;
export const ABSENT = 0xffffffff;

const RULES = [
  ['PROV', true],
  ['STRS', true],
  ['NODE', true],
  ['SUBM', true],
  ['VENC', false],
  ['MATL', true],
  ['TEXR', false],
  ['TEXD', false],
  ['VTXD', true],
  ['INDX', true],
  ['MRPH', false],
  ['MRPD', false],
  ['INST', false],
].map(([type, required]) => ({type, required}));
const NODE_SIZE = 48, SUBMESH_SIZE = 128, MATERIAL_SIZE = 224, TEXTURE_SIZE = 48, MORPH_HEADER = 16, MORPH_TARGET = 16;

/** An aligned copy when the caller's bytes are not 16-byte aligned (e.g. a pooled node Buffer). */
export function alignedBytes(input) {
  const bytes = input instanceof Uint8Array ? input : new Uint8Array(input);
  return bytes.byteOffset % 16 === 0 ? bytes : bytes.slice();
}

const expectZero = (v, offset, what) => {
  if (v !== 0) fail('BadValue', offset, `${what} is reserved and must be zero`);
};
const readBool = (v, offset, what) => {
  if (v > 1) fail('BadValue', offset, `${what} must be 0 or 1`);
  return v === 1;
};
const floats = (view, at, n) => Array.from({length: n}, (_, i) => view.getFloat32(at + 4 * i, true));

function checkGapsZero(chunk, regions) {
  let cursor = 0;
  for (const [begin, end] of regions) {
    for (let p = cursor; p < begin; ++p)
      if (chunk.payload[p] !== 0) fail('BadLayout', chunk.offset + p, 'padding byte is not zero');
    cursor = end;
  }
}

/**
 * Reads and validates a .vmesh.
 * @param {ArrayBuffer | Uint8Array} input
 * @returns {object} the model (see README: nodes, submeshes, materials, textures, morph, instances)
 * @throws {import('./errors.js').FormatError}
 */
export function readVmesh(input) {
  const bytes = alignedBytes(input);
  const file = parseContainer(bytes, 'VMSH', VMESH_VERSION.major);
  checkChunkRules(file, RULES, VMESH_VERSION.minor);
  for (const [a, b] of [['TEXR', 'TEXD'], ['MRPH', 'MRPD']])
    if (!file.find(a) !== !file.find(b)) fail('MissingChunk', 8, `chunks ${a} and ${b} come together`);
  const [prov, strs, nodeChunk, submChunk, matlChunk, vtxd, indx] = ['PROV', 'STRS', 'NODE', 'SUBM', 'MATL', 'VTXD', 'INDX'].map(file.find);
  const [texr, texd, mrph, mrpd, inst] = ['TEXR', 'TEXD', 'MRPH', 'MRPD', 'INST'].map(file.find);
  const strings = new StringCursor(strs);
  const mesh = {
    version: {major: file.major, minor: file.minor},
    byteLength: bytes.length,
    nodes: [],
    submeshes: [],
    materials: [],
    textures: [],
    morph: {width: 0, height: 0, encoding: 0, targets: [], texels: new Uint8Array(0)},
    instances: [],
    instanceBytes: new Uint8Array(0)
  };

  if (prov.size !== 32) fail('BadLayout', prov.offset, 'PROV chunk must be 32 bytes');
  mesh.provenance = {
    generator: strings.next(prov.view, 0, prov.offset),
    generatorVersion: strings.next(prov.view, 8, prov.offset + 8),
    optionsHash: prov.view.getBigUint64(16, true),
  };
  if (prov.view.getBigUint64(24, true) !== 0n) fail('BadValue', prov.offset + 24, 'PROV reserved field is not zero');

  const nodeCount = recordCount(nodeChunk, NODE_SIZE);
  for (let i = 0; i < nodeCount; ++i) {
    const v = nodeChunk.view, at = i * NODE_SIZE;
    mesh.nodes.push({
      name: strings.next(v, at, nodeChunk.offset + at),
      aabbMin: floats(v, at + 8, 3),
      aabbMax: floats(v, at + 20, 3),
      firstSubmesh: v.getUint32(at + 32, true),
      submeshCount: v.getUint32(at + 36, true),
      firstInstance: v.getUint32(at + 40, true),
      instanceCount: v.getUint32(at + 44, true),
    });
  }

  // SUBM: records first, then the blobs they point into (offsets recomputed, vmesh_layout.cpp).
  const submeshCount = recordCount(submChunk, SUBMESH_SIZE);
  const stored = [];
  for (let i = 0; i < submeshCount; ++i) {
    const v = submChunk.view, at = i * SUBMESH_SIZE, fileAt = submChunk.offset + at;
    const s = {
      node: v.getUint32(at, true),
      material: v.getUint32(at + 4, true),
      variantBits: v.getUint32(at + 8, true),
      vertexCount: v.getUint32(at + 12, true),
      indexSize: v.getUint32(at + 16, true),
      morphFirstTarget: v.getUint32(at + 28, true),
      morphTargetCount: v.getUint32(at + 32, true),
      morphBaseTexel: v.getUint32(at + 36, true),
      morphTexelsPerVertex: v.getUint32(at + 40, true),
      textures: Array.from({length: 5}, (_, k) => v.getInt32(at + 44 + 4 * k, true)),
      attributes: new Array(6).fill(null),
      indices: null,
    };
    const offsets = Array.from({length: 6}, (_, k) => v.getUint32(at + 64 + 4 * k, true));
    // 1.2: geometry_source at +88 (0: own geometry, k + 1: submesh k's), as vmesh_read.cpp.
    const source = v.getUint32(at + 88, true);
    if (source !== 0 && file.minor < MINOR_SHARED) fail('BadValue', fileAt + 88, 'submesh padding is reserved and must be zero');
    if (source !== 0 && (source - 1 >= i || mesh.submeshes[source - 1].geometrySource >= 0))
      fail('BadValue', fileAt + 88, `submesh ${i}: geometry source ${source} is not an earlier submesh that stores its own geometry (1 + its index)`);
    s.geometrySource = source - 1;
    for (let k = 92; k < SUBMESH_SIZE; k += 4) expectZero(v.getUint32(at + k, true), fileAt + k, 'submesh padding');
    if (s.indexSize !== 2 && s.indexSize !== 4) fail('BadValue', fileAt + 16, `index size ${s.indexSize} is neither 2 nor 4`);
    stored.push({offsets, indexOffset: v.getUint32(at + 24, true), indexCount: v.getUint32(at + 20, true)});
    mesh.submeshes.push(s);
  }
  const geometry = readGeometryRecords(file, stored);
  const sharedPositionBytes = new SharedPositionBytes();
  checkSharedGeometry(file, mesh, stored, submChunk);
  let vertexBytes = 0, indexBytes = 0;
  const layout = [];
  mesh.submeshes.forEach((s, i) => {
    if (s.geometrySource >= 0) {  // the source's bytes: nothing stored, its offsets
      layout.push(layout[s.geometrySource]);
      return;
    }
    const attributeOffsets = stored[i].offsets.map((o, a) => {
      if (o === ABSENT) return ABSENT;
      vertexBytes = align16(vertexBytes);
      const here = vertexBytes;
      vertexBytes += storedStreamBytes(geometry[i], a, s.vertexCount);
      return here;
    });
    indexBytes = align16(indexBytes);
    const indexOffset = indexBytes;
    indexBytes += storedIndexBytes(geometry[i], stored[i].indexCount, s.indexSize);
    layout.push({attributeOffsets, indexOffset});
  });
  if (vertexBytes !== vtxd.size) fail('BadLayout', vtxd.offset, `VTXD is ${vtxd.size} bytes, the submeshes need ${vertexBytes}`);
  if (indexBytes !== indx.size) fail('BadLayout', indx.offset, `INDX is ${indx.size} bytes, the submeshes need ${indexBytes}`);
  const vertexRegions = [], indexRegions = [];
  mesh.submeshes.forEach((s, i) => {
    const at = submChunk.offset + i * SUBMESH_SIZE, g = geometry[i];
    s.geometry = g;
    for (let a = 0; a < 6; ++a) {
      const off = stored[i].offsets[a];
      if (off !== layout[i].attributeOffsets[a])
        fail('BadLayout', at + 64 + 4 * a, `submesh ${i}: ${ATTRIBUTES[a]} stream offset is not the canonical one`);
      // A sharing submesh's streams: its source's, decoded once (shareGeometry below).
      if (off === ABSENT || s.geometrySource >= 0) continue;
      const n = storedStreamBytes(g, a, s.vertexCount);
      const {packed, floats} = loadStream(s, i, a, g, vtxd.payload.subarray(off, off + n), vtxd.offset + off);
      s.attributes[a] = floats;
      g.packed[a] = packed;
      vertexRegions.push([off, off + n]);
    }
    if (stored[i].indexOffset !== layout[i].indexOffset) fail('BadLayout', at + 24, `submesh ${i}: index offset is not the canonical one`);
    if (s.geometrySource >= 0) {
      // Decoding the source's bytes again could fail nowhere the source did not: the same bytes,
      // counts and record but position_offset. C++ decodes again only positions of its own, and
      // bounds those (sharedPositionBytes); this reader computes them when first read.
      const source = mesh.submeshes[s.geometrySource];
      if (ownPositions(s, source)) sharedPositionBytes.add(12 * s.vertexCount, at + 88, `submesh ${i}`);
      shareGeometry(s, source);
      return;
    }
    const off = layout[i].indexOffset, size = storedIndexBytes(g, stored[i].indexCount, s.indexSize);
    s.indices = loadIndices(s, i, g, stored[i].indexCount, indx.payload.subarray(off, off + size), indx.offset + off);
    indexRegions.push([off, off + size]);
  });
  checkGapsZero(vtxd, vertexRegions);
  checkGapsZero(indx, indexRegions);

  const materialCount = recordCount(matlChunk, MATERIAL_SIZE);
  for (let i = 0; i < materialCount; ++i) {
    const v = matlChunk.view, at = i * MATERIAL_SIZE, fileAt = matlChunk.offset + at;
    const m = {
      baseColorFactor: floats(v, at, 4),
      emissiveFactor: floats(v, at + 16, 3),
      emissiveStrength: v.getFloat32(at + 28, true),
      metallicFactor: v.getFloat32(at + 32, true),
      roughnessFactor: v.getFloat32(at + 36, true),
      normalScale: v.getFloat32(at + 40, true),
      occlusionStrength: v.getFloat32(at + 44, true),
      alphaCutoff: v.getFloat32(at + 48, true),
      alphaMode: v.getUint32(at + 52, true),
      doubleSided: readBool(v.getUint32(at + 56, true), fileAt + 56, 'double_sided'),
      slots: [],
    };
    expectZero(v.getUint32(at + 60, true), fileAt + 60, 'material padding');
    for (let t = 0; t < 5; ++t) {
      const st = at + 64 + 32 * t;
      m.slots.push({texcoord: v.getUint32(st, true), matrix: floats(v, st + 4, 6)});
      expectZero(v.getUint32(st + 28, true), fileAt + 64 + 32 * t + 28, 'texture slot padding');
    }
    mesh.materials.push(m);
  }

  if (texr) {
    const count = recordCount(texr, TEXTURE_SIZE);
    if (count === 0) fail('BadLayout', texr.offset, 'TEXR is present but empty');
    let cursor = 0;
    const regions = [], ranges = [], owners = new Map();
    for (let i = 0; i < count; ++i) {
      const v = texr.view, at = i * TEXTURE_SIZE, fileAt = texr.offset + at;
      const content = v.getUint32(at + 16, true);
      // Field order and checks as vmesh_read.cpp: content, size, encoding, stored_levels.
      if (content > (file.minor === 0 ? 1 : 2)) fail('BadValue', fileAt + 16, 'texture content must be 0 (linear), 1 (sRGB) or 2 (unit vectors)');
      const t = {
        width: v.getUint32(at, true),
        height: v.getUint32(at + 4, true),
        encoding: v.getUint32(at + 12, true),
        content,
        srgb: content === 1,
        unitVectors: content === 2,
        sampler: {
          magFilter: v.getUint32(at + 20, true),
          minFilter: v.getUint32(at + 24, true),
          wrapS: v.getUint32(at + 28, true),
          wrapT: v.getUint32(at + 32, true)
        },
        mips: [],
      };
      const mipCount = v.getUint32(at + 8, true), dataOffset = v.getUint32(at + 36, true), dataSize = v.getUint32(at + 40, true);
      const storedLevels = v.getUint32(at + 44, true);
      if (t.width === 0 || t.height === 0 || t.width > MAX_TEXTURE_SIZE || t.height > MAX_TEXTURE_SIZE || mipCount === 0 || mipCount > 15)
        fail('BadValue', fileAt, `texture ${i} has size ${t.width}x${t.height} with ${mipCount} mips`);
      ranges.push([dataOffset, dataSize]);
      if (dataOffset !== align16(cursor) && file.minor >= MINOR_SHARED) {
        shareTextureData(mesh.textures, ranges, owners, i, t, mipCount, storedLevels, dataOffset, dataSize, fileAt);
        mesh.textures.push(t);
        continue;
      }
      t.sharesDataOf = -1;
      if (!owners.has(dataOffset)) owners.set(dataOffset, i);
      cursor = align16(cursor);
      if (t.encoding !== 1) {
        if (file.minor === 0 || (t.encoding !== 2 && t.encoding !== 3))
          fail('BadValue', fileAt + 12, `texture ${i}: unknown encoding for this version`);
        if (storedLevels === 0 || storedLevels > mipCount) fail('BadValue', fileAt + 44, `texture ${i}: stored level count is outside 1..mip_count`);
        t.storedLevels = storedLevels;
        t.mipCount = mipCount;
        cursor = readEncodedLevels(texd, i, t, storedLevels, cursor, dataOffset, dataSize, fileAt + 36, regions);
        mesh.textures.push(t);
        continue;
      }
      // rgba8 stores every level: the field is 0 and every level counts as stored (as vinspect says).
      expectZero(storedLevels, fileAt + 44, 'texture padding');
      t.storedLevels = mipCount;
      t.mipCount = mipCount;
      const enc = textureEncodings.get(1);
      const start = cursor, mipOffsets = [];
      for (let l = 0; l < mipCount; ++l) {
        cursor = align16(cursor);
        mipOffsets.push(cursor);
        cursor += enc.levelBytes(Math.max(1, t.width >>> l), Math.max(1, t.height >>> l));
      }
      if (dataOffset !== start || dataSize !== cursor - start) fail('BadLayout', fileAt + 36, `texture ${i}: data range is not the canonical one`);
      if (cursor > texd.size) fail('BadLayout', fileAt + 36, `texture ${i}: data run past TEXD`);
      for (let l = 0; l < mipCount; ++l) {
        const n = enc.levelBytes(Math.max(1, t.width >>> l), Math.max(1, t.height >>> l));
        t.mips.push(texd.payload.subarray(mipOffsets[l], mipOffsets[l] + n));
        regions.push([mipOffsets[l], mipOffsets[l] + n]);
      }
      mesh.textures.push(t);
    }
    if (cursor !== texd.size) fail('BadLayout', texd.offset, 'TEXD has bytes no texture uses');
    checkGapsZero(texd, regions);
  }

  if (mrph) {
    if (mrph.size < MORPH_HEADER || (mrph.size - MORPH_HEADER) % MORPH_TARGET !== 0)
      fail('BadLayout', mrph.offset, 'MRPH size is not a header plus whole targets');
    const v = mrph.view;
    const morph = mesh.morph;
    morph.width = v.getUint32(0, true);
    morph.height = v.getUint32(4, true);
    morph.encoding = v.getUint32(8, true);
    const targetCount = v.getUint32(12, true);
    if (targetCount === 0 || targetCount !== (mrph.size - MORPH_HEADER) / MORPH_TARGET)
      fail('BadLayout', mrph.offset + 12, 'MRPH target count does not match its size');
    for (let t = 0; t < targetCount; ++t) {
      const at = MORPH_HEADER + t * MORPH_TARGET;
      morph.targets.push(
          {name: strings.next(v, at, mrph.offset + at), defaultWeight: v.getFloat32(at + 8, true), maxError: v.getFloat32(at + 12, true)});
    }
    if (morph.width > MAX_TEXTURE_SIZE || morph.height > MAX_TEXTURE_SIZE)
      fail('BadValue', mrph.offset, `morph atlas is larger than ${MAX_TEXTURE_SIZE}`);
    loadMorphData(mesh, mrpd, mrph.offset);
  }
  strings.finish();

  if (inst) {
    const count = recordCount(inst, INSTANCE_STRIDE);
    if (count === 0) fail('BadLayout', inst.offset, 'INST is present but empty');
    for (let i = 0; i < count; ++i) {
      const at = i * INSTANCE_STRIDE;
      mesh.instances.push({
        world: new Float32Array(bytes.buffer, bytes.byteOffset + inst.offset + at, 16),
        sourceNode: inst.view.getUint32(at + 64, true),
        flags: inst.view.getUint32(at + 68, true)
      });
      expectZero(inst.view.getUint32(at + 72, true), inst.offset + at + 72, 'instance padding');
      expectZero(inst.view.getUint32(at + 76, true), inst.offset + at + 76, 'instance padding');
    }
    mesh.instanceBytes = inst.payload;
  }

  const locate = {
    node: (i) => nodeChunk.offset + i * NODE_SIZE,
    submesh: (i) => submChunk.offset + i * SUBMESH_SIZE,
    material: (i) => matlChunk.offset + i * MATERIAL_SIZE,
    texture: (i) => (texr ? texr.offset + i * TEXTURE_SIZE : 0),
    morph: () => (mrph ? mrph.offset : 0),
    morphTarget: (i) => (mrph ? mrph.offset + MORPH_HEADER + i * MORPH_TARGET : 0),
    morphData: (i) => (mrpd ? mrpd.offset + i : 0),
    instance: (i) => (inst ? inst.offset + i * INSTANCE_STRIDE : 0),
  };
  validateMesh(mesh, locate);
  // Narrowed once: a sharing submesh takes its (earlier) source's narrowed indices.
  mesh.submeshes.forEach((s) => (s.geometrySource >= 0 ? (s.indices = mesh.submeshes[s.geometrySource].indices) : narrowIndices(s)));
  return mesh;
}

/** vmesh.h's kMaxSharedDecodedBytes: what sharing records may make a reader decode again, in all. */
export const MAX_SHARED_DECODED_BYTES = 4 * 2 ** 30;

/**
 * What C++ decodes again for 1.2 sharing records (vmesh_read.cpp's shared_bytes): only the float
 * positions of a sharing submesh that has its own (ownPositions), 12 bytes a vertex; everything
 * else (streams, indices, texture levels) is its source's or owner's, held once, and counts
 * nothing. Over the bound, BadValue at the submesh's geometry_source field, where C++ stops.
 */
class SharedPositionBytes {
  total = 0;
  add(bytes, at, what) {
    this.total += bytes;
    if (this.total > MAX_SHARED_DECODED_BYTES)
      fail('BadValue', at, `${what}: the positions decoded again for submeshes that share geometry exceed ${MAX_SHARED_DECODED_BYTES / 2 ** 30} GiB in all`);
  }
}

/**
 * 1.2 shared geometry (vmesh_read.cpp, same checks, codes and offsets): a sharing submesh's VENC
 * record equals its source's but for position_offset (+56..67), then its vertex count, index size
 * and index count equal the source's.
 */
function checkSharedGeometry(file, mesh, stored, submChunk) {
  const venc = file.find('VENC');
  if (venc) {
    mesh.submeshes.forEach((s, i) => {
      const src = s.geometrySource;
      if (src < 0) return;
      const mine = venc.payload.subarray(i * GEOMETRY_RECORD_SIZE), theirs = venc.payload.subarray(src * GEOMETRY_RECORD_SIZE);
      for (let k = 0; k < GEOMETRY_RECORD_SIZE; ++k)
        if ((k < 56 || k >= 68) && mine[k] !== theirs[k])
          fail('BadValue', venc.offset + i * GEOMETRY_RECORD_SIZE + (k & ~3), `submesh ${i} (VENC) shares submesh ${src}'s geometry but its record differs beyond position_offset`);
    });
  }
  mesh.submeshes.forEach((s, i) => {
    const src = s.geometrySource;
    if (src < 0) return;
    const at = submChunk.offset + i * SUBMESH_SIZE, of = `submesh ${i} shares submesh ${src}'s geometry`, o = mesh.submeshes[src];
    if (s.vertexCount !== o.vertexCount) fail('BadValue', at + 12, `${of} but not its vertex count`);
    if (s.indexSize !== o.indexSize) fail('BadValue', at + 16, `${of} but not its index size`);
    if (stored[i].indexCount !== stored[src].indexCount) fail('BadValue', at + 20, `${of} but not its index count`);
  });
}

/**
 * A 1.2 TEXR record whose data range is an earlier texture's (vmesh_read.cpp: share_texture_data,
 * same checks, codes and offsets): the first earlier texture with exactly this range, not itself
 * sharing, with equal size, mip count, encoding, content and stored levels. `t` takes its levels.
 * `owners` maps each texture that stores its own data to its index by data offset: the first such
 * texture with an offset is the only one (each starts past the previous one's data). A lookup, not
 * C++'s scan of the earlier records, which is quadratic where many sharing records of one owner
 * precede another owner's.
 */
function shareTextureData(earlier, ranges, owners, index, t, mipCount, storedLevels, dataOffset, dataSize, at) {
  const name = `texture ${index}`;
  const j = owners.get(dataOffset);
  if (j !== undefined) {
    const e = earlier[j];
    const of = `${name} shares texture ${j}'s data`;
    if (ranges[j][1] !== dataSize) fail('BadLayout', at + 40, `${of} but not its data size`);
    if (e.width !== t.width || e.height !== t.height) fail('BadValue', at, `${of} but not its size`);
    if (e.mipCount !== mipCount) fail('BadValue', at + 8, `${of} but not its mip count`);
    if (e.encoding !== t.encoding) fail('BadValue', at + 12, `${of} but not its encoding`);
    if (e.content !== t.content) fail('BadValue', at + 16, `${of} but not its content`);
    const eStored = e.encoding === 1 ? 0 : e.storedLevels;
    if (eStored !== storedLevels) fail('BadValue', at + 44, `${of} but not its stored levels`);
    t.storedLevels = e.storedLevels;
    t.mipCount = e.mipCount;
    t.mips = e.mips;
    if (e.files) t.files = e.files;
    t.sharesDataOf = j;
    return;
  }
  fail('BadLayout', at + 36, `${name}: data range (${dataOffset}, ${dataSize}) neither continues TEXD nor is an earlier texture's`);
}

/**
 * A png/webp texture's data at `cursor` in TEXD (vmesh_read.cpp's read_encoded_levels): the level
 * directory, then each stored file at the next 16-byte boundary. The files are kept in
 * `t.files` ({bytes, offset: file offset}); decoding them needs the browser's image decoder, so
 * it happens at upload (decoders.js: decodeTextures), which also regenerates the other levels.
 * Each file gets here the checks the C++ decoders make before they allocate its texels
 * (signature, header size, chunk framing; image_checks.js), at the offsets C++ reports them, so
 * a hostile header never reaches createImageBitmap. Returns the end of the texture's data.
 */
function readEncodedLevels(texd, index, t, storedLevels, cursor, dataOffset, dataSize, rangeField, regions) {
  const name = `texture ${index}`, payload = texd.payload;
  if (dataOffset !== cursor || cursor + 4 * storedLevels > payload.length)
    fail('BadLayout', rangeField, `${name}: level directory is not at the canonical place`);
  regions.push([cursor, cursor + 4 * storedLevels]);
  let at = cursor + 4 * storedLevels;
  const files = [];
  for (let l = 0; l < storedLevels; ++l) {
    const size = texd.view.getUint32(cursor + 4 * l, true);
    at = align16(at);
    if (size === 0 || at + size > payload.length)
      fail('BadLayout', texd.offset + cursor + 4 * l, `${name} level ${l}: file of ${size} bytes runs past TEXD`);
    files.push({bytes: payload.subarray(at, at + size), offset: texd.offset + at});
    regions.push([at, at + size]);
    at += size;
  }
  if (dataSize !== at - cursor) fail('BadLayout', rangeField, `${name}: data range is not the canonical one`);
  files.forEach((f, l) => {
    const w = Math.max(1, t.width >>> l), h = Math.max(1, t.height >>> l);
    const where = `${name} level ${l} (TEXD, ${textureEncodings.get(t.encoding).name} file at TEXD offset ${f.offset - texd.offset})`;
    // Before any decode allocates w x h texels: the C++ decoders' checks, at their offsets.
    if (t.encoding === 2) checkPngHeader(f, w, h, where);
    const bad = t.encoding === 2 ? checkPngData(f.bytes, w, h) : checkWebpLevel(f.bytes, w, h);
    if (bad) fail('BadValue', f.offset + bad.offset, `${where}: ${bad.message}`);
  });
  t.files = files;
  return at;
}

const PNG_SIGNATURE = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
function checkPngHeader(f, w, h, where) {
  const b = f.bytes;
  const ihdr = b.length >= 33 && PNG_SIGNATURE.every((v, k) => b[k] === v) && b[12] === 0x49 && b[13] === 0x48 && b[14] === 0x44 && b[15] === 0x52;
  if (!ihdr) fail('BadValue', f.offset, `${where}: not a PNG file (signature or IHDR missing)`);
  const dv = new DataView(b.buffer, b.byteOffset, b.length);
  const pw = dv.getUint32(16), ph = dv.getUint32(20);
  if (pw !== w || ph !== h) fail('BadValue', f.offset + 16, `${where}: the PNG is ${pw}x${ph}, the level ${w}x${h}`);
}

/**
 * VENC (1.1), as vmesh_read.cpp reads it: not in a 1.0 file, one record per submesh, at least
 * one record not plain. Without it every submesh is plain float32.
 */
function readGeometryRecords(file, stored) {
  const venc = file.find('VENC');
  if (!venc) return stored.map(() => plainGeometry());
  if (file.minor === 0) fail('BadLayout', venc.offset, 'VENC chunk in a version 1.0 file');
  const count = recordCount(venc, GEOMETRY_RECORD_SIZE);
  if (count !== stored.length) fail('BadLayout', venc.offset, `VENC has ${count} records for ${stored.length} submeshes`);
  const records = stored.map((st, i) => {
    const at = i * GEOMETRY_RECORD_SIZE;
    return readGeometryRecord(venc.view, at, venc.offset + at, i, st.offsets.map((o) => o !== ABSENT));
  });
  if (records.every(isPlain)) fail('BadLayout', venc.offset, 'VENC is present but every submesh is plain float32 (the chunk is left out then)');
  return records;
}

/** "pbr|normal_map|..." as the stream dump prints a variant. */
export function variantText(bits) {
  const names = VARIANT_NAMES.filter((_, i) => bits & (1 << i));
  return names.length ? names.join('|') : 'none';
}

export {morphEncodings, textureEncodings};
