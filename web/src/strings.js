// The string table of .vmesh (docs/formats/vmesh.md, "Strings"): references tile it exactly, in
// file order, and every string is valid UTF-8 (TextDecoder's fatal mode rejects what
// formats/src/string_table.cpp rejects: bad sequences, overlong forms, surrogates, > U+10FFFF).
import {fail} from './errors.js';

const decoder = new TextDecoder('utf-8', {fatal: true, ignoreBOM: true});

export class StringCursor {
  /** @param {{offset: number, payload: Uint8Array}} chunk the STRS chunk */
  constructor(chunk) {
    this.chunk = chunk;
    this.cursor = 0;
  }

  /** Reads the (offset, length) pair at `at` in `view`; `fieldOffset` locates errors in the file. */
  next(view, at, fieldOffset) {
    const offset = view.getUint32(at, true), length = view.getUint32(at + 4, true);
    if (offset !== this.cursor || offset + length > this.chunk.payload.length)
      fail('BadLayout', fieldOffset, `string reference (${offset}, ${length}) does not continue the string table at ${this.cursor}`);
    let text;
    try {
      text = decoder.decode(this.chunk.payload.subarray(offset, offset + length));
    } catch {
      fail('BadValue', this.chunk.offset + offset, 'string is not valid UTF-8');
    }
    this.cursor += length;
    return text;
  }

  finish() {
    if (this.cursor !== this.chunk.payload.length) fail('BadLayout', this.chunk.offset + this.cursor, 'string table has unreferenced bytes');
  }
}
