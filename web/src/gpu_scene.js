// The GPU copy of a scene (runtime/src/gl_scene.cpp): vertex arrays and buffers per submesh, the
// instance buffer (the INST records as stored), textures with their samplers, the morph atlas,
// the environment cube, the DFG table and the LTC tables. Everything is made from the parsed
// scene, which stays the record: after a context loss the same call rebuilds it all.
export {decodeTextures} from './decoders.js';
import {DFG_TABLE_SIZE, makeDfgTable} from './dfg.js';
import {floatToHalf, HALF_MAX} from './half.js';
import {maxLod, usesStoredDfg} from './venv.js';
import {attributeLayout, streamStride} from './vmesh_geometry.js';

let builtInDfg = null;  // formats/dfg.h's table as RG16F, made on first use
export const LOC_INSTANCE0 = 6;

const half = (v) => floatToHalf(Math.min(Math.max(v, -HALF_MAX), HALF_MAX));

/** The four sampler parameters of the texture bound to `target`. */
export function setSampling(gl, target, minFilter, magFilter, wrapS, wrapT) {
  gl.texParameteri(target, gl.TEXTURE_MIN_FILTER, minFilter);
  gl.texParameteri(target, gl.TEXTURE_MAG_FILTER, magFilter);
  gl.texParameteri(target, gl.TEXTURE_WRAP_S, wrapS);
  gl.texParameteri(target, gl.TEXTURE_WRAP_T, wrapT);
}

function uploadTexture(gl, t, decoded, bytes) {
  const id = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, id);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
  // sRGB maps through SRGB8_ALPHA8, so the sampler returns linear values (no pow in the shader).
  const internal = t.srgb ? gl.SRGB8_ALPHA8 : gl.RGBA8;
  decoded.mips.forEach((level, l) => {
    const w = Math.max(1, t.width >>> l), h = Math.max(1, t.height >>> l);
    gl.texImage2D(gl.TEXTURE_2D, l, internal, w, h, 0, gl.RGBA, gl.UNSIGNED_BYTE, level);
    bytes.textures += 4 * w * h;
  });
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAX_LEVEL, decoded.mips.length - 1);
  setSampling(gl, gl.TEXTURE_2D, t.sampler.minFilter, t.sampler.magFilter, t.sampler.wrapS, t.sampler.wrapT);
  return id;
}

// The records' GL textures and samplers (gl_scene.cpp's upload_textures): a record sharing an
// earlier one's data (vmesh 1.2, sharesDataOf) and its colour space gets that record's texture,
// uploaded once; every record samples through the sampler object of its Sampler, one per distinct.
function uploadTextures(gl, mesh, decoded, gpu) {
  const samplers = new Map();
  mesh.textures.forEach((t, i) => {
    const owner = t.sharesDataOf;
    if (owner >= 0 && owner < i && mesh.textures[owner].srgb === t.srgb) {
      gpu.textures.push(gpu.textures[owner]);
    } else {
      gpu.textures.push(uploadTexture(gl, t, decoded[i], gpu.bytes));
      gpu.ownedTextures.push(gpu.textures[i]);
    }
    const {minFilter, magFilter, wrapS, wrapT} = t.sampler, key = `${minFilter}/${magFilter}/${wrapS}/${wrapT}`;
    if (!samplers.has(key)) {
      const sampler = gl.createSampler();
      gl.samplerParameteri(sampler, gl.TEXTURE_MIN_FILTER, minFilter);
      gl.samplerParameteri(sampler, gl.TEXTURE_MAG_FILTER, magFilter);
      gl.samplerParameteri(sampler, gl.TEXTURE_WRAP_S, wrapS);
      gl.samplerParameteri(sampler, gl.TEXTURE_WRAP_T, wrapT);
      samplers.set(key, sampler);
    }
    gpu.samplers.push(samplers.get(key));
  });
}

// The morph atlas as an integer texture, one sampler type for every encoding (gl_scene.cpp's
// upload_morph_atlas, vertex.vert.glsl's morph_delta): int16-meshopt's codes as RGBA16I (8 bytes
// a texel, the decoded RGBA32F's half; the steps are uniforms), rgba16f's half bits as RGBA16I,
// rgba32f's float bits as RGBA32I.
function uploadMorphAtlas(gl, morph, gpu) {
  const {width, height, encoding} = morph, texels = width * height;
  gpu.morphAtlas = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, gpu.morphAtlas);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
  if (encoding === 3) {
    // The morphed submeshes' codes from texel 0 (x, y, z; A = 0), zero after.
    const rgba = new Int16Array(texels * 4), n = Math.min(morph.codes.length / 3, texels);
    for (let i = 0; i < n; ++i)
      for (let c = 0; c < 3; ++c) rgba[4 * i + c] = morph.codes[3 * i + c];
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA16I, width, height, 0, gl.RGBA_INTEGER, gl.SHORT, rgba);
    gpu.bytes.morphAtlas = texels * 8;
  } else {
    const b = morph.texels, halfTexels = encoding === 1;
    const data = halfTexels ? new Int16Array(b.buffer, b.byteOffset, b.length / 2) : new Int32Array(b.buffer, b.byteOffset, b.length / 4);
    gl.texImage2D(gl.TEXTURE_2D, 0, halfTexels ? gl.RGBA16I : gl.RGBA32I, width, height, 0, gl.RGBA_INTEGER, halfTexels ? gl.SHORT : gl.INT, data);
    gpu.bytes.morphAtlas = texels * (halfTexels ? 8 : 16);
  }
  gpu.morphEncoding = encoding;
  // Integer textures are complete only with NEAREST filters.
  setSampling(gl, gl.TEXTURE_2D, gl.NEAREST, gl.NEAREST, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE);
}

