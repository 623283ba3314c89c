// The bytes of a stream that have arrived and not yet been consumed, in one growing
// buffer: a reader looks at the front (view, bytes) and consumes it once it is whole.

export class ByteQueue {
  /** @param {number} [offset] the stream offset of the first byte pushed */
  constructor(offset = 0) {
    this._buf = new Uint8Array(0);
    this._start = 0; // first unconsumed byte in _buf
    this._end = 0; // one past the last valid byte in _buf
    this.consumed = offset; // absolute stream offset of the first unconsumed byte
  }

  get available() {
    return this._end - this._start;
  }

  push(bytes) {
    const n = bytes.length;
    if (n === 0) return;
    const live = this._end - this._start;
    if (this._end + n > this._buf.length) {
      if (live + n <= this._buf.length && this._start > 0) {
        this._buf.copyWithin(0, this._start, this._end);
      } else {
        const grown = new Uint8Array(Math.max(live + n, 2 * this._buf.length, 1 << 16));
        grown.set(this._buf.subarray(this._start, this._end));
        this._buf = grown;
      }
      this._end = live;
      this._start = 0;
    }
    this._buf.set(bytes, this._end);
    this._end += n;
  }

  /** The first `len` unconsumed bytes (len <= available), without copying. */
  bytes(len) {
    return this._buf.subarray(this._start, this._start + len);
  }

  view(len) {
    return new DataView(this._buf.buffer, this._buf.byteOffset + this._start, len);
  }

  take(len) {
    this._start += len;
    this.consumed += len;
  }
}
