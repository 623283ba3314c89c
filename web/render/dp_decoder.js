// Incremental decoder of the `.dp` file, version 1 (docs/FORMAT.md): raw (62-byte records),
// packed (13-byte records, SPEC §6) and compressed (chunks entropy coded, dp_compressed.js)
// encodings. Dependency-free; browsers and node.
//
//   const dec = new DPDecoder({ totalBytes });          // totalBytes optional
//   for (const chunk of dec.feed(bytes)) draw(chunk);   // chunks as they complete
//   dec.end();                                          // throws if the file is incomplete
//
// Every error is a DPFormatError naming the absolute byte offset. The decoder never reads
// outside the bytes it holds: a chunk is decoded only once all of its declared bytes are
// present, and every field is bounds-checked against that declaration.

import { ENCODING_COMPRESSED, compressedMaxPayload, compressedMinPayload, decodeCompressedChunk } from './dp_compressed.js';

export const DP_MAGIC = 'DPTS';
export const DP_HEADER_BYTES = 64; // fixed part; then 6 bytes a material, then a CRC-32
export const DP_CHUNK_HEADER_BYTES = 20; // 16 bytes of fields + CRC-32 of them and the payload
export const DP_MAX_CHUNK = 4096;
export const ENCODING_RAW = 0;
export const ENCODING_PACKED = 1;
export { ENCODING_COMPRESSED };
export const DP_RECORD_BYTES = 63; // raw: 62 bytes + size tag
export const DP_RECORD_BYTES_SIZED = 71; // raw: + two f32 half-extents
export const DP_PACKED_BYTES = 13; // packed record (+ 1 or 2 size bytes on meshes and fitted files)
export const FLAG_SIZED_RECORDS = 1; // header flag: parametric packed records carry size bytes
export const SOURCE_STEPS = 0;
export const SOURCE_BITMASK = 1;
const NO_MATERIAL = 0xffffffff;
// Bounds on decoded values (docs/FORMAT.md "Validation", as wasm/src/dp_file.h): delta is
// at most MAX_EXTENT_SCALE bounding-box diagonals, a half-extent at most MAX_EXTENT_SCALE
// times the larger of delta and the diagonal; frames are orthonormal to FRAME_TOLERANCE.
export const MAX_EXTENT_SCALE = 256;
export const FRAME_TOLERANCE = 1e-3;
const F32_MAX = 3.4028234663852886e38;

const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();

