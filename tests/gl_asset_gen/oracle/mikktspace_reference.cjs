#!/usr/bin/env node
// Writes the MikkTSpace reference tangents of one glTF primitive, for tangents_reference_test.
//
//   npm install --prefix DIR mikktspace@1.1.1
//   NODE_PATH=DIR/node_modules node mikktspace_reference.cjs MODEL.gltf OUT.bin [MESH [PRIMITIVE]]
//
// The oracle is the npm `mikktspace` package (Morten Mikkelsen's reference algorithm compiled to
// WebAssembly). It takes unindexed triangles, so the primitive is unwelded corner by corner in
// index order; its README says glTF needs tangent.w negated (glTF's v runs down the image), which
// is done here. Output: "VTAN", u32 corner count, then 4 float32 (x, y, z, w) per corner, little
// endian. Only .gltf with external .bin buffers and float / unsigned index accessors are read.
'use strict';
const fs = require('fs');
const path = require('path');
const { generateTangents } = require('mikktspace');

const [model, out, meshArg, primArg] = process.argv.slice(2);
if (!model || !out) {
  console.error('usage: mikktspace_reference.cjs MODEL.gltf OUT.bin [MESH [PRIMITIVE]]');
  process.exit(2);
}
const gltf = JSON.parse(fs.readFileSync(model, 'utf8'));
const buffers = gltf.buffers.map((b) => fs.readFileSync(path.join(path.dirname(model), b.uri)));
const comps = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };

function read(index) {
  const a = gltf.accessors[index];
  const bv = gltf.bufferViews[a.bufferView];
  const n = comps[a.type];
  const size = { 5126: 4, 5125: 4, 5123: 2, 5121: 1 }[a.componentType];
  const stride = bv.byteStride || size * n;
  const buf = buffers[bv.buffer];
  const base = (bv.byteOffset || 0) + (a.byteOffset || 0);
  const outArr = new Float64Array(a.count * n);
  for (let i = 0; i < a.count; i++) {
    for (let c = 0; c < n; c++) {
      const o = base + i * stride + c * size;
      outArr[i * n + c] = { 5126: () => buf.readFloatLE(o), 5125: () => buf.readUInt32LE(o),
                            5123: () => buf.readUInt16LE(o), 5121: () => buf.readUInt8(o) }[a.componentType]();
    }
  }
  return outArr;
}

const prim = gltf.meshes[Number(meshArg || 0)].primitives[Number(primArg || 0)];
const pos = read(prim.attributes.POSITION);
const nrm = read(prim.attributes.NORMAL);
const uv = read(prim.attributes.TEXCOORD_0);
const idx = read(prim.indices);
const corners = idx.length;
const P = new Float32Array(corners * 3), N = new Float32Array(corners * 3), T = new Float32Array(corners * 2);
for (let c = 0; c < corners; c++) {
  const v = idx[c];
  for (let k = 0; k < 3; k++) { P[c * 3 + k] = pos[v * 3 + k]; N[c * 3 + k] = nrm[v * 3 + k]; }
  for (let k = 0; k < 2; k++) T[c * 2 + k] = uv[v * 2 + k];
}
const tangents = generateTangents(P, N, T);
for (let c = 0; c < corners; c++) tangents[c * 4 + 3] *= -1;  // glTF convention
const header = Buffer.alloc(8);
header.write('VTAN', 0, 'ascii');
header.writeUInt32LE(corners, 4);
fs.writeFileSync(out, Buffer.concat([header, Buffer.from(tangents.buffer, tangents.byteOffset, tangents.byteLength)]));
console.log(`wrote ${corners} corner tangents to ${out}`);