function uploadFloatTexture(gl, width, height, data, internal, type) {
  const id = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, id);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
  gl.texImage2D(gl.TEXTURE_2D, 0, internal, width, height, 0, gl.RGBA, type, data);
  setSampling(gl, gl.TEXTURE_2D, gl.LINEAR, gl.LINEAR, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE);
  return id;
}

// `source`: the GPU copy of the earlier submesh whose stored geometry this one uses (vmesh 1.2,
// geometrySource), whose buffers it takes instead of uploading its own (gl_scene.cpp's
// upload_submesh); its own vertex array holds its node's instance columns.
function uploadSubmesh(gl, s, mesh, instanceBuffer, source, bytes) {
  const g = {vao: gl.createVertexArray(), vbo: [], ibo: null, indexType: 0, vertexBytes: 0};
  gl.bindVertexArray(g.vao);
  // A sharing submesh's streams are its source's, so presence is read from the source's buffers:
  // reading s.attributes[0] of one with positions of its own would dequantise them (a getter:
  // vmesh_geometry.js's shareGeometry) for nothing.
  for (let a = 0; a < s.attributes.length; ++a) {
    const stream = source ? null : s.attributes[a];
    if (source ? !source.vbo[a] : !stream) {
      gl.disableVertexAttribArray(a);
      continue;
    }
    const format = s.geometry.formats[a], packed = s.geometry.packed[a];
    if (source) {
      g.vbo[a] = source.vbo[a];
      gl.bindBuffer(gl.ARRAY_BUFFER, g.vbo[a]);
    } else {
      g.vbo[a] = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, g.vbo[a]);
      // Compact streams as stored (normalized integers the vertex shader decodes), as gl_scene.cpp.
      gl.bufferData(gl.ARRAY_BUFFER, packed ?? stream, gl.STATIC_DRAW);
      g.vertexBytes += (packed ?? stream).byteLength;
    }
    const layout = attributeLayout(gl, a, format);
    gl.enableVertexAttribArray(a);
    gl.vertexAttribPointer(a, layout.size, layout.type, layout.normalized, streamStride(a, format), 0);
  }
  const node = mesh.nodes[s.node];
  if (node.instanceCount > 0) {
    gl.bindBuffer(gl.ARRAY_BUFFER, instanceBuffer);
    for (let c = 0; c < 4; ++c) {
      gl.enableVertexAttribArray(LOC_INSTANCE0 + c);
      gl.vertexAttribPointer(LOC_INSTANCE0 + c, 4, gl.FLOAT, false, 80, node.firstInstance * 80 + c * 16);
      gl.vertexAttribDivisor(LOC_INSTANCE0 + c, 1);
    }
  }
  bytes.vertex += g.vertexBytes;
  if (source) {  // the source's indices (the reader checks that their count and size are equal)
    g.ibo = source.ibo;
    g.indexType = source.indexType;
  } else {
    g.ibo = gl.createBuffer();
    g.indexType = s.indexSize === 2 ? gl.UNSIGNED_SHORT : gl.UNSIGNED_INT;
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, g.ibo);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, s.indices, gl.STATIC_DRAW);
    bytes.index += s.indices.byteLength;
  }
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, g.ibo);
  gl.bindVertexArray(null);
  return g;
}

/**
 * Uploads the scene. `decoded` from decodeTextures. Throws GlError on a GL error.
 * @param {WebGL2RenderingContext} gl
 * @param {{mesh: object, environment: object, ltc: object | null}} scene
 */
