// The checks the C++ decoders make on a stored PNG or WebP level before they allocate its
// width x height x 4 texels (formats/src/texture_codec_png.cpp check_png_data,
// texture_codec_webp.cpp decode_webp_level and check_webp_framing), in the same order and at the
// same offsets, so that a hostile header over a few bytes fails here, before createImageBitmap
// decodes (and the page allocates) up to a gigabyte. Each returns null or {offset, message}, the
// offset relative to the file's first byte.

const be32 = (b, at) => ((b[at] << 24) | (b[at + 1] << 16) | (b[at + 2] << 8) | b[at + 3]) >>> 0;
const le32 = (b, at) => (b[at] | (b[at + 1] << 8) | (b[at + 2] << 16) | (b[at + 3] << 24)) >>> 0;
const tag = (b, at) => String.fromCharCode(b[at], b[at + 1], b[at + 2], b[at + 3]);

// Deflate's best ratio (RFC 1951): 258 bytes from a length/distance pair of at least 2 bits.
const DEFLATE_MAX_RATIO = 1032;

/**
 * After the signature and IHDR size checks: the bit depth, every chunk inside the file, and IDAT
 * bytes enough for the declared image at deflate's best ratio.
 * @param {Uint8Array} b the PNG file
 * @returns {{offset: number, message: string} | null}
 */
export function checkPngData(b, width, height) {
  const depth = b[24], colour = b[25];
  const channels = colour === 0 ? 1 : colour === 2 ? 3 : colour === 3 ? 1 : colour === 4 ? 2 : 4;
  if (depth === 0 || depth > 16) return {offset: 24, message: `the PNG bit depth ${depth} is invalid`};
  const rowBytes = Math.floor((width * channels * depth + 7) / 8);
  const raw = height * (1 + rowBytes);
  let idat = 0, firstIdat = 0;
  for (let at = 8; at + 12 <= b.length;) {
    const length = be32(b, at);
    if (length > b.length - at - 12)
      return {offset: at, message: `a PNG chunk declares ${length} bytes, ${b.length - at - 12} are present`};
    const type = tag(b, at + 4);
    if (type === 'IDAT') {
      if (idat === 0) firstIdat = at;
      idat += length;
    }
    if (type === 'IEND') break;
    at += 12 + length;
  }
  if (idat * DEFLATE_MAX_RATIO < raw)
    return {offset: firstIdat, message: `the PNG's ${idat} IDAT bytes cannot hold a ${width}x${height} image`};
  // Then libpng's own IHDR rules (PNG specification 11.2.2), which C++ reports where libpng stops
  // reading: after the IHDR chunk and its CRC, byte 33.
  const depths = {0: [1, 2, 4, 8, 16], 2: [8, 16], 3: [1, 2, 4, 8], 4: [8, 16], 6: [8, 16]}[colour];
  if (!depths || !depths.includes(depth) || b[26] !== 0 || b[27] !== 0 || b[28] > 1)
    return {offset: 33, message: `the PNG header is invalid (bit depth ${depth}, colour type ${colour})`};
  return null;
}

// libwebp's MAX_CHUNK_PAYLOAD (~0u - 8 - 1) and MAX_IMAGE_AREA.
const WEBP_MAX_CHUNK_PAYLOAD = 0xfffffff6;
const WEBP_MAX_IMAGE_AREA = 2 ** 32;

/** A VP8 key frame header at `p` (libwebp's VP8GetInfo): its size, or null. */
function vp8FrameSize(b, p, chunkSize) {
  if (b[p + 3] !== 0x9d || b[p + 4] !== 0x01 || b[p + 5] !== 0x2a) return null;
  const bits = b[p] | (b[p + 1] << 8) | (b[p + 2] << 16);
  // A key frame, a known profile, shown, its first partition shorter than the chunk.
  if ((bits & 1) || ((bits >> 1) & 7) > 3 || !((bits >> 4) & 1) || (bits >>> 5) >= chunkSize) return null;
  const width = (b[p + 6] | (b[p + 7] << 8)) & 0x3fff, height = (b[p + 8] | (b[p + 9] << 8)) & 0x3fff;
  return width && height ? {width, height} : null;
}

/** VP8L's signature byte and zero version bits at `p` (VP8LCheckSignature; 5 bytes present). */
const vp8lSignature = (b, p) => b.length - p >= 5 && b[p] === 0x2f && b[p + 4] >> 5 === 0;

