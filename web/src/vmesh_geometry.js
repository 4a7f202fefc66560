// Compact geometry of vmesh 1.1 (docs/formats/vmesh.md, "Compact geometry"): the VENC record,
// the stored bytes of each stream (meshopt-coded or not), their checks and their dequantised
// float32 values. A port of formats/src/vmesh_venc.cpp and vmesh_quantize.cpp's
// dequantize_geometry, with the same checks in the same order, codes and byte offsets.
//
// The packed streams are kept as they are stored (`geometry.packed[a]`): the renderer uploads them
// as WebGL2 normalized integer attributes and the vertex shader decodes them (u_position_decode,
// u_uv_decode, u_oct_*), as runtime/src/gl_scene.cpp does. The float32 values exist for the
// invariants (finite values) and for callers that want positions on the CPU.
//
// meshopt streams decode through npm `meshoptimizer`'s MeshoptDecoder (pinned 0.18.1 in
// package.json: the version of Debian's libmeshoptimizer that gl_asset_gen links, whose vertex
// codec 0 and index codec 1 it decodes). Its WebAssembly is instantiated once, when this module
// loads (top-level await), so the readers stay synchronous.
import {MeshoptDecoder} from 'meshoptimizer/meshopt_decoder.module.js';

import {fail} from './errors.js';

await MeshoptDecoder.ready;
export {MeshoptDecoder};

export const GEOMETRY_RECORD_SIZE = 128;
const FLAG_MESHOPT = 1;
/** The vertex streams in their vmesh order, and the float components of each. */
export const ATTRIBUTES = ['position', 'normal', 'tangent', 'uv0', 'uv1', 'color'];
export const COMPONENTS = [3, 3, 4, 2, 2, 4];
/** Stream formats of a VENC record (vmesh.md, "Stream formats"). */
export const STREAM_FORMAT = {float32: 0, unorm16: 1, unorm8: 2, oct8: 3, oct16: 4};
const FORMAT_NAMES = ['float32', 'unorm16', 'unorm8', 'oct8', 'oct16'];
const [POSITION, NORMAL, TANGENT, UV0, UV1, COLOR] = [0, 1, 2, 3, 4, 5];

/** Bytes per vertex of attribute `a` in format `f`; 0 when the attribute cannot take it. */
export function streamStride(a, f) {
  switch (f) {
    case 0: return COMPONENTS[a] * 4;
    case 1: return a === POSITION || a === COLOR ? 8 : a === UV0 || a === UV1 ? 4 : 0;
    case 2: return a === COLOR ? 4 : 0;
    case 3: return a === NORMAL || a === TANGENT ? 4 : 0;
    case 4: return a === NORMAL ? 4 : a === TANGENT ? 8 : 0;
    default: return 0;
  }
}

/** The attribute pointer of a stored stream (gl_scene.cpp's attribute_layout): size, GL type, normalized. */
export function attributeLayout(gl, a, f) {
  switch (f) {
    case 1: return {size: a === POSITION ? 3 : a === COLOR ? 4 : 2, type: gl.UNSIGNED_SHORT, normalized: true};
    case 2: return {size: 4, type: gl.UNSIGNED_BYTE, normalized: true};
    case 3: return {size: a === TANGENT ? 3 : 2, type: gl.BYTE, normalized: true};
    case 4: return {size: a === TANGENT ? 3 : 2, type: gl.SHORT, normalized: true};
    default: return {size: COMPONENTS[a], type: gl.FLOAT, normalized: false};
  }
}

/** The encoding of a submesh without VENC (or with a plain record): float32, uncoded. */
export function plainGeometry() {
  return {
    formats: [0, 0, 0, 0, 0, 0],
    meshopt: false,
    positionOffset: [0, 0, 0],
    positionScale: 1,
    uvTransforms: [[0, 0, 1, 1], [0, 0, 1, 1]],
    bits: [0, 0, 0, 0, 0, 0],
    codedSizes: [0, 0, 0, 0, 0, 0],
    indexCodedSize: 0,
    packed: [null, null, null, null, null, null],
  };
}

export const isPlain = (g) => !g.meshopt && g.formats.every((f) => f === 0);

function bitsAllowed(a, f, bits) {
  if (f === 0) return bits === 32;
  if (f === 3 || f === 2) return bits === 8;
  if (f === 4) return bits === 16;
  return a === COLOR ? bits === 16 : bits >= 1 && bits <= 16;
}

