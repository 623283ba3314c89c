// A cursor over one chunk's bytes that never reads past the chunk's declared end, and
// names the absolute file offset of whatever it refuses.
import { DPFormatError } from './dp_format_error.js';

export class PayloadReader {
  /**
   * @param {DataView} view the chunk, from its header on
   * @param {number} base the file offset of view's byte 0
   * @param {number} p where the payload starts in view
   * @param {number} end one past the payload's last byte in view
   */
  constructor(view, base, p, end) {
    this.view = view;
    this.base = base;
    this.p = p;
    this.end = end;
  }

  /** Throws unless n more bytes lie inside the chunk. */
  need(n, what) {
    if (this.p + n > this.end) throw this.error(`chunk ends inside ${what}`);
  }

  u8(what) {
    this.need(1, what);
    return this.view.getUint8(this.p++);
  }

  /** An unsigned LEB128 varint of at most 5 bytes, below 2^32. */
  varint(what) {
    let x = 0, shift = 0;
    const at = this.p;
    for (;;) {
      if (this.p >= this.end) throw this.error(`chunk ends inside its ${what}`);
      const byte = this.view.getUint8(this.p++);
      x += (byte & 0x7f) * 2 ** shift;
      shift += 7;
      if ((byte & 0x80) === 0) break;
      if (shift >= 35) throw this.error(`${what}: varint longer than 5 bytes`, at);
    }
    if (x > 0xffffffff) throw this.error(`${what}: varint out of range`, at);
    return x;
  }

  /** A DPFormatError at view offset `at` (default: the cursor). */
  error(message, at = this.p) {
    return new DPFormatError(message, this.base + at);
  }
}
