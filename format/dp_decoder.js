// Incremental decoder of the .dp file (docs/FORMAT.md). Dependency-free; browsers and node.
//
//   const dec = new DPDecoder({ totalBytes });          // totalBytes optional
//   for (const chunk of dec.feed(bytes)) draw(chunk);   // chunks as they complete
//   dec.end();                                          // throws if the file is incomplete
//
// Every error is a DPFormatError naming the absolute byte offset. The decoder never reads
// outside the bytes it holds: the header is parsed only once all of it is present and its
// checksum holds, a chunk only once all of its declared bytes are present and its checksum
// holds, and every field is bounds-checked against those declarations. What differs by file
// version is the header (dp_versions.js); by encoding, the chunk payload (chunk_codings.js).
import { ByteQueue } from './byte_queue.js';
import { CHUNK_CODINGS } from './chunk_codings.js';
import { crc32 } from './crc32.js';
import { chunkHeader, decodeChunk } from './dp_chunk.js';
import { DP_CHUNK_HEADER_BYTES, DP_HEADER_BYTES } from './dp_constants.js';
import { DPFormatError } from './dp_format_error.js';
import { concatChunks } from './dp_records.js';
import { headerReaderOf } from './dp_versions.js';

export class DPDecoder {
  /**
   * @param {{totalBytes?: number, header?: object, offset?: number}} [options] totalBytes,
   * when known, allows early size checks. With `header`, the bytes fed are chunks only, from
   * file offset `offset` to totalBytes: one node of a version-2 file (dp_hierarchy_decoder.js),
   * its header h with the node's counts and its level's delta.
   */
  constructor(options = {}) {
    this.totalBytes = options.totalBytes;
    this.header = null;
    this._queue = new ByteQueue(options.offset ?? 0);
    this._coding = null;
    this._chunksDone = 0;
    this._dpsDone = 0;
    this._previous = null; // the last chunk's { material, lastSrc }: the source-order rule
    this._failed = null;
    this._ended = false;
    if (options.header) this._useHeader(options.header, (options.offset ?? 0) - options.header.headerBytes);
  }

  get done() {
    return this.header !== null && this._chunksDone === this.header.chunkCount;
  }

  get bytesConsumed() {
    return this._queue.consumed;
  }

  /**
   * Adds bytes; returns the chunks (possibly none) completed by them, in file order.
   * @param {Uint8Array|ArrayBuffer} bytes
   */
  feed(bytes) {
    if (this._failed) throw this._failed;
    if (this._ended) throw new DPFormatError('feed() after end()');
    const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
    try {
      if (this.done && u8.length > 0) {
        throw new DPFormatError('trailing bytes after the last chunk', this._queue.consumed + this._queue.available);
      }
      this._queue.push(u8);
      const out = [];
      if (this.header === null && !this._readHeader()) return out;
      for (let chunk; (chunk = this._readChunk());) out.push(chunk);
      return out;
    } catch (e) {
      this._failed = e;
      throw e;
    }
  }

  // The header once all of it has arrived (false until then).
  _readHeader() {
    const h = takeHeader(this._queue, this.totalBytes);
    if (h === null) return false;
    if (h.version !== 1) {
      throw new DPFormatError(`a version-${h.version} file (a DP hierarchy) is read node by node (DPHierarchyDecoder)`, 4);
    }
    this._useHeader(h, this._queue.consumed - h.headerBytes);
    return true;
  }

  // The chunks to come are h's: counts checked against the bytes there are, when known.
  _useHeader(h, base) {
    const coding = CHUNK_CODINGS[h.encoding];
    if (this.totalBytes !== undefined) {
      const least = base + h.headerBytes + h.chunkCount * (DP_CHUNK_HEADER_BYTES + 1) + h.dpCount * coding.minRecordBytes(h);
      if (least > this.totalBytes) {
        throw new DPFormatError(`the header's counts need at least ${least - base} bytes, the file has ${this.totalBytes - base}`, base + 8);
      }
    }
    this.header = h;
    this._coding = coding;
  }

  // The next chunk once all of it has arrived (null until then, and after the last).
  _readChunk() {
    const q = this._queue, h = this.header;
    if (this.done) {
      if (q.available > 0) throw new DPFormatError('trailing bytes after the last chunk', q.consumed);
      return null;
    }
    if (q.available < DP_CHUNK_HEADER_BYTES) return null;
    const base = q.consumed;
    const context = {
      h, coding: this._coding, index: this._chunksDone, first: this._dpsDone, dpsBefore: this._dpsDone,
      totalBytes: this.totalBytes, previous: this._previous,
    };
    const chunk = chunkHeader(q.view(DP_CHUNK_HEADER_BYTES), base, context);
    const bytes = DP_CHUNK_HEADER_BYTES + chunk.payload;
    if (q.available < bytes) return null;
    const out = decodeChunk(q.bytes(bytes), base, chunk, context);
    q.take(bytes);
    this._previous = { material: chunk.material, lastSrc: out.src[out.count - 1] };
    this._chunksDone++;
    this._dpsDone += chunk.count;
    if (this.done && this._dpsDone !== h.dpCount) {
      throw new DPFormatError(`the chunks hold ${this._dpsDone} DPs, the header says ${h.dpCount}`, q.consumed);
    }
    return out;
  }

  /** Declares the end of the input; throws if the file is truncated. */
  end() {
    if (this._failed) throw this._failed;
    this._ended = true;
    const q = this._queue, at = q.consumed + q.available;
    if (this.header === null) {
      throw new DPFormatError(`truncated: ${at} bytes, the header needs ${DP_HEADER_BYTES}`, at);
    }
    if (!this.done) {
      throw new DPFormatError(`truncated: ${this._chunksDone} of ${this.header.chunkCount} chunks complete`, at);
    }
    if (q.available > 0) throw new DPFormatError('trailing bytes after the last chunk', q.consumed);
  }
}

/**
 * The header from the front of queue q once all of it has arrived (null until then), its
 * checksum checked before its fields are trusted; consumed from q. Any version.
 */
export function takeHeader(q, totalBytes) {
  const base = q.consumed;
  if (q.available < DP_HEADER_BYTES) return null;
  // Enough of the header to know its length; the checksum comes before the rest is trusted.
  const reader = headerReaderOf(q.view(DP_HEADER_BYTES), base);
  const headerBytes = reader.headerBytes(q.view(DP_HEADER_BYTES), base);
  if (totalBytes !== undefined && headerBytes > totalBytes) {
    throw new DPFormatError(`header_bytes ${headerBytes} exceeds the file's ${totalBytes} bytes`, base + 60);
  }
  if (q.available < headerBytes) return null;
  if (crc32(q.bytes(headerBytes), 0, headerBytes - 4) !== q.view(headerBytes).getUint32(headerBytes - 4, true)) {
    throw new DPFormatError('header checksum mismatch (corrupted file)', base + headerBytes - 4);
  }
  const h = reader.parse(q.view(headerBytes), base);
  q.take(headerBytes);
  return h;
}

/** Decodes a whole file at once: { header, dps } with dps as concatChunks gives. */
export function decodeDP(bytes) {
  const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  const dec = new DPDecoder({ totalBytes: u8.length });
  const chunks = dec.feed(u8);
  dec.end();
  return { header: dec.header, dps: concatChunks(chunks) };
}