function transformProblem(g) {
  const finite = [...g.positionOffset, g.positionScale].every(Number.isFinite);
  const unormPosition = g.formats[POSITION] === 1;
  if (unormPosition ? !(finite && g.positionScale >= 0) : (g.positionOffset.some((v) => v !== 0) || g.positionScale !== 1))
    return 'position transform must be finite with scale >= 0 (unorm16) or the identity (float32)';
  for (let set = 0; set < 2; ++set) {
    const t = g.uvTransforms[set];
    const ok = t.every(Number.isFinite);
    const identity = t[0] === 0 && t[1] === 0 && t[2] === 1 && t[3] === 1;
    if (g.formats[UV0 + set] === 1 ? !(ok && t[2] >= 0 && t[3] >= 0) : !identity)
      return `uv${set} transform must be finite with scales >= 0 (unorm16) or {0, 0, 1, 1}`;
  }
  return '';
}

/**
 * Reads VENC record `index` (read_geometry_record): `view` over the chunk payload, `at` the
 * record's file offset, `present[a]` whether the submesh stores stream a.
 */
export function readGeometryRecord(view, base, at, index, present) {
  const u32 = (k) => view.getUint32(base + k, true), f32 = (k) => view.getFloat32(base + k, true);
  const who = `submesh ${index} (VENC)`;
  const g = plainGeometry();
  const formats = Array.from({length: 6}, (_, a) => u32(4 * a));
  g.codedSizes = Array.from({length: 6}, (_, a) => u32(24 + 4 * a));
  g.indexCodedSize = u32(48);
  const flags = u32(52);
  g.positionOffset = [f32(56), f32(60), f32(64)];
  g.positionScale = f32(68);
  g.uvTransforms = [[0, 1, 2, 3].map((k) => f32(72 + 4 * k)), [0, 1, 2, 3].map((k) => f32(88 + 4 * k))];
  const bits = Array.from({length: 6}, (_, a) => view.getUint8(base + 104 + a));
  for (let k = 110; k < GEOMETRY_RECORD_SIZE; ++k)
    if (view.getUint8(base + k) !== 0) fail('BadValue', at + k, `${who}: reserved byte is not zero`);
  if ((flags & ~FLAG_MESHOPT) !== 0) fail('BadValue', at + 52, `${who}: unknown flags set`);
  g.meshopt = (flags & FLAG_MESHOPT) !== 0;
  for (let a = 0; a < 6; ++a) {
    const name = `${who} ${ATTRIBUTES[a]}`;
    if (!present[a]) {
      if (formats[a] !== 0 || g.codedSizes[a] !== 0 || bits[a] !== 0) fail('BadValue', at + 4 * a, `${name}: an absent stream has format, size and bits 0`);
      continue;
    }
    if (formats[a] > 4 || streamStride(a, formats[a]) === 0) fail('BadValue', at + 4 * a, `${name}: format ${formats[a]} is not one this attribute takes`);
    g.formats[a] = formats[a];
    if (!bitsAllowed(a, formats[a], bits[a])) fail('BadValue', at + 104 + a, `${name}: ${bits[a]} bits do not fit format ${FORMAT_NAMES[formats[a]]}`);
    g.bits[a] = bits[a] === 32 ? 0 : bits[a];
    if (g.meshopt !== (g.codedSizes[a] !== 0)) fail('BadValue', at + 24 + 4 * a, `${name}: a coded size is given exactly when the submesh is meshopt-coded`);
  }
  if (g.meshopt !== (g.indexCodedSize !== 0)) fail('BadValue', at + 48, `${who}: index coded size is given exactly when meshopt-coded`);
  const why = transformProblem(g);
  if (why) fail('BadValue', at + 56, `${who}: ${why}`);
  return g;
}

/** Bytes stream `a` takes in VTXD as the record declares (stored_stream_bytes). */
export const storedStreamBytes = (g, a, vertexCount) => (g.meshopt ? g.codedSizes[a] : vertexCount * streamStride(a, g.formats[a]));
/** Bytes the indices take in INDX (stored_index_bytes). */
export const storedIndexBytes = (g, indexCount, indexSize) => (g.meshopt ? g.indexCodedSize : indexCount * indexSize);

// MeshoptDecoder throws "Malformed buffer data: N" with meshopt's return code; the C++ reader's words.
export function decodeFailure(e) {
  const code = Number(/(-?\d+)\s*$/.exec(String(e?.message ?? e))?.[1]);
  if (code === -1) return 'the coded bytes are malformed or truncated (meshopt error -1)';
  if (code === -2) return 'the codec version is not supported (meshopt error -2)';
  if (code === -3) return 'the coded bytes do not end where the data does (meshopt error -3)';
  return `meshopt error ${Number.isFinite(code) ? code : String(e?.message ?? e)}`;
}