/**
 * The size and animation flag WebPGetFeatures reports for a WebP file, or null where it fails (C++
 * reports that at the file's first byte). A port of libwebp's ParseHeadersInternal as
 * WebPGetFeatures runs it: without "all data" (so the RIFF size and the VP8/VP8L chunk size are
 * never held against the bytes present), and where the data end early after a VP8X chunk, success
 * with the canvas size. Chunk sizes as libwebp checks them (the WebP container spec, RFC 9649,
 * frames each chunk as tag, u32 payload size, payload, a pad byte after an odd size):
 *   - RIFF: at least 12 ("WEBP" and one chunk header), at most MAX_CHUNK_PAYLOAD;
 *   - VP8X: exactly 10, its 10 bytes present, the canvas under 2^32 texels; animated: done;
 *   - each chunk after VP8X up to the first VP8/VP8L one (that one included): at most
 *     MAX_CHUNK_PAYLOAD, and the padded chunks so far (a u32 sum from 22) inside the RIFF size;
 *   - VP8/VP8L: at most the RIFF size - 12; VP8's first partition shorter than it; a VP8L chunk's
 *     size is not checked at all (its 5 header bytes are read from the bytes present, even past
 *     a declared size of 0), nor is its image data.
 * Without VP8X, a first chunk that is neither VP8 nor VP8L is read as a raw bitstream.
 */
function webpFeatures(b) {
  // Without "RIFF" libwebp reads a raw bitstream, but C++'s framing check then fails at byte 0 too.
  if (b.length < 20 || tag(b, 0) !== 'RIFF' || tag(b, 8) !== 'WEBP') return null;
  const riffSize = le32(b, 4);  // counts from byte 8
  if (riffSize < 12 || riffSize > WEBP_MAX_CHUNK_PAYLOAD) return null;
  let at = 12, canvas = null;
  if (tag(b, at) === 'VP8X') {
    if (le32(b, at + 4) !== 10 || at + 18 > b.length) return null;
    canvas = {width: 1 + (b[24] | (b[25] << 8) | (b[26] << 16)), height: 1 + (b[27] | (b[28] << 8) | (b[29] << 16)), animated: false};
    if (canvas.width * canvas.height >= WEBP_MAX_IMAGE_AREA) return null;
    if (b[20] & 0x02) return {...canvas, animated: true};
    at += 18;
    // The chunks before the image (ALPH, ICCP, ...); data ending early is success (the canvas).
    for (let total = 22;;) {
      if (b.length - at < 8) return canvas;
      const size = le32(b, at + 4);
      if (size > WEBP_MAX_CHUNK_PAYLOAD) return null;
      total = (total + 8 + size + (size & 1)) % 2 ** 32;
      if (total > riffSize) return null;
      const t = tag(b, at);
      if (t === 'VP8 ' || t === 'VP8L') break;
      if (b.length - at < 8 + size + (size & 1)) return canvas;
      at += 8 + size + (size & 1);
    }
  }
  const chunk = tag(b, at);
  let p = at, chunkSize = b.length - at, lossless;
  if (chunk === 'VP8 ' || chunk === 'VP8L') {
    chunkSize = le32(b, at + 4);
    if (chunkSize > riffSize - 12) return null;
    p = at + 8;
    lossless = chunk === 'VP8L';
  } else {
    lossless = vp8lSignature(b, p);
  }
  // The frame header's bytes missing: an error without VP8X, the canvas with it.
  if (b.length - p < (lossless ? 5 : 10)) return canvas;
  let size;
  if (!lossless) {
    size = vp8FrameSize(b, p, chunkSize);
  } else if (vp8lSignature(b, p)) {
    const bits = le32(b, p + 1);
    size = {width: (bits & 0x3fff) + 1, height: ((bits >>> 14) & 0x3fff) + 1};
  }
  if (!size || (canvas && (canvas.width !== size.width || canvas.height !== size.height))) return null;
  return {...size, animated: false};
}

/**
 * The header (its size must be the level's), then the RIFF framing: the file and each chunk
 * inside the bytes present, a lossy frame's first partition inside its chunk.
 * @param {Uint8Array} b the WebP file
 * @returns {{offset: number, message: string} | null}
 */
export function checkWebpLevel(b, width, height) {
  const f = webpFeatures(b);
  if (!f) return {offset: 0, message: 'WebP header does not decode'};
  if (f.animated) return {offset: 0, message: 'animated WebP is not a texture level'};
  if (f.width !== width || f.height !== height)
    return {offset: 0, message: `the WebP is ${f.width}x${f.height}, the level ${width}x${height}`};
  const riffEnd = le32(b, 4) + 8;
  if (riffEnd > b.length) return {offset: 4, message: `the WebP file declares ${riffEnd} bytes, ${b.length} are present`};
  for (let at = 12; at + 8 <= riffEnd;) {
    const size = le32(b, at + 4);
    if (at + 8 + size > riffEnd)
      return {offset: at + 4, message: `a WebP chunk declares ${size} bytes, ${riffEnd - at - 8} are present`};
    if (tag(b, at) === 'VP8 ' && size >= 3) {
      const firstPartition = (b[at + 8] | (b[at + 9] << 8) | (b[at + 10] << 16)) >>> 5;
      if (10 + firstPartition > size)
        return {offset: at + 8, message: `the VP8 frame's first partition (${firstPartition} bytes) runs past its chunk`};
    }
    at += 8 + size + (size & 1);
  }
  return null;
}
