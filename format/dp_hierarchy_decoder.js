// Incremental decoder of a version-2 .dp file (docs/FORMAT.md "Version 2"): the header and
// node table, then nodes, each decoded once all of its bytes are there, with every check of
// version 1 (a node's chunks are a version-1 chunk stream against its level's delta).
//
//   const dec = new DPHierarchyDecoder({ totalBytes });  // totalBytes optional
//   for (const node of dec.feed(bytes)) draw(node);     // nodes as they complete, file order
//   dec.end();                                          // dec.incomplete: why nodes are missing
//
// Nodes may also arrive out of order (HTTP Range): dec.addNode(index, bytes).
//
// The header and node table must be whole and valid (a DPFormatError otherwise). A node cut
// short or failing a check stops the sequential stream there: it and every later node stay
// missing, `incomplete` says why, and what came before stays usable, as the C++ reader
// (wasm/src/dp_file_v2.cpp) has it.
import { ByteQueue } from './byte_queue.js';
import { DPDecoder, takeHeader } from './dp_decoder.js';
import { DPFormatError } from './dp_format_error.js';
import { concatChunks } from './dp_records.js';
import { headerValueProblem } from './dp_value_checks.js';

/** Node n's chunks (bytes, at its file offset) decoded against file header h: its records. */
export function decodeNodeBytes(h, n, bytes) {
  const level = h.levels[n.level];
  const nodeHeader = { ...h, version: 1, dpCount: n.dpCount, chunkCount: n.chunkCount, delta: level.delta };
  const problem = headerValueProblem(nodeHeader);
  if (problem) throw new DPFormatError(`level ${n.level}: ${problem}`, n.offset);
  const dec = new DPDecoder({ header: nodeHeader, offset: n.offset, totalBytes: n.offset + n.bytes });
  const chunks = dec.feed(bytes);
  dec.end();
  return concatChunks(chunks);
}

export class DPHierarchyDecoder {
  /** @param {{totalBytes?: number}} [options] */
  constructor(options = {}) {
    this.totalBytes = options.totalBytes;
    this.header = null;
    this.present = [];
    this.nodeDps = []; // decoded records of each present node (null where missing)
    this.incomplete = null; // why the sequential stream stopped before the last node
    this._queue = new ByteQueue();
    this._next = 0; // the next node of the sequential stream
    this._ended = false;
  }

  /** Header, nodes and levels are known: nodes can be fetched and added in any order. */
  get nodes() {
    return this.header?.nodes ?? [];
  }

  get done() {
    return this.header !== null && this._next === this.header.nodes.length;
  }

  get bytesConsumed() {
    return this._queue.consumed;
  }

  /** Adds the next bytes of the file; returns the nodes they completed: { index, node, dps }. */
  feed(bytes) {
    if (this._ended) throw new DPFormatError('feed() after end()');
    const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
    if (this.incomplete !== null) return []; // the stream stopped at a bad node
    const q = this._queue;
    if (this.done && u8.length > 0) throw new DPFormatError('trailing bytes after the last node', q.consumed + q.available);
    q.push(u8);
    if (this.header === null && !this._readHeader()) return [];
    const out = [];
    for (const nodes = this.header.nodes; this._next < nodes.length;) {
      const n = nodes[this._next];
      if (q.available < n.bytes) break;
      const got = this._attempt(n, q.bytes(n.bytes));
      q.take(n.bytes);
      if (got.error) {
        this.incomplete = `${got.error.message} (node ${n.index} at bytes ${n.offset}…${n.offset + n.bytes})`;
        return out;
      }
      this._next++;
      out.push(got);
    }
    if (this.done && q.available > 0) throw new DPFormatError('trailing bytes after the last node', q.consumed);
    return out;
  }

  /**
   * Node `index` from its own bytes (an HTTP Range of its byte range), in any order. Returns
   * { index, node, dps }, or null with `error` set where the bytes are not that node's.
   */
  addNode(index, bytes) {
    const n = this.header.nodes[index];
    if (bytes.length !== n.bytes) {
      return { index, node: n, dps: null, error: new DPFormatError(`node ${index}: ${bytes.length} bytes, its range holds ${n.bytes}`, n.offset) };
    }
    return this._attempt(n, bytes);
  }

  /** Declares the end of the input: nodes not yet whole are missing (`incomplete` says so). */
  end() {
    this._ended = true;
    const q = this._queue, at = q.consumed + q.available;
    if (this.header === null) throw new DPFormatError(`truncated: ${at} bytes, the header is not whole`, at);
    if (this.incomplete === null && !this.done) {
      const nodes = this.header.nodes;
      this.incomplete = `node ${this._next} of ${nodes.length} is cut short at byte ${at} of ${this.header.dataEnd}`;
    }
  }

  _readHeader() {
    const h = takeHeader(this._queue, this.totalBytes);
    if (h === null) return false;
    if (h.version !== 2) throw new DPFormatError(`a version-${h.version} file has no node table (DPDecoder reads it)`, 4);
    if (this.totalBytes !== undefined && this.totalBytes > h.dataEnd) {
      throw new DPFormatError('trailing bytes after the last node', h.dataEnd);
    }
    this.header = h;
    this.present = h.nodes.map(() => false);
    this.nodeDps = h.nodes.map(() => null);
    return true;
  }

  // Node n from its whole bytes: { index, node, dps }, with `error` where they fail a check.
  _attempt(n, bytes) {
    const got = { index: n.index, node: n, dps: this.nodeDps[n.index] };
    if (this.present[n.index]) return got;
    try {
      got.dps = n.dpCount === 0 ? null : decodeNodeBytes(this.header, n, bytes);
    } catch (e) {
      if (!(e instanceof DPFormatError)) throw e;
      got.error = e;
      return got;
    }
    this.present[n.index] = true;
    this.nodeDps[n.index] = got.dps;
    return got;
  }
}
/** Decodes a whole or partial version-2 file at once: the decoder after end(). */
export function decodeHierarchy(bytes) {
  const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  const dec = new DPHierarchyDecoder({ totalBytes: u8.length });
  dec.feed(u8);
  dec.end();
  return dec;
}