// Fields whose value the format fixes (padding, the tangent sign's magnitude): packed_problem.
function packedProblem(a, f, p, count) {
  const stride = streamStride(a, f);
  for (let v = 0; v < count; ++v) {
    const x = v * stride;
    const bad = (what) => `vertex ${v}: ${what}`;
    if (a === POSITION && (p[x + 6] | p[x + 7]) !== 0) return bad('position padding is not zero');
    if (a === NORMAL && f === 3 && (p[x + 2] | p[x + 3]) !== 0) return bad('normal padding is not zero');
    if (a === TANGENT) {
      if (f === 3) {
        if ((p[x + 2] !== 127 && p[x + 2] !== 129) || p[x + 3] !== 0) return bad('tangent sign is not +-127 followed by 0');
      } else {
        const sign = p[x + 4] | (p[x + 5] << 8);
        if ((sign !== 32767 && sign !== 32769) || (p[x + 6] | p[x + 7]) !== 0) return bad('tangent sign is not +-32767 followed by 0');
      }
    }
  }
  return '';
}

/**
 * Stream `a` of submesh `index` from its stored bytes (load_stream): `stored` is the slice of
 * VTXD, `at` its file offset. Returns {packed, floats}: the packed bytes (null for float32) and
 * the float32 values (a view into the file for uncoded float32 streams).
 */
export function loadStream(s, index, a, g, stored, at) {
  const f = g.formats[a], stride = streamStride(a, f);
  const name = `submesh ${index} ${ATTRIBUTES[a]} stream`;
  let plain = stored;
  if (g.meshopt) {
    // The vertex codec spends at least 4 bytes per 256 vertex bytes: a longer claim is corrupt.
    if (s.vertexCount * stride > 64 * stored.length + 64 * 256)
      fail('BadValue', at, `VTXD offset ${at}: ${name}: ${stored.length} coded bytes cannot hold ${s.vertexCount} vertices`);
    plain = new Uint8Array(s.vertexCount * stride);
    try {
      MeshoptDecoder.decodeVertexBuffer(plain, s.vertexCount, stride, stored);
    } catch (e) {
      fail('BadValue', at, `VTXD offset ${at}: ${name} (meshopt, ${stored.length} bytes): ${decodeFailure(e)}`);
    }
  }
  if (f === 0) {
    const n = s.vertexCount * COMPONENTS[a];
    // Uncoded: a view into the file (16-byte aligned); decoded: the decoder's fresh bytes.
    return {packed: null, floats: new Float32Array(plain.buffer, plain.byteOffset, n)};
  }
  const why = packedProblem(a, f, plain, s.vertexCount);
  if (why) fail('BadValue', at, `VTXD offset ${at}: ${name}: ${why}`);
  return {packed: plain, floats: dequantize(a, g, plain, s.vertexCount)};
}

/** The indices of submesh `index` (load_indices): a Uint16Array or Uint32Array of `indexSize`. */
export function loadIndices(s, index, g, indexCount, stored, at) {
  const Ctor = s.indexSize === 2 ? Uint16Array : Uint32Array;
  if (!g.meshopt) return new Ctor(stored.buffer, stored.byteOffset, indexCount);
  const who = `INDX offset ${at}: submesh ${index} indices`;
  // The index codec writes one code byte per triangle, and takes whole triangles only.
  if (indexCount % 3 !== 0 || indexCount / 3 > stored.length)
    fail('BadValue', at, `${who}: ${stored.length} coded bytes cannot hold ${indexCount} triangle-list indices`);
  // Decoded to 32 bits as in C++, so a u16 submesh's out-of-range index is seen by the invariants
  // (never wrapped to 16 bits); narrowed after they pass (narrowIndices).
  const out = new Uint32Array(indexCount);
  try {
    MeshoptDecoder.decodeIndexBuffer(new Uint8Array(out.buffer), indexCount, 4, stored);
  } catch (e) {
    fail('BadValue', at, `${who} (meshopt, ${stored.length} bytes): ${decodeFailure(e)}`);
  }
  return out;
}

/**
 * Whether a 1.2 sharing submesh `s` has positions of its own (vmesh_read.cpp's own_positions):
 * unorm16 positions under a position_offset other than its source's, compared componentwise as
 * C++'s float == does (float32 positions have offset 0, the same as the source's).
 */
export const ownPositions = (s, source) =>
  s.geometry.formats[POSITION] !== STREAM_FORMAT.float32 && s.geometry.positionOffset.some((x, k) => x !== source.geometry.positionOffset[k]);

/**
 * A 1.2 sharing submesh `s` (vmesh.md, "Shared geometry") takes its source's decoded arrays, the
 * same objects: the packed streams (`s.geometry.packed`), the indices and every float32 stream,
 * positions included unless they are its own (ownPositions): those its own position_offset
 * dequantises on the first read of `s.attributes[0]`, and keeps. Reading a file of many sharing
 * records costs one decode of each source, not one per record (the invariants need only the
 * extremes of its own positions, sharedPositionsFinite).
 */
