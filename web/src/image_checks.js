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

/**
 * The size and animation flag of a WebP file's header, with the checks libwebp's WebPGetFeatures
 * makes on the way (libwebp's ParseHeadersInternal: RIFF size, VP8X, the optional chunks before
 * the image, the VP8 / VP8L frame header), or null where it fails: C++ reports that at the
 * file's first byte. The later framing checks catch what GetFeatures does not read.
 */
function webpFeatures(b) {
  if (b.length < 20 || tag(b, 0) !== 'RIFF' || tag(b, 8) !== 'WEBP') return null;
  const riffSize = le32(b, 4);  // counts from byte 8
  if (riffSize < 12 || riffSize > 0xfffffff6) return null;
  let at = 12, canvas = null;
  if (at + 8 > b.length) return null;
  if (tag(b, at) === 'VP8X') {
    if (le32(b, at + 4) !== 10 || at + 18 > b.length) return null;
    const animated = (b[20] & 0x02) !== 0;
    canvas = {width: 1 + (b[24] | (b[25] << 8) | (b[26] << 16)), height: 1 + (b[27] | (b[28] << 8) | (b[29] << 16))};
    if (canvas.width * canvas.height >= 2 ** 32) return null;
    if (animated) return {...canvas, animated};
    at += 18;
    // Chunks before the image (ALPH, ICCP, ...): each inside the RIFF size and the bytes present.
    for (let total = 22;;) {
      if (at + 8 > b.length) return null;
      const t = tag(b, at);
      if (t === 'VP8 ' || t === 'VP8L') break;
      const disk = 8 + le32(b, at + 4) + (le32(b, at + 4) & 1);
      total += disk;
      if (total > riffSize || b.length - at < disk) return null;
      at += disk;
    }
  }
  const chunk = tag(b, at), size = le32(b, at + 4), p = at + 8;
  if (chunk !== 'VP8 ' && chunk !== 'VP8L') return null;
  if (size > riffSize - 12) return null;
  let width, height;
  if (chunk === 'VP8 ') {
    if (p + 10 > b.length || b[p + 3] !== 0x9d || b[p + 4] !== 0x01 || b[p + 5] !== 0x2a) return null;
    const bits = b[p] | (b[p + 1] << 8) | (b[p + 2] << 16);
    // A key frame, a known profile, shown, its first partition shorter than the chunk.
    if ((bits & 1) || ((bits >> 1) & 7) > 3 || !((bits >> 4) & 1) || (bits >>> 5) >= size) return null;
    width = (b[p + 6] | (b[p + 7] << 8)) & 0x3fff;
    height = (b[p + 8] | (b[p + 9] << 8)) & 0x3fff;
    if (!width || !height) return null;
  } else {
    if (size < 5 || p + 5 > b.length || b[p] !== 0x2f || (b[p + 4] >> 5) !== 0) return null;
    const bits = le32(b, p + 1);
    width = (bits & 0x3fff) + 1;
    height = ((bits >>> 14) & 0x3fff) + 1;
  }
  if (canvas && (canvas.width !== width || canvas.height !== height)) return null;
  return {width, height, animated: false};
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
