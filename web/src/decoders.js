// Decoder tables, one per kind of encoded data in a .vmesh: the reader looks an encoding number up
// here and rejects one it does not know (BadValue), so a new encoding is one entry here plus its
// chunk checks, not a new reader. The compact geometry's stream formats and meshopt coding are
// vmesh_geometry.js's (one table of formats, STREAM_FORMAT).
//
// Each texture entry says how to turn the stored bytes into the RGBA8 levels WebGL2 uploads.
import {fail} from './errors.js';
import {mipFilterOf, nextMipLevel} from './texture_mips.js';

/**
 * An image decoder: the file's bytes and MIME type in, straight (not premultiplied) RGBA8 texels
 * with rows top first out, `{width, height, rgba}`; throws on a file it cannot decode. In a page,
 * `imageBitmapDecoder(gl)` (createImageBitmap); under node, a test's own (e.g. pngjs).
 * @typedef {(bytes: Uint8Array, mime: string) => Promise<{width: number, height: number, rgba: Uint8Array}>} ImageDecoder
 */

/**
 * png/webp levels: the stored files decoded (each must be exactly its level's size, else BadValue
 * at the file's first byte, as formats/src/texture_codec_*.cpp report a size mismatch or a file
 * that does not decode), then the levels from stored_levels on regenerated from the level above
 * with the spec's filter (texture_mips.js).
 */
async function decodeEncodedLevels(texture, index, decodeImage, mime) {
  const mips = [];
  for (const [l, file] of texture.files.entries()) {
    const w = Math.max(1, texture.width >>> l), h = Math.max(1, texture.height >>> l);
    let image;
    try {
      image = await decodeImage(file.bytes, mime);
    } catch (e) {
      fail('BadValue', file.offset, `texture ${index} level ${l}: the ${mime} file does not decode (${e?.message ?? e})`);
    }
    if (image.width !== w || image.height !== h)
      fail('BadValue', file.offset, `texture ${index} level ${l}: the file is ${image.width}x${image.height}, the level ${w}x${h}`);
    mips.push(image.rgba);
  }
  const filter = mipFilterOf(texture);
  for (let l = mips.length; l < texture.mipCount; ++l)
    mips.push(nextMipLevel(mips[l - 1], Math.max(1, texture.width >>> (l - 1)), Math.max(1, texture.height >>> (l - 1)), filter));
  return {mips};
}

/** Texture encodings of TEXR.encoding (vmesh.md, "TEXR record" and "Texture encodings"). */
export const textureEncodings = new Map([
  [
    1, {
      name: 'rgba8',
      /** Bytes of mip `level` of a w x h texture. */
      levelBytes: (w, h) => w * h * 4,
      /** Stored mips -> {mips: Uint8Array[]} ready for texImage2D(RGBA, UNSIGNED_BYTE). */
      decode: async (texture) => ({mips: texture.mips}),
    }
  ],
  [2, {name: 'png', decode: (texture, decodeImage, index) => decodeEncodedLevels(texture, index, decodeImage, 'image/png')}],
  [3, {name: 'webp', decode: (texture, decodeImage, index) => decodeEncodedLevels(texture, index, decodeImage, 'image/webp')}],
]);

/**
 * Every texture's RGBA8 levels, decoded where they are encoded (errors: FormatError).
 * @param {{textures: object[]}} mesh from readVmesh
 * @param {ImageDecoder} [decodeImage] needed only when a texture is png or webp
 * @returns {Promise<{mips: Uint8Array[]}[]>}
 */
export async function decodeTextures(mesh, decodeImage) {
  mesh.textures.forEach((t, i) => {
    if (t.encoding !== 1 && !decodeImage) throw new Error(`texture ${i} is ${textureEncodings.get(t.encoding).name}: an image decoder is needed`);
  });
  // Decoded side by side; the first failure in texture order is reported (deterministic). A texture
  // that shares an earlier one's data (vmesh 1.2) takes that decode: the same levels, decoded once.
  const pending = [];
  mesh.textures.forEach((t, i) => pending.push(t.sharesDataOf >= 0 ? pending[t.sharesDataOf] : textureEncodings.get(t.encoding).decode(t, decodeImage, i)));
  const settled = await Promise.allSettled(pending);
  const failed = settled.find((r) => r.status === 'rejected');
  if (failed) throw failed.reason;
  return settled.map((r) => r.value);
}

/**
 * The browser's decoder: createImageBitmap with no colour-space conversion, premultiplication or
 * orientation (vmesh.md, "Texture encodings"), the bitmap uploaded to an RGBA8 texture and read
 * back through a framebuffer: the exact texels (a 2D canvas would premultiply alpha).
 * @param {WebGL2RenderingContext} gl
 * @returns {ImageDecoder}
 */
export function imageBitmapDecoder(gl) {
  return async (bytes, mime) => {
    const bitmap = await createImageBitmap(new Blob([bytes], {type: mime}), {colorSpaceConversion: 'none', premultiplyAlpha: 'none', imageOrientation: 'none'});
    const {width, height} = bitmap;
    const tex = gl.createTexture(), fbo = gl.createFramebuffer();
    const rgba = new Uint8Array(width * height * 4);
    try {
      gl.bindTexture(gl.TEXTURE_2D, tex);
      gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
      gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
      gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, bitmap);
      gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0);
      gl.pixelStorei(gl.PACK_ALIGNMENT, 1);
      // The texture's row 0 is the image's top row, and readPixels returns row 0 first.
      gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.deleteFramebuffer(fbo);
      gl.deleteTexture(tex);
      bitmap.close();
    }
    return {width, height, rgba};
  };
}

/** Morph atlas encodings of the MRPH header (vmesh.md, "MRPH header record"). */
export const morphEncodings = new Map([
  [1, {name: 'rgba16f', texelBytes: 8}],
  [2, {name: 'rgba32f', texelBytes: 16}],
  // 1.1: steps and meshopt-coded 16-bit codes in the file (vmesh_morph.js), RGBA32F texels decoded
  [3, {name: 'int16-meshopt', texelBytes: 16}],
]);