/** CRC-32 (IEEE, as zlib and PNG) of bytes[from, to); `crc` chains a previous value. */
export function crc32(bytes, from = 0, to = bytes.length, crc = 0) {
  let c = (crc ^ 0xffffffff) >>> 0;
  for (let i = from; i < to; i++) c = CRC_TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

export class DPFormatError extends Error {
  constructor(message, offset) {
    super(offset === undefined ? message : `${message} (at byte ${offset})`);
    this.name = 'DPFormatError';
    this.offset = offset;
  }
}

/** s = sqrt(2 eps - eps^2) and the eps/delta rectangle of SPEC §1. */
export function rectangleFromCurvature(ku, kv, eps, delta) {
  const s = Math.sqrt(2 * eps - eps * eps);
  const a = ku === 0 ? delta : Math.min(delta, s / Math.abs(ku));
  const b = kv === 0 ? delta : Math.min(delta, s / Math.abs(kv));
  return [a, b];
}

/** rho = kv / ku in [-1, 1]; 1 where both curvatures vanish (SPEC §1). */
export function rhoOf(ku, kv) {
  if (ku === 0) return kv === 0 ? 1 : Math.sign(kv);
  const r = kv / ku;
  return r > 1 ? 1 : r < -1 ? -1 : r;
}

/** Why the header's values describe no drawable box, or null. */
export function headerValueProblem(h) {
  const diagonal = Math.hypot(h.bboxMax[0] - h.bboxMin[0], h.bboxMax[1] - h.bboxMin[1], h.bboxMax[2] - h.bboxMin[2]);
  if (!(diagonal > 0)) return 'the bounding box has no extent (its maximum equals its minimum)';
  if (!(diagonal <= F32_MAX)) return "the bounding box's diagonal overflows a 32-bit float";
  if (!(h.delta <= MAX_EXTENT_SCALE * diagonal)) return 'delta is more than 256 bounding-box diagonals';
  return null;
}

const unitish = (x, y, z) => Math.abs(Math.hypot(x, y, z) - 1) <= FRAME_TOLERANCE; // false for NaN

/**
 * Why DP k of a decoded chunk `o` breaks the header's bounds (non-finite or outside the
 * box, a frame that is not orthonormal, a half-extent not in (0, bound]), or null.
 * The chunk's arrays are f32: a value past the largest float is Infinity there.
 */
export function dpValueProblem(o, k, h) {
  const slack = 1e-6 * h.diagonal;
  for (let c = 0; c < 3; c++) {
    const x = o.position[3 * k + c];
    if (!(x >= h.bboxMin[c] - slack && x <= h.bboxMax[c] + slack)) return 'position outside the bounding box';
  }
  // indexed, not destructured subarrays: this runs for every DP a decoder reads
  const i = 3 * k;
  const ux = o.u[i], uy = o.u[i + 1], uz = o.u[i + 2], vx = o.v[i], vy = o.v[i + 1], vz = o.v[i + 2];
  const nx = o.n[i], ny = o.n[i + 1], nz = o.n[i + 2];
  const handed = nx * (uy * vz - uz * vy) + ny * (uz * vx - ux * vz) + nz * (ux * vy - uy * vx);
  if (!unitish(ux, uy, uz) || !unitish(vx, vy, vz) || !unitish(nx, ny, nz) ||
      !(Math.abs(ux * vx + uy * vy + uz * vz) <= FRAME_TOLERANCE) || !(handed >= 1 - FRAME_TOLERANCE)) {
    return 'degenerate frame (u, v and n = u x v must be orthonormal)';
  }
  if (!Number.isFinite(o.ku[k]) || !Number.isFinite(o.kv[k])) return 'non-finite curvature';
  const bound = MAX_EXTENT_SCALE * Math.max(h.delta, h.diagonal);
  if (!(o.a[k] > 0 && o.a[k] <= bound && o.b[k] > 0 && o.b[k] <= bound)) {
    return 'rectangle half-extent outside (0, 256 max(delta, diagonal)]';
  }
  return null;
}

// --- packed encoding (wasm/src/dp_codec.cpp; docs/FORMAT.md "Packed record") ---

const unorm8 = (c) => (c / 255) * 2 - 1;

/** Octahedral code → unit vector. */
export function decodeOctahedral(code) {
  const x = unorm8(code & 0xff), y = unorm8(code >> 8);
  let px = x, py = y;
  const pz = 1 - Math.abs(x) - Math.abs(y);
  if (pz < 0) {
    px = (1 - Math.abs(y)) * (x >= 0 ? 1 : -1);
    py = (1 - Math.abs(x)) * (y >= 0 ? 1 : -1);
  }
  const l = Math.hypot(px, py, pz);
  return [px / l, py / l, pz / l];
}

/** v from its angle code about u. */
export function decodeAngleAbout(u, code) {
  const a = [Math.abs(u[0]), Math.abs(u[1]), Math.abs(u[2])];
  const axis = a[0] <= a[1] && a[0] <= a[2] ? [1, 0, 0] : a[1] <= a[2] ? [0, 1, 0] : [0, 0, 1];
  const d = axis[0] * u[0] + axis[1] * u[1] + axis[2] * u[2];
  let r = [axis[0] - d * u[0], axis[1] - d * u[1], axis[2] - d * u[2]];
  const rl = Math.hypot(r[0], r[1], r[2]);
  r = [r[0] / rl, r[1] / rl, r[2] / rl];
  const ur = [u[1] * r[2] - u[2] * r[1], u[2] * r[0] - u[0] * r[2], u[0] * r[1] - u[1] * r[0]];
  const th = (code / 65536) * 2 * Math.PI - Math.PI;
  const c = Math.cos(th), s = Math.sin(th);
  const v = [c * r[0] + s * ur[0], c * r[1] + s * ur[1], c * r[2] + s * ur[2]];
  const vl = Math.hypot(v[0], v[1], v[2]);
  return [v[0] / vl, v[1] / vl, v[2] / vl];
}

export function decodeCurvature(code, diagonal) {
  const m = code & 0x7fff;
  if (m === 0) return 0;
  const k = Math.exp(((m - 1) / 32766) * 32 - 16) / diagonal;
  return code & 0x8000 ? -k : k;
}

export function decodeExtent(code, delta) {
  return delta * 2 ** ((code - 128) / 16);
}

function parseHeader(view, base) {
  const magic = String.fromCharCode(view.getUint8(0), view.getUint8(1), view.getUint8(2), view.getUint8(3));
  if (magic !== DP_MAGIC) throw new DPFormatError(`not a .dp file (bad magic '${magic.replace(/[^\x20-\x7e]/g, '?')}')`, base);
  const version = view.getUint16(4, true);
  if (version !== 1) throw new DPFormatError(`unknown .dp version ${version}`, base + 4);
  const encoding = view.getUint8(6);
  if (encoding !== ENCODING_RAW && encoding !== ENCODING_PACKED && encoding !== ENCODING_COMPRESSED) {
    throw new DPFormatError(`unknown encoding ${encoding}`, base + 6);
  }
  const source = view.getUint8(7);
  if (source > 1) throw new DPFormatError(`unknown source kind ${source}`, base + 7);
  const h = {
    version,
    encoding,
    encodingName: ['raw', 'packed', 'compressed'][encoding],
    source: source === 0 ? 'mesh' : 'parametric',
    dpCount: view.getUint32(8, true),
    sampleCount: view.getUint32(12, true),
    chunkCount: view.getUint32(16, true),
    grid: view.getUint16(20, true),
    flags: view.getUint16(22, true),
    bboxMin: [view.getFloat32(24, true), view.getFloat32(28, true), view.getFloat32(32, true)],
    bboxMax: [view.getFloat32(36, true), view.getFloat32(40, true), view.getFloat32(44, true)],
    eps: view.getFloat32(48, true),
    delta: view.getFloat32(52, true),
    materialCount: view.getUint32(56, true),
    headerBytes: view.getUint32(60, true),
    materials: [],
  };
  for (let i = 0; i < 3; i++) {
    if (!Number.isFinite(h.bboxMin[i]) || !Number.isFinite(h.bboxMax[i])) {
      throw new DPFormatError('non-finite bounding box', base + 24 + 4 * i);
    }
    if (h.bboxMin[i] > h.bboxMax[i]) throw new DPFormatError('inverted bounding box', base + 24 + 4 * i);
  }
  if (!(h.eps > 0 && h.eps <= 1)) throw new DPFormatError(`eps ${h.eps} outside (0, 1]`, base + 48);
  if (!(h.delta > 0 && Number.isFinite(h.delta))) throw new DPFormatError(`delta ${h.delta} is not a positive number`, base + 52);
  if (h.encoding === ENCODING_RAW && h.materialCount !== 0) {
    throw new DPFormatError(`material_count ${h.materialCount} must be 0 in the raw encoding`, base + 56);
  }
  if (h.materialCount > 1 << 24) throw new DPFormatError(`material_count ${h.materialCount} is too large`, base + 56);
  if (h.headerBytes !== DP_HEADER_BYTES + 6 * h.materialCount + 4) {
    throw new DPFormatError(`header_bytes ${h.headerBytes} disagrees with material_count ${h.materialCount}`, base + 60);
  }
  if ((h.flags & ~FLAG_SIZED_RECORDS) !== 0) throw new DPFormatError(`unknown flags 0x${h.flags.toString(16)}`, base + 22);
  if (h.flags !== 0 && (h.encoding === ENCODING_RAW || h.source !== 'parametric')) {
    throw new DPFormatError('the sized-records flag is for packed or compressed parametric files', base + 22);
  }
  // Mesh records always carry size bytes; fitted parametric ones when the flag says so.
  h.sizedRecords = h.source === 'mesh' || (h.flags & FLAG_SIZED_RECORDS) !== 0;
  if (h.source === 'parametric' && h.grid < 2) throw new DPFormatError(`parametric file with grid ${h.grid} < 2`, base + 20);
  if (h.chunkCount > h.dpCount) throw new DPFormatError(`chunk_count ${h.chunkCount} exceeds dp_count ${h.dpCount}`, base + 16);
  if (h.dpCount > h.chunkCount * DP_MAX_CHUNK) {
    throw new DPFormatError(`dp_count ${h.dpCount} cannot fit in ${h.chunkCount} chunks of at most ${DP_MAX_CHUNK}`, base + 8);
  }
  if (h.dpCount > h.sampleCount) throw new DPFormatError(`dp_count ${h.dpCount} exceeds sample_count ${h.sampleCount}`, base + 8);
  const problem = headerValueProblem(h);
  if (problem) throw new DPFormatError(problem, base + 24);
  h.s = Math.sqrt(2 * h.eps - h.eps * h.eps);
  h.diagonal = Math.hypot(h.bboxMax[0] - h.bboxMin[0], h.bboxMax[1] - h.bboxMin[1], h.bboxMax[2] - h.bboxMin[2]);
  return h;
}

export class DPDecoder {
  /** @param {{totalBytes?: number}} [options] totalBytes, when known, allows early size checks. */
  constructor(options = {}) {
    this.totalBytes = options.totalBytes;
    this.header = null;
    this._buf = new Uint8Array(0);
    this._start = 0; // first unconsumed byte in _buf
    this._end = 0; // one past the last valid byte in _buf
    this._consumed = 0; // absolute file offset of _buf[_start]
    this._chunksDone = 0;
    this._dpsDone = 0;
    this._lastSrc = new Map(); // material → last source index
    this._failed = null;
    this._ended = false;
  }

  get done() {
    return this.header !== null && this._chunksDone === this.header.chunkCount;
  }

  get bytesConsumed() {
    return this._consumed;
  }

  _append(bytes) {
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

  _available() {
    return this._end - this._start;
  }

  _view(len) {
    return new DataView(this._buf.buffer, this._buf.byteOffset + this._start, len);
  }

  _take(len) {
    this._start += len;
    this._consumed += len;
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
        throw new DPFormatError('trailing bytes after the last chunk', this._consumed + this._available());
      }
      this._append(u8);
      return this._drain();
    } catch (e) {
      this._failed = e;
      throw e;
    }
  }

  _recordBounds() {
    const h = this.header;
    if (h.encoding === ENCODING_RAW) return [DP_RECORD_BYTES, DP_RECORD_BYTES_SIZED];
    if (h.encoding === ENCODING_COMPRESSED) return [1 / 8, 0]; // a bit a DP; payloads: compressedMaxPayload
    return h.sizedRecords ? [DP_PACKED_BYTES + 1, DP_PACKED_BYTES + 2] : [DP_PACKED_BYTES, DP_PACKED_BYTES];
  }

  _drain() {
    const out = [];
    for (;;) {
      if (this.header === null) {
        if (this._available() < DP_HEADER_BYTES) break;
        // Enough of the header to know its length; the checksum comes before the rest is trusted.
        const hv = this._view(DP_HEADER_BYTES);
        const magic = String.fromCharCode(hv.getUint8(0), hv.getUint8(1), hv.getUint8(2), hv.getUint8(3));
        if (magic !== DP_MAGIC) throw new DPFormatError(`not a .dp file (bad magic '${magic.replace(/[^\x20-\x7e]/g, '?')}')`, this._consumed);
        const version = hv.getUint16(4, true);
        if (version !== 1) throw new DPFormatError(`unknown .dp version ${version}`, this._consumed + 4);
        const materials = hv.getUint32(56, true), headerBytes = hv.getUint32(60, true);
        if (materials > 1 << 20 || headerBytes !== DP_HEADER_BYTES + 6 * materials + 4) {
          throw new DPFormatError(`header_bytes ${headerBytes} disagrees with material_count ${materials}`, this._consumed + 60);
        }
        if (this.totalBytes !== undefined && headerBytes > this.totalBytes) {
          throw new DPFormatError(`header_bytes ${headerBytes} exceeds the file's ${this.totalBytes} bytes`, this._consumed + 60);
        }
        if (this._available() < headerBytes) break;
        const hb = this._buf.subarray(this._start, this._start + headerBytes);
        const want = this._view(headerBytes).getUint32(headerBytes - 4, true);
        if (crc32(hb, 0, headerBytes - 4) !== want) {
          throw new DPFormatError('header checksum mismatch (corrupted file)', this._consumed + headerBytes - 4);
        }
        const h = parseHeader(this._view(DP_HEADER_BYTES), this._consumed);
        this.header = h;
        const [minRec] = this._recordBounds();
        this.header = null;
        if (this.totalBytes !== undefined) {
          const least = h.headerBytes + h.chunkCount * (DP_CHUNK_HEADER_BYTES + 1) + Math.ceil(h.dpCount * minRec);
          if (least > this.totalBytes) {
            throw new DPFormatError(`the header's counts need at least ${least} bytes, the file has ${this.totalBytes}`, 8);
          }
        }
        const mv = this._view(h.headerBytes);
        for (let m = 0; m < h.materialCount; m++) {
          const o = DP_HEADER_BYTES + 6 * m;
          h.materials.push({
            diffuse: [mv.getUint8(o), mv.getUint8(o + 1), mv.getUint8(o + 2)],
            specular: [mv.getUint8(o + 3), mv.getUint8(o + 4), mv.getUint8(o + 5)],
          });
        }
        this._take(h.headerBytes);
        this.header = h;
        continue;
      }
      if (this.done) {
        if (this._available() > 0) throw new DPFormatError('trailing bytes after the last chunk', this._consumed);
        break;
      }
      if (this._available() < DP_CHUNK_HEADER_BYTES) break;
      const h = this.header;
      const ch = this._view(DP_CHUNK_HEADER_BYTES);
      const base = this._consumed;
      const payload = ch.getUint32(0, true);
      const count = ch.getUint32(4, true);
      const material = ch.getUint32(8, true);
      const firstSrc = ch.getUint32(12, true);
      const c = this._chunksDone;
      if (count === 0 || count > DP_MAX_CHUNK) throw new DPFormatError(`chunk ${c} holds ${count} DPs (must be 1..${DP_MAX_CHUNK})`, base + 4);
      if (this._dpsDone + count > h.dpCount) throw new DPFormatError(`chunk ${c} exceeds dp_count ${h.dpCount}`, base + 4);
      const [minRec, maxRec] = this._recordBounds();
      const compressed = h.encoding === ENCODING_COMPRESSED;
      const minPayload = compressed ? compressedMinPayload(count) : 1 + (count > 1 ? 1 + Math.ceil(count / 8) : 0) + count * minRec;
      const maxPayload = compressed
        ? compressedMaxPayload(count)
        : 1 + 5 + Math.max((count - 1) * 5, Math.ceil((h.sampleCount - firstSrc) / 8)) + count * maxRec;
      if (payload < minPayload || payload > maxPayload) {
        throw new DPFormatError(`chunk ${c}: payload_bytes ${payload} impossible for ${count} DPs`, base);
      }
      if (this.totalBytes !== undefined && base + DP_CHUNK_HEADER_BYTES + payload > this.totalBytes) {
        throw new DPFormatError(`chunk ${c} overruns the end of the file`, base);
      }
      if (h.encoding === ENCODING_RAW ? material !== NO_MATERIAL : material >= h.materialCount) {
        throw new DPFormatError(`chunk ${c}: bad material index ${material}`, base + 8);
      }
      if (this._available() < DP_CHUNK_HEADER_BYTES + payload) break;
      const view = this._view(DP_CHUNK_HEADER_BYTES + payload);
      const cb = this._buf;
      const at = this._start;
      const sum = crc32(cb, at + DP_CHUNK_HEADER_BYTES, at + DP_CHUNK_HEADER_BYTES + payload, crc32(cb, at, at + 16));
      if (sum !== ch.getUint32(16, true)) throw new DPFormatError(`chunk ${c} checksum mismatch (corrupted file)`, base + 16);
      out.push(this._decodeChunk(view, base, payload, count, material, firstSrc));
      this._take(DP_CHUNK_HEADER_BYTES + payload);
      this._chunksDone++;
      this._dpsDone += count;
      if (this.done && this._dpsDone !== h.dpCount) {
        throw new DPFormatError(`the chunks hold ${this._dpsDone} DPs, the header says ${h.dpCount}`, this._consumed);
      }
    }
    return out;
  }

  _decodeChunk(view, base, payload, count, material, firstSrc) {
    const h = this.header;
    const end = DP_CHUNK_HEADER_BYTES + payload; // view-relative, exclusive
    const src = new Uint32Array(count);
    let p = DP_CHUNK_HEADER_BYTES;
    const last = this._lastSrc.get(material) ?? -1;
    if (firstSrc <= last) throw new DPFormatError(`source index ${firstSrc} does not increase`, base + 12);
    if (firstSrc >= h.sampleCount) throw new DPFormatError(`source index ${firstSrc} >= sample_count ${h.sampleCount}`, base + 12);
    src[0] = firstSrc;
    if (h.encoding === ENCODING_COMPRESSED) return this._compressedChunk(view, base, payload, count, material, firstSrc, src);
    const varint = (what) => {
      let x = 0, shift = 0;
      const at = p;
      for (;;) {
        if (p >= end) throw new DPFormatError(`chunk ends inside its ${what}`, base + p);
        const byte = view.getUint8(p++);
        x += (byte & 0x7f) * 2 ** shift;
        shift += 7;
        if ((byte & 0x80) === 0) break;
        if (shift >= 35) throw new DPFormatError(`${what}: varint longer than 5 bytes`, base + at);
      }
      if (x > 0xffffffff) throw new DPFormatError(`${what}: varint out of range`, base + at);
      return x;
    };
    if (p >= end) throw new DPFormatError('chunk ends before its source coding byte', base + p);
    const coding = view.getUint8(p++);
    if (coding === SOURCE_STEPS) {
      let cur = firstSrc;
      for (let k = 1; k < count; k++) {
        const at = p;
        const step = varint('source-index steps');
        if (step < 1) throw new DPFormatError('source-index step 0 (indices must increase)', base + at);
        cur += step;
        if (cur >= h.sampleCount) throw new DPFormatError(`source index ${cur} >= sample_count ${h.sampleCount}`, base + at);
        src[k] = cur;
      }
    } else if (coding === SOURCE_BITMASK) {
      const at = p;
      const span = varint('source bitmask span');
      if (span < 1 || firstSrc + span > h.sampleCount) throw new DPFormatError(`source bitmask span ${span} out of range`, base + at);
      const bytes = Math.ceil(span / 8);
      if (p + bytes > end) throw new DPFormatError('chunk ends inside its source bitmask', base + p);
      if ((view.getUint8(p) & 1) === 0) throw new DPFormatError('source bitmask does not start at the first source', base + p);
      let k = 1;
      for (let bit = 1; bit < span; bit++) {
        if (((view.getUint8(p + (bit >> 3)) >> (bit & 7)) & 1) === 0) continue;
        if (k === count) throw new DPFormatError('source bitmask holds more DPs than the chunk', base + p);
        src[k++] = firstSrc + bit;
      }
      if (k !== count) throw new DPFormatError(`source bitmask holds ${k} DPs, the chunk ${count}`, base + p);
      p += bytes;
    } else {
      throw new DPFormatError(`unknown source coding ${coding}`, base + p - 1);
    }
    this._lastSrc.set(material, src[count - 1]);

    const out = this._chunkArrays(count, src, material);
    if (h.encoding === ENCODING_RAW) p = this._rawRecords(view, base, p, end, out);
    else p = this._packedRecords(view, base, p, end, out, h.materials[material]);
    if (p !== end) throw new DPFormatError(`chunk payload_bytes ${payload} disagrees with its contents (${p - DP_CHUNK_HEADER_BYTES} bytes used)`, base);
    return out;
  }

  _chunkArrays(count, src, material) {
    return {
      index: this._chunksDone,
      first: this._dpsDone, // index of the chunk's first DP in the file
      count, src, material: material === NO_MATERIAL ? -1 : material,
      diffuse: new Uint8Array(3 * count), specular: new Uint8Array(3 * count),
      position: new Float32Array(3 * count), u: new Float32Array(3 * count), v: new Float32Array(3 * count),
      n: new Float32Array(3 * count), ku: new Float32Array(count), kv: new Float32Array(count),
      a: new Float32Array(count), b: new Float32Array(count), sized: new Uint8Array(count),
    };
  }

  // A compressed chunk (dp_compressed.js) decodes to the packed record's values and size
  // codes; sizes, colours and checks are then as for packed records.
  _compressedChunk(view, base, payload, count, material, firstSrc, src) {
    const h = this.header;
    const o = this._chunkArrays(count, src, material);
    const w = new Uint8Array(count), hb = new Uint8Array(count);
    const start = view.byteOffset + DP_CHUNK_HEADER_BYTES;
    const bytes = new Uint8Array(view.buffer, start, payload);
    decodeCompressedChunk(bytes, 0, payload, count, firstSrc, h, o, w, hb, (at, message) => {
      throw new DPFormatError(`chunk ${o.index}: ${message}`, base + DP_CHUNK_HEADER_BYTES + at);
    });
    const mat = h.materials[material];
    for (let k = 0; k < count; k++) {
      this._sizeAndColour(o, k, w[k], hb[k], mat);
      this._checkValues(o, k, base + DP_CHUNK_HEADER_BYTES);
    }
    this._lastSrc.set(material, src[count - 1]);
    return o;
  }

  // The packed size bytes (w = 0: the eps/delta rectangle) and the material's colours.
  _sizeAndColour(o, k, w, hb, mat) {
    const h = this.header;
    for (let c = 0; c < 3; c++) {
      o.diffuse[3 * k + c] = mat.diffuse[c];
      o.specular[3 * k + c] = mat.specular[c];
    }
    if (w === 0) {
      const [aa, bb] = rectangleFromCurvature(o.ku[k], o.kv[k], h.eps, h.delta);
      o.a[k] = aa;
      o.b[k] = bb;
    } else {
      o.a[k] = decodeExtent(w, h.delta);
      o.b[k] = decodeExtent(hb, h.delta);
      o.sized[k] = 1;
    }
  }

  _rawRecords(view, base, p, end, o) {
    const h = this.header;
    const f = (off) => {
      const x = view.getFloat32(off, true);
      if (!Number.isFinite(x)) throw new DPFormatError('non-finite number', base + off);
      return x;
    };
    for (let k = 0; k < o.count; k++) {
      const start = p;
      if (p + DP_RECORD_BYTES > end) throw new DPFormatError(`chunk ends inside DP record ${k}`, base + p);
      for (let c = 0; c < 3; c++) {
        o.diffuse[3 * k + c] = view.getUint8(p + c);
        o.specular[3 * k + c] = view.getUint8(p + 3 + c);
        o.position[3 * k + c] = f(p + 6 + 4 * c);
        o.u[3 * k + c] = f(p + 18 + 4 * c);
        o.v[3 * k + c] = f(p + 30 + 4 * c);
        o.n[3 * k + c] = f(p + 42 + 4 * c);
      }
      o.ku[k] = f(p + 54);
      o.kv[k] = f(p + 58);
      const tag = view.getUint8(p + 62);
      if (tag === 0) {
        const [aa, bb] = rectangleFromCurvature(o.ku[k], o.kv[k], h.eps, h.delta);
        o.a[k] = aa;
        o.b[k] = bb;
        p += DP_RECORD_BYTES;
      } else if (tag === 1) {
        if (p + DP_RECORD_BYTES_SIZED > end) throw new DPFormatError(`chunk ends inside DP record ${k}`, base + p);
        o.a[k] = f(p + 63);
        o.b[k] = f(p + 67);
        if (!(o.a[k] > 0) || !(o.b[k] > 0)) throw new DPFormatError('non-positive rectangle size', base + p + 63);
        o.sized[k] = 1;
        p += DP_RECORD_BYTES_SIZED;
      } else {
        throw new DPFormatError(`size tag ${tag} (must be 0 or 1)`, base + p + 62);
      }
      this._checkValues(o, k, base + start);
    }
    return p;
  }

  _packedRecords(view, base, p, end, o, mat) {
    const h = this.header;
    const sized = h.sizedRecords;
    const ext = [0, 1, 2].map((i) => h.bboxMax[i] - h.bboxMin[i]);
    for (let k = 0; k < o.count; k++) {
      const start = p;
      if (p + DP_PACKED_BYTES + (sized ? 1 : 0) > end) throw new DPFormatError(`chunk ends inside DP record ${k}`, base + p);
      for (let c = 0; c < 3; c++) o.position[3 * k + c] = h.bboxMin[c] + (view.getUint16(p + 2 * c, true) / 65535) * ext[c];
      const u = decodeOctahedral(view.getUint16(p + 6, true));
      const v = decodeAngleAbout(u, view.getUint16(p + 8, true));
      const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
      o.u.set(u, 3 * k);
      o.v.set(v, 3 * k);
      o.n.set(n, 3 * k);
      const ku = decodeCurvature(view.getUint16(p + 10, true), h.diagonal);
      const rho = unorm8(view.getUint8(p + 12));
      o.ku[k] = ku;
      o.kv[k] = rho * ku;
      p += DP_PACKED_BYTES;
      const w = sized ? view.getUint8(p++) : 0;
      let hb = 0;
      if (w !== 0) {
        if (p >= end) throw new DPFormatError(`chunk ends inside DP record ${k}`, base + p);
        hb = view.getUint8(p);
        if (hb === 0) throw new DPFormatError('enlarged DP with a zero height byte', base + p);
        p++;
      }
      this._sizeAndColour(o, k, w, hb, mat);
      this._checkValues(o, k, base + start);
    }
    return p;
  }

  _checkValues(o, k, offset) {
    const problem = dpValueProblem(o, k, this.header);
    if (problem) throw new DPFormatError(`chunk ${o.index}, DP ${k}: ${problem}`, offset);
  }

  /** Declares the end of the input; throws if the file is truncated. */
  end() {
    if (this._failed) throw this._failed;
    this._ended = true;
    const at = this._consumed + this._available();
    if (this.header === null) {
      throw new DPFormatError(`truncated: ${at} bytes, the header needs ${DP_HEADER_BYTES}`, at);
    }
    if (!this.done) {
      throw new DPFormatError(`truncated: ${this._chunksDone} of ${this.header.chunkCount} chunks complete`, at);
    }
    if (this._available() > 0) throw new DPFormatError('trailing bytes after the last chunk', this._consumed);
  }
}

const FIELDS3 = ['diffuse', 'specular', 'position', 'u', 'v', 'n'];
const FIELDS1 = ['src', 'ku', 'kv', 'a', 'b', 'sized'];
const TYPES = { diffuse: Uint8Array, specular: Uint8Array, sized: Uint8Array, src: Uint32Array };

/** Joins decoded chunks into one set of arrays of the same layout. */
export function concatChunks(chunks) {
  const count = chunks.reduce((s, c) => s + c.count, 0);
  const out = { count };
  for (const name of [...FIELDS3, ...FIELDS1]) {
    const Ctor = TYPES[name] ?? Float32Array;
    const arr = new Ctor((FIELDS3.includes(name) ? 3 : 1) * count);
    let at = 0;
    for (const c of chunks) {
      arr.set(c[name], at);
      at += c[name].length;
    }
    out[name] = arr;
  }
  return out;
}

/** Decodes a whole file at once: { header, dps } with dps as concatChunks gives. */
export function decodeDP(bytes) {
  const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  const dec = new DPDecoder({ totalBytes: u8.length });
  const chunks = dec.feed(u8);
  dec.end();
  return { header: dec.header, dps: concatChunks(chunks) };
}