export function uploadScene(gl, scene, decoded) {
  const {mesh, environment: env} = scene;
  const gpu = {
    submeshes: [],
    textures: [],  // per texture record: the GL texture of its levels (shared data: the owner's)
    samplers: [],  // per texture record: its sampler object
    ownedTextures: [],
    white: null,
    instanceBuffer: null,
    morphAtlas: null,
    morphEncoding: 0,
    // GPU bytes as uploaded, shared data once (renderer.h's GpuBytes): not the environment or tables.
    bytes: {vertex: 0, index: 0, textures: 0, morphAtlas: 0, instances: 0},
    envCube: null,
    envLevels: 0,
    envMaxLod: 0,
    dfg: null,
    ltc1: null,
    ltc2: null,
    ltcSize: 0
  };
  if (mesh.instances.length) {
    gpu.instanceBuffer = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, gpu.instanceBuffer);
    gl.bufferData(gl.ARRAY_BUFFER, mesh.instanceBytes, gl.STATIC_DRAW);
    gpu.bytes.instances = mesh.instanceBytes.byteLength;
  }
  mesh.submeshes.forEach((s, i) => {
    const from = s.geometrySource ?? -1, source = from >= 0 && from < i ? gpu.submeshes[from] : null;
    gpu.submeshes.push(uploadSubmesh(gl, s, mesh, gpu.instanceBuffer, source, gpu.bytes));
  });
  uploadTextures(gl, mesh, decoded, gpu);
  gpu.white = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, gpu.white);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, 1, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array([255, 255, 255, 255]));
  setSampling(gl, gl.TEXTURE_2D, gl.NEAREST, gl.NEAREST, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE);

  if (mesh.morph.width > 0) uploadMorphAtlas(gl, mesh.morph, gpu);

  gpu.envCube = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_CUBE_MAP, gpu.envCube);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
  env.levels.forEach((level, l) => {
    const face = level.size * level.size * 4;
    for (let f = 0; f < 6; ++f)
      gl.texImage2D(
          gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, l, gl.RGBA16F, level.size, level.size, 0, gl.RGBA, gl.HALF_FLOAT,
          level.texels.subarray(f * face, (f + 1) * face));
  });
  gpu.envLevels = env.levels.length;
  gpu.envMaxLod = maxLod(env);
  gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAX_LEVEL, env.levels.length - 1);
  setSampling(gl, gl.TEXTURE_CUBE_MAP, gl.LINEAR_MIPMAP_LINEAR, gl.LINEAR, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE);

  // DFG: RG16F; the venv's table only when it is formats/dfg.h's (venv 1.2, height-correlated
  // Smith), else that table integrated here, as gl_scene.cpp does: a 1.0/1.1 file's Smith-Schlick
  // table would make the IBL specular depend on which version wrote the file.
  let size = env.dfg.size, rg = env.dfg.texels;
  if (!usesStoredDfg(env)) {
    size = DFG_TABLE_SIZE;
    rg = builtInDfg ??= Uint16Array.from(makeDfgTable(), half);  // ~0.25 s of CPU: once a page
  }
  gpu.dfg = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, gpu.dfg);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RG16F, size, size, 0, gl.RG, gl.HALF_FLOAT, rg);
  setSampling(gl, gl.TEXTURE_2D, gl.LINEAR, gl.LINEAR, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE);

  const t = scene.ltc;
  if (t) {
    // float32 as stored where float textures filter (OES_texture_float_linear); else RGBA16F.
    if (t.encoding === 1 && gl.getExtension('OES_texture_float_linear')) {
      gpu.ltc1 = uploadFloatTexture(gl, t.size, t.size, t.ltc1, gl.RGBA32F, gl.FLOAT);
      gpu.ltc2 = uploadFloatTexture(gl, t.size, t.size, t.ltc2, gl.RGBA32F, gl.FLOAT);
    } else {
      gpu.ltc1 = uploadFloatTexture(gl, t.size, t.size, Uint16Array.from(t.ltc1, half), gl.RGBA16F, gl.HALF_FLOAT);
      gpu.ltc2 = uploadFloatTexture(gl, t.size, t.size, Uint16Array.from(t.ltc2, half), gl.RGBA16F, gl.HALF_FLOAT);
    }
    gpu.ltcSize = t.size;
  }
  gl.bindTexture(gl.TEXTURE_2D, null);
  checkGl(gl, 'uploading the scene');
  return gpu;
}

// The variant bits that change a program's vertex stage (instanced | morph): the geometry-only
// passes (shadows, prepass, pick) key their programs on these alone (runtime/src/gl_scene.h).
export const GEOMETRY_BITS = 8 | 16;

/** Throws GlError when the bound framebuffer (named `what`) is incomplete. */
export function checkComplete(gl, what) {
  if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE)
    throw Object.assign(new Error(`the ${what} framebuffer is incomplete`), {code: 'GlError'});
}

/** Throws {code: 'GlError'} with the pending gl.getError codes. */
export function checkGl(gl, where) {
  const codes = [];
  for (let e = gl.getError(); e !== gl.NO_ERROR && e !== gl.CONTEXT_LOST_WEBGL; e = gl.getError()) codes.push('0x' + e.toString(16));
  if (codes.length) throw Object.assign(new Error(`${where}: glGetError ${codes.join(', ')}`), {code: 'GlError'});
}
