// The bytes that all uploads in progress may hold in memory together. An upload takes its
// declared Content-Length before its first byte is read (or, without one, what arrives as
// it arrives) and gives it back when it ends, stored or not; one that does not fit is
// answered 503 with Retry-After, so a crowd of stalled uploads pins at most this much.
export class UploadBudget {
  constructor(bytes) {
    this.bytes = bytes;
    this.used = 0;
  }

  fits(n) {
    return this.used + n <= this.bytes;
  }

  /** Takes `n` bytes if they fit; false (taking nothing) if they do not. */
  take(n) {
    if (!this.fits(n)) return false;
    this.used += n;
    return true;
  }

  give(n) {
    this.used -= n;
  }
}
