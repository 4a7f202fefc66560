// Decoder tables, one per kind of encoded data in a .vmesh: the reader looks an encoding number up
// here and rejects one it does not know (BadValue), so a new encoding (quantised or meshopt-coded
// streams, WebP/PNG textures) is one entry here plus its chunk checks, not a new reader.
//
// Each entry says how many bytes the encoded data of one item occupies (the reader checks the
// canonical layout with it) and how to turn the stored bytes into what WebGL2 uploads.

/** Texture encodings of TEXR.encoding (vmesh.md, "TEXR record"). */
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
]);

/** Morph atlas encodings of the MRPH header (vmesh.md, "MRPH header record"). */
export const morphEncodings = new Map([
  [1, {name: 'rgba16f', texelBytes: 8}],
  [2, {name: 'rgba32f', texelBytes: 16}],
]);

/** The vertex stream encoding of VTXD in vmesh 1.0: tightly packed float32. */
export const vertexEncodings = new Map([[0, {name: 'float32', bytesPerComponent: 4}]]);
