// The coded morph atlas of vmesh 1.2 (docs/formats/vmesh.md, "Coded morph atlas", MRPH encoding 3
// `int16-meshopt`): the steps, block sizes and meshopt-coded codes of MRPD, decoded to the
// RGBA32F texels the renderer uploads (float32(code) * step: the product of a 16-bit integer and
// a float32 is exact in double, so Math.fround gives the C++ reader's float32 product). A port
// of formats/src/vmesh_morph.cpp's load_morph_data with the same checks, codes and byte offsets.
import {fail} from './errors.js';
import {decodeFailure, MeshoptDecoder} from './vmesh_geometry.js';

export const MORPH_INT16_MESHOPT = 3;
/** The first minor that may code its morph atlas (vmesh.md, "Versions": 1.1 readers did not all know it). */
const MINOR_CODED_MORPH = 2;

// Bytes per coded element of a submesh: its texels' x, y, z codes, padded to 4 bytes.
const elementStride = (tpv) => Math.floor((tpv * 6 + 3) / 4) * 4;

/**
 * Reads MRPD (`mrpd`: {offset, size, payload, view}) into mesh.morph, whose MRPH fields and the
 * submeshes are read: the raw texels, or for int16-meshopt the steps, codes and decoded texels.
 */
export function loadMorphData(mesh, mrpd, mrphOffset) {
  const morph = mesh.morph;
  if (morph.encoding !== MORPH_INT16_MESHOPT) {
    morph.texels = mrpd.payload;
    return;
  }
  if (mesh.version.minor < MINOR_CODED_MORPH) fail('BadValue', mrphOffset + 8, `MRPH: the int16-meshopt encoding in a version 1.${mesh.version.minor} file (it needs 1.${MINOR_CODED_MORPH})`);
  let total = 0, morphed = 0;
  mesh.submeshes.forEach((s, i) => {
    if (s.morphTargetCount === 0) return;
    if (s.morphTexelsPerVertex !== 2 && s.morphTexelsPerVertex !== 3)
      fail('BadValue', mrpd.offset, `MRPD: submesh ${i} has ${s.morphTexelsPerVertex} morph texels per vertex (2 or 3)`);
    if (s.morphFirstTarget + s.morphTargetCount > morph.targets.length)
      fail('BadReference', mrpd.offset, `MRPD: submesh ${i}'s morph targets run past the target table`);
    if (s.morphBaseTexel !== total)
      fail('BadLayout', mrpd.offset, `MRPD (int16-meshopt): submesh ${i}'s morph_base_texel ${s.morphBaseTexel} is not the packed ${total}`);
    total += s.morphTargetCount * s.vertexCount * s.morphTexelsPerVertex;
    ++morphed;
  });
  if (morph.width === 0 || total === 0 || morph.height !== Math.ceil(total / morph.width))
    fail('BadValue', mrphOffset, `MRPH (int16-meshopt): a ${morph.width} x ${morph.height} atlas for ${total} texels (the rows they fill are required)`);
  const T = morph.targets.length;
  const head = 12 * T + 4 * morphed;
  if (mrpd.size < head) fail('Truncated', mrpd.offset, `MRPD (int16-meshopt) is ${mrpd.size} bytes, its steps and sizes need ${head}`);
  const v = mrpd.view;
  morph.steps = [];
  for (let t = 0; t < T; ++t) {
    const step = [];
    for (let k = 0; k < 3; ++k) {
      const x = v.getFloat32(12 * t + 4 * k, true);
      if (!Number.isFinite(x) || !(x >= 0))
        fail('BadValue', mrpd.offset + 12 * t + 4 * k, `MRPD: step ${k} of target ${t} is not a finite number >= 0`);
      step.push(x);
    }
    morph.steps.push(step);
  }
  const sizes = [];
  let end = head;
  mesh.submeshes.forEach((s, i) => {
    if (s.morphTargetCount === 0) return;
    const b = sizes.length, field = mrpd.offset + 12 * T + 4 * b;
    const size = v.getUint32(12 * T + 4 * b, true);
    if (size === 0) fail('BadValue', field, `MRPD: coded block ${b} is empty`);
    // The vertex codec spends at least 2 header bits per 16 elements per byte lane (>= 1/64 of
    // its data): refuse before allocating anything.
    const data = s.morphTargetCount * s.vertexCount * elementStride(s.morphTexelsPerVertex);
    if (data > 64 * size) fail('BadValue', field, `MRPD: coded block ${b} of ${size} bytes cannot hold submesh ${i}'s ${data} bytes of codes`);
    sizes.push(size);
    end += size;
  });
  if (end !== mrpd.size)
    fail('BadLayout', mrpd.offset + 12 * T, `MRPD: its coded blocks take ${end - head} bytes, but ${mrpd.size - head} follow the sizes`);
  const codes = new Int16Array(total * 3);
  let at = head, b = 0;
  mesh.submeshes.forEach((s, i) => {
    if (s.morphTargetCount === 0) return;
    const tpv = s.morphTexelsPerVertex, stride = elementStride(tpv);
    const count = s.morphTargetCount * s.vertexCount;
    const coded = mrpd.payload.subarray(at, at + sizes[b]);
    const who = `MRPD offset ${at}: submesh ${i}'s morph deltas (int16-meshopt, ${sizes[b]} bytes)`;
    const plain = new Uint8Array(count * stride);
    try {
      MeshoptDecoder.decodeVertexBuffer(plain, count, stride, coded);
    } catch (e) {
      fail('BadValue', mrpd.offset + at, `${who}: ${decodeFailure(e)}`);
    }
    const dv = new DataView(plain.buffer, plain.byteOffset, plain.byteLength);
    for (let e = 0; e < count; ++e) {
      for (let p = tpv * 6; p < stride; ++p)
        if (plain[e * stride + p] !== 0) fail('BadValue', mrpd.offset + at, `${who}: element ${e} has non-zero padding`);
      for (let k = 0; k < tpv * 3; ++k) {
        const q = dv.getInt16(e * stride + 2 * k, true);
        if (q === -32768) fail('BadValue', mrpd.offset + at, `${who}: element ${e} holds the code -32768`);
        codes[(s.morphBaseTexel + e * tpv) * 3 + k] = q;
      }
    }
    at += sizes[b++];
  });
  morph.codes = codes;
  morph.texels = dequantizeMorph(mesh);
}

/** The RGBA32F texels (as bytes) of an int16-meshopt atlas: code * step, A = 0, zero padding. */
export function dequantizeMorph(mesh) {
  const morph = mesh.morph;
  const f = new Float32Array(morph.width * morph.height * 4);
  for (const s of mesh.submeshes) {
    const tpv = s.morphTexelsPerVertex;
    for (let t = 0; t < s.morphTargetCount; ++t) {
      const step = morph.steps[s.morphFirstTarget + t];
      for (let e = 0; e < s.vertexCount * tpv; ++e) {
        const i = s.morphBaseTexel + t * s.vertexCount * tpv + e;
        for (let c = 0; c < 3; ++c) f[i * 4 + c] = Math.fround(morph.codes[i * 3 + c] * step[e % tpv]);
      }
    }
  }
  return new Uint8Array(f.buffer);
}
