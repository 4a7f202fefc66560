// The chunked container shared by .vmesh, .venv and ltc.bin (docs/formats/container.md), the
// checks of formats/src/container.cpp and chunk_rules.cpp in the same order, so that a damaged
// file fails with the same code at the same offset as `vinspect --verify`.
import {fail} from './errors.js';
import {xxh64} from './xxh64.js';

export const HEADER_SIZE = 32;
export const DIRECTORY_ENTRY_SIZE = 32;
export const MAX_CHUNKS = 64;

export const align16 = (n) => Math.ceil(n / 16) * 16;

/** Printable form of a tag, non-printable bytes as \xNN (container.cpp's fourcc_string). */
export function fourccString(bytes) {
  let out = '';
  for (const c of bytes) out += c >= 0x20 && c < 0x7f ? String.fromCharCode(c) : '\\x' + c.toString(16).padStart(2, '0');
  return out;
}

/**
 * @typedef {{type: string, offset: number, size: number, payload: Uint8Array, view: DataView}} Chunk
 * @typedef {{major: number, minor: number, chunks: Chunk[], find: (type: string) => Chunk | undefined}} Container
 */

/**
 * Parses and checks the header, directory, checksums, canonical layout and zero padding.
 * @param {Uint8Array} file
 * @param {string} magic 'VMSH', 'VENV' or 'VLTC'
 * @param {number} supportedMajor
 * @returns {Container}
 */
export function parseContainer(file, magic, supportedMajor) {
  if (file.length < 4) fail('Truncated', file.length, `file is ${file.length} bytes, shorter than the ${magic} magic`);
  for (let i = 0; i < 4; ++i)
    if (file[i] !== magic.charCodeAt(i)) fail('BadMagic', 0, `not a ${magic} file (magic is '${fourccString(file.subarray(0, 4))}')`);
  if (file.length < HEADER_SIZE) fail('Truncated', file.length, `file ends inside the ${HEADER_SIZE}-byte header`);
  const dv = new DataView(file.buffer, file.byteOffset, file.byteLength);
  const major = dv.getUint16(4, true), minor = dv.getUint16(6, true);
  const chunkCount = dv.getUint32(8, true), flags = dv.getUint32(12, true);
  const fileSize = Number(dv.getBigUint64(16, true));
  const storedDirectoryHash = dv.getBigUint64(24, true);
  if (major !== supportedMajor)
    fail('UnsupportedVersion', 4, `format version ${major}.${minor} is not supported (this reader knows major ${supportedMajor})`);
  if (chunkCount > MAX_CHUNKS) fail('BadLayout', 8, `chunk count ${chunkCount} exceeds the limit of ${MAX_CHUNKS}`);
  const tableEnd = HEADER_SIZE + DIRECTORY_ENTRY_SIZE * chunkCount;
  if (file.length < tableEnd) fail('Truncated', file.length, `file ends inside the chunk directory (${chunkCount} entries)`);
  // The directory hash covers header bytes [0, 24) followed by the chunk table.
  const hashed = new Uint8Array(24 + tableEnd - HEADER_SIZE);
  hashed.set(file.subarray(0, 24), 0);
  hashed.set(file.subarray(HEADER_SIZE, tableEnd), 24);
  if (xxh64(hashed) !== storedDirectoryHash) fail('BadChecksum', 24, 'header and chunk directory do not match their checksum');
  if (flags !== 0) fail('BadValue', 12, 'reserved header flags are not zero');
  if (file.length < fileSize) fail('Truncated', file.length, `file is ${file.length} bytes but declares ${fileSize}`);
  if (file.length > fileSize) fail('TrailingBytes', fileSize, `${file.length - fileSize} bytes follow the declared end of the file`);

  const chunks = [];
  let expectedOffset = align16(tableEnd);
  let previousEnd = tableEnd;
  for (let i = 0; i < chunkCount; ++i) {
    const at = HEADER_SIZE + DIRECTORY_ENTRY_SIZE * i;
    const type = fourccString(file.subarray(at, at + 4));
    const chunkFlags = dv.getUint32(at + 4, true);
    const offset = Number(dv.getBigUint64(at + 8, true));
    const size = Number(dv.getBigUint64(at + 16, true));
    const hash = dv.getBigUint64(at + 24, true);
    if (chunkFlags !== 0) fail('BadValue', at + 4, `chunk ${type} has reserved flags set`);
    if (chunks.some((c) => c.type === type)) fail('DuplicateChunk', at, `chunk ${type} appears twice`);
    if (offset !== expectedOffset)
      fail('BadLayout', at + 8, `chunk ${type} is at offset ${offset}, expected ${expectedOffset} (chunks are 16-byte aligned, in order)`);
    if (size > fileSize - offset) fail('Truncated', at + 16, `chunk ${type} (${size} bytes at ${offset}) runs past the end of the file`);
    for (let p = previousEnd; p < offset; ++p)
      if (file[p] !== 0) fail('BadLayout', p, 'padding byte is not zero');
    const payload = file.subarray(offset, offset + size);
    if (xxh64(payload) !== hash) fail('BadChecksum', offset, `chunk ${type} does not match its checksum`);
    previousEnd = offset + size;
    expectedOffset = align16(previousEnd);
    chunks.push({type, offset, size, payload, view: new DataView(file.buffer, file.byteOffset + offset, size)});
  }
  if (expectedOffset !== fileSize) fail('BadLayout', 16, `declared file size ${fileSize} is not the end of the last chunk (${expectedOffset})`);
  for (let p = previousEnd; p < fileSize; ++p)
    if (file[p] !== 0) fail('BadLayout', p, 'padding byte is not zero');
  return {major, minor, chunks, find: (t) => chunks.find((c) => c.type === t)};
}

/**
 * Known chunks in rule order, required ones present; an unknown chunk is an error in a minor this
 * reader knows and skipped in a newer one (chunk_rules.cpp).
 * @param {Container} file
 * @param {{type: string, required: boolean}[]} rules
 * @param {number} knownMinor
 */
export function checkChunkRules(file, rules, knownMinor) {
  let nextRule = 0;
  file.chunks.forEach((chunk, i) => {
    const at = HEADER_SIZE + DIRECTORY_ENTRY_SIZE * i;
    const r = rules.findIndex((rule) => rule.type === chunk.type);
    if (r < 0) {
      if (file.minor > knownMinor) return;
      fail('BadLayout', at, `unknown chunk ${chunk.type} in a version ${file.major}.${file.minor} file`);
    }
    if (r < nextRule) fail('BadLayout', at, `chunk ${chunk.type} is out of order`);
    nextRule = r + 1;
  });
  for (const rule of rules)
    if (rule.required && !file.find(rule.type)) fail('MissingChunk', 8, `required chunk ${rule.type} is missing`);
}

/** A record table: its size must be a whole number of records. */
export function recordCount(chunk, recordSize) {
  if (chunk.size % recordSize !== 0)
    fail('BadLayout', chunk.offset, `chunk ${chunk.type} is ${chunk.size} bytes, not a whole number of ${recordSize}-byte records`);
  return chunk.size / recordSize;
}