export function shareGeometry(s, source) {
  const g = s.geometry;
  g.packed = source.geometry.packed.slice();
  s.indices = source.indices;
  s.attributes = source.attributes.slice();
  if (!ownPositions(s, source)) return;  // the source's positions array itself
  let positions = null;
  Object.defineProperty(s.attributes, POSITION, {
    enumerable: true,
    get: () => (positions ??= dequantize(POSITION, g, g.packed[POSITION], s.vertexCount)),
  });
}

// Per unorm16 position stream (its packed bytes): the least and greatest code of each component.
const codeExtremes = new WeakMap();

/**
 * Whether a sharing submesh's positions (unorm16, its own transform over its source's codes) are
 * all finite, as the invariants require, without computing them: offset + scale * q / 65535 grows
 * with q (scale >= 0), so only each component's extreme codes can round to an infinite float32.
 */
export function sharedPositionsFinite(s) {
  const g = s.geometry, packed = g.packed[POSITION];
  let extremes = codeExtremes.get(packed);
  if (!extremes) {
    extremes = [[65535, 65535, 65535], [0, 0, 0]];
    const dv = new DataView(packed.buffer, packed.byteOffset, packed.byteLength);
    for (let v = 0; v < s.vertexCount; ++v)
      for (let k = 0; k < 3; ++k) {
        const q = dv.getUint16(8 * v + 2 * k, true);
        extremes[0][k] = Math.min(extremes[0][k], q);
        extremes[1][k] = Math.max(extremes[1][k], q);
      }
    codeExtremes.set(packed, extremes);
  }
  return extremes.every((codes) => codes.every((q, k) => Number.isFinite(Math.fround(g.positionOffset[k] + g.positionScale * (q / 65535)))));
}

/** A u16 submesh's decoded indices as Uint16Array (after validation: every index < 65535). */
export function narrowIndices(s) {
  if (s.indexSize === 2 && s.indices instanceof Uint32Array) s.indices = Uint16Array.from(s.indices);
}

/** oct_decode: GL's snorm conversion, then the fold of the lower hemisphere; double, then float32
 * (the store into `out`, a Float32Array, rounds). Written in place: an array and a closure per
 * vertex made node's readVmesh of the compact ReciprocatingSaw take ~95 ms against ~25 ms now. */
export function octDecodeInto(qx, qy, maxQ, out, o) {
  const ex = Math.max(qx / maxQ, -1), ey = Math.max(qy / maxQ, -1);
  let x = ex, y = ey;
  const z = 1 - Math.abs(ex) - Math.abs(ey);
  const t = Math.max(-z, 0);
  x += x >= 0 ? -t : t;
  y += y >= 0 ? -t : t;
  const len = Math.sqrt(x * x + y * y + z * z);
  out[o] = x / len;
  out[o + 1] = y / len;
  out[o + 2] = z / len;
}

// dequantize_geometry for one stream: the values the vertex shader computes, as float32.
function dequantize(a, g, p, count) {
  const n = COMPONENTS[a], out = new Float32Array(count * n), f = g.formats[a], stride = streamStride(a, f);
  const dv = new DataView(p.buffer, p.byteOffset, p.byteLength);
  for (let v = 0; v < count; ++v) {
    const x = v * stride, o = v * n;
    if (a === POSITION) {
      for (let k = 0; k < 3; ++k) out[o + k] = g.positionOffset[k] + g.positionScale * (dv.getUint16(x + 2 * k, true) / 65535);
    } else if (a === UV0 || a === UV1) {
      const t = g.uvTransforms[a - UV0];
      for (let k = 0; k < 2; ++k) out[o + k] = t[k] + t[k + 2] * (dv.getUint16(x + 2 * k, true) / 65535);
    } else if (a === NORMAL || a === TANGENT) {
      if (f === 4) {
        octDecodeInto(dv.getInt16(x, true), dv.getInt16(x + 2, true), 32767, out, o);
        if (a === TANGENT) out[o + 3] = dv.getInt16(x + 4, true) < 0 ? -1 : 1;
      } else {
        octDecodeInto(dv.getInt8(x), dv.getInt8(x + 1), 127, out, o);
        if (a === TANGENT) out[o + 3] = dv.getInt8(x + 2) < 0 ? -1 : 1;
      }
    } else {
      for (let k = 0; k < 4; ++k) out[o + k] = f === 1 ? dv.getUint16(x + 2 * k, true) / 65535 : p[x + k] / 255;
    }
  }
  return out;
}
