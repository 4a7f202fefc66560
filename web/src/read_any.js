// Picks the reader by the file's magic, as vinspect does (formats/vinspect/inspect.cpp): a file of
// no known magic is Truncated (under 4 bytes) or BadMagic, at byte 0. Tools and tests use it; a
// page that expects one format calls that format's reader, whose errors say what was expected.
import {fail} from './errors.js';
import {readLtc} from './ltc.js';
import {readVenv} from './venv.js';
import {readVmesh} from './vmesh.js';

/**
 * @param {Uint8Array} bytes
 * @param {string} name the file's name, for the message
 * @returns {{kind: 'vmesh'|'venv'|'ltc', model: object}}
 */
export function readAny(bytes, name = '') {
  const magic = bytes.length >= 4 ? String.fromCharCode(...bytes.subarray(0, 4)) : '';
  const kind = magic === 'VMSH' ? 'vmesh' : magic === 'VENV' ? 'venv' : magic === 'VLTC' ? 'ltc' : null;
  if (!kind) fail(bytes.length < 4 ? 'Truncated' : 'BadMagic', 0, `${name || 'the input'} is not a .vmesh, .venv or ltc.bin file`);
  const model = kind === 'vmesh' ? readVmesh(bytes) : kind === 'venv' ? readVenv(bytes) : readLtc(bytes);
  return {kind, model};
}
