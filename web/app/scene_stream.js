// Feeds a .dp file to the incremental decoder piece by piece, from the network (a
// ReadableStream reader on a fetch) or from bytes in memory (in slices), and hands the
// header and every completed chunk on as they come, so that the viewer can draw while the
// rest is still arriving. Between pieces it yields to the event loop: frames, input and
// progress bars keep going.
import { DPFileDecoder } from '../../format/dp_file_decoder.js';

export const MEMORY_SLICE = 1 << 16;
// A network read can hand over megabytes at once (a fast or local server): it is decoded
// in pieces of at most this, with a frame's chance between them, as if it had trickled in.
export const FEED_SLICE = 1 << 16;

const nextTask = () => new Promise((resolve) => setTimeout(resolve, 0));

export class StreamCancelled extends Error {
  constructor() {
    super('cancelled');
    this.name = 'StreamCancelled';
  }
}

/** A reader of bytes in memory, in slices: { read() → Uint8Array | null, total }. */
export function memoryReader(bytes, slice = MEMORY_SLICE) {
  let at = 0;
  return {
    total: bytes.length,
    async read() {
      if (at >= bytes.length) return null;
      const part = bytes.subarray(at, Math.min(bytes.length, at + slice));
      at += part.length;
      return part;
    },
    cancel() {},
  };
}

/**
 * A reader of a URL's body as it arrives. Throws a readable message when the fetch
 * fails or the server answers with an error.
 */
export async function fetchReader(url, signal) {
  let res;
  try {
    res = await fetch(url, { signal, cache: 'no-cache' });
  } catch (e) {
    if (signal?.aborted) throw new StreamCancelled();
    throw new Error(`could not fetch ${url}: ${e.message || e} (is the server running?)`);
  }
  if (!res.ok) {
    const what = res.status === 404 ? 'no such scene' : res.statusText || 'error';
    throw new Error(`could not fetch ${url}: HTTP ${res.status} (${what})`);
  }
  const length = Number(res.headers.get('content-length'));
  const encoded = res.headers.get('content-encoding');
  // a compressed body's length is not the file's
  const total = Number.isFinite(length) && length > 0 && (!encoded || encoded === 'identity') ? length : undefined;
  if (!res.body) {
    const bytes = new Uint8Array(await res.arrayBuffer());
    return memoryReader(bytes);
  }
  const reader = res.body.getReader();
  return {
    total,
    async read() {
      let r;
      try {
        r = await reader.read();
      } catch (e) {
        if (signal?.aborted) throw new StreamCancelled();
        throw new Error(`the download of ${url} broke off: ${e.message || e}`);
      }
      return r.done ? null : r.value;
    },
    cancel() { reader.cancel().catch(() => {}); },
  };
}

/**
 * Decodes a .dp file from `reader` as it arrives.
 * hooks: onHeader(header, total), onChunks(chunks, progress) (version 1) or onNodes(nodes,
 * progress) (version 2; may return a promise: reading waits for it), onProgress({ bytes,
 * total, dps, dpCount }); isCancelled() stops early.
 * Returns { header, bytes (the whole file, Uint8Array), chunks: number, incomplete } with
 * incomplete, for a version-2 file, why nodes are missing (a truncated or corrupt file opens
 * up to its last valid node), else null.
 */
export async function streamDP(reader, hooks = {}) {
  const dec = new DPFileDecoder({ totalBytes: reader.total });
  const parts = [];
  let received = 0, dps = 0, nChunks = 0, headerSent = false;
  const progress = () => ({ bytes: received, total: reader.total, dps, dpCount: dec.header?.dpCount });
  try {
    for (;;) {
      if (hooks.isCancelled?.()) throw new StreamCancelled();
      const value = await reader.read();
      if (hooks.isCancelled?.()) throw new StreamCancelled();
      if (value === null) break;
      if (value.length === 0) continue;
      for (let at = 0; at < value.length; at += FEED_SLICE) {
        // keep a copy: the reader may reuse its buffers
        const piece = value.slice(at, Math.min(value.length, at + FEED_SLICE));
        parts.push(piece);
        received += piece.length;
        const { chunks, nodes } = dec.feed(piece);
        if (!headerSent && dec.header) {
          headerSent = true;
          await hooks.onHeader?.(dec.header, reader.total);
        }
        if (chunks.length) {
          for (const c of chunks) dps += c.count;
          nChunks += chunks.length;
          await hooks.onChunks?.(chunks, progress());
        }
        if (nodes.length) {
          for (const n of nodes) dps += n.node.dpCount;
          await hooks.onNodes?.(nodes, progress());
        }
        hooks.onProgress?.(progress());
        await nextTask();
        if (hooks.isCancelled?.()) throw new StreamCancelled();
      }
    }
    dec.end();
  } catch (e) {
    reader.cancel?.();
    throw e;
  }
  const bytes = new Uint8Array(received);
  let at = 0;
  for (const p of parts) { bytes.set(p, at); at += p.length; }
  return { header: dec.header, bytes, chunks: nChunks, incomplete: dec.incomplete };
}
