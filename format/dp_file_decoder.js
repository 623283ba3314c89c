// Either version of the .dp file as one stream: the first 6 bytes say which decoder reads
// it (DPDecoder for version 1's chunk stream, DPHierarchyDecoder for version 2's nodes).
//
//   const dec = new DPFileDecoder({ totalBytes });
//   const { chunks, nodes } = dec.feed(bytes);  // version 1 gives chunks, version 2 nodes
//   dec.end();  // version 1: throws if truncated; version 2: dec.incomplete says what is missing
import { DPDecoder } from './dp_decoder.js';
import { DPFormatError } from './dp_format_error.js';
import { DPHierarchyDecoder } from './dp_hierarchy_decoder.js';

const VERSION_BYTES = 6; // magic, version

export class DPFileDecoder {
  /** @param {{totalBytes?: number}} [options] */
  constructor(options = {}) {
    this.options = options;
    this.inner = null;
    this._pending = [];
    this._held = 0;
  }

  get header() { return this.inner?.header ?? null; }
  /** The version-2 decoder (nodes, present, nodeDps), or null. */
  get hierarchy() { return this.inner instanceof DPHierarchyDecoder ? this.inner : null; }
  get incomplete() { return this.hierarchy?.incomplete ?? null; }

  /** The chunks (version 1) or nodes (version 2) these bytes completed. */
  feed(bytes) {
    const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
    if (this.inner === null) {
      this._pending.push(u8);
      this._held += u8.length;
      if (this._held < VERSION_BYTES) return { chunks: [], nodes: [] };
      const head = new Uint8Array(this._held);
      let at = 0;
      for (const p of this._pending) { head.set(p, at); at += p.length; }
      this._pending = null;
      const version = head[4] | (head[5] << 8);
      this.inner = version === 2 ? new DPHierarchyDecoder(this.options) : new DPDecoder(this.options);
      return this._feedInner(head);
    }
    return this._feedInner(u8);
  }

  _feedInner(u8) {
    const out = this.inner.feed(u8);
    return this.hierarchy ? { chunks: [], nodes: out } : { chunks: out, nodes: [] };
  }

  end() {
    if (this.inner === null) throw new DPFormatError(`truncated: ${this._held} bytes, the header needs 64`, this._held);
    this.inner.end();
  }

  /** end(), and a version-2 file must also be whole (an upload, not a partial download). */
  endWhole() {
    this.end();
    if (this.incomplete) throw new DPFormatError(`incomplete: ${this.incomplete}`, this.hierarchy.bytesConsumed);
  }
}
