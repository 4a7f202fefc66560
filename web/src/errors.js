// Errors of the format readers, as the C++ readers report them (formats/include/verve/formats/error.h):
// a stable code, the byte offset where the problem was found, a message a person can act on.

/** The stable codes of docs/formats/container.md ("Error codes"). */
export const ErrorCodes = Object.freeze([
  'Truncated',
  'BadMagic',
  'UnsupportedVersion',
  'BadChecksum',
  'BadLayout',
  'TrailingBytes',
  'MissingChunk',
  'DuplicateChunk',
  'BadValue',
  'BadReference',
  'IoError',
]);

export class FormatError extends Error {
  /**
   * @param {string} code one of ErrorCodes
   * @param {number} offset byte offset in the file
   * @param {string} message
   */
  constructor(code, offset, message) {
    super(message);
    this.name = 'FormatError';
    this.code = code;
    this.offset = offset;
  }

  /** `file: error[Code]: byte N: message`, the line vinspect and vpreview print. */
  format(file = '<input>') {
    if (this.code === 'IoError') return `${file}: error[${this.code}]: ${this.message}`;
    return `${file}: error[${this.code}]: byte ${this.offset}: ${this.message}`;
  }
}

/** Throws a FormatError. */
export function fail(code, offset, message) { throw new FormatError(code, offset, message); }
