// A small writer of `.dp` version 1 raw files (docs/FORMAT.md), used by the tests; the
// real files come from the C++ core (`diffpoints build`). Source indices are written as
// LEB128 steps.
import { crc32 } from '../format/crc32.js';
import { DP_CHUNK_HEADER_BYTES, DP_HEADER_BYTES, DP_MAX_CHUNK } from '../format/dp_constants.js';

function varintBytes(x) {
  let n = 1;
  while (x >= 128) { x = Math.floor(x / 128); n++; }
  return n;
}

/**
 * @param {object} dps  { count, position, u, v, n (Float32Array 3·count), ku, kv (count),
 *   diffuse, specular (Uint8Array 3·count), optional src (increasing), optional a, b and
 *   sized (Uint8Array: 1 where a, b are written explicitly) }
 * @param {object} meta { eps, delta, source: 'mesh'|'parametric', grid, sampleCount, chunkSize }
 * @returns {Uint8Array}
 */
export function encodeDP(dps, meta = {}) {
  const count = dps.count;
  const eps = meta.eps ?? 0.02;
  const delta = meta.delta ?? 1;
  const chunkSize = meta.chunkSize ?? DP_MAX_CHUNK;
  const src = dps.src ?? Uint32Array.from({ length: count }, (_, i) => i);
  const sampleCount = meta.sampleCount ?? (count ? src[count - 1] + 1 : 0);
  const chunkCount = Math.ceil(count / chunkSize);
  let total = DP_HEADER_BYTES + 4; // + the header checksum (no materials in raw)
  for (let c = 0; c < chunkCount; c++) {
    const lo = c * chunkSize, hi = Math.min(count, lo + chunkSize);
    total += DP_CHUNK_HEADER_BYTES + 1; // + the source coding byte (steps)
    for (let k = lo + 1; k < hi; k++) total += varintBytes(src[k] - src[k - 1]);
    for (let k = lo; k < hi; k++) total += dps.sized && dps.sized[k] ? 71 : 63;
  }
  const out = new Uint8Array(total);
  const dv = new DataView(out.buffer);
  out.set([0x44, 0x50, 0x54, 0x53]);
  dv.setUint16(4, 1, true);
  dv.setUint8(6, 0);
  dv.setUint8(7, meta.source === 'parametric' ? 1 : 0);
  dv.setUint32(8, count, true);
  dv.setUint32(12, sampleCount, true);
  dv.setUint32(16, chunkCount, true);
  dv.setUint16(20, meta.grid ?? 0, true);
  dv.setUint16(22, 0, true);
  const lo3 = [Infinity, Infinity, Infinity], hi3 = [-Infinity, -Infinity, -Infinity];
  for (let k = 0; k < count; k++) {
    for (let i = 0; i < 3; i++) {
      const x = dps.position[3 * k + i];
      if (x < lo3[i]) lo3[i] = x;
      if (x > hi3[i]) hi3[i] = x;
    }
  }
  for (let i = 0; i < 3; i++) {
    dv.setFloat32(24 + 4 * i, count ? lo3[i] : 0, true);
    dv.setFloat32(36 + 4 * i, count ? hi3[i] : 0, true);
  }
  dv.setFloat32(48, eps, true);
  dv.setFloat32(52, delta, true);
  dv.setUint32(56, 0, true);
  dv.setUint32(60, DP_HEADER_BYTES + 4, true);
  dv.setUint32(DP_HEADER_BYTES, crc32(out, 0, DP_HEADER_BYTES), true);
  let p = DP_HEADER_BYTES + 4;
  for (let c = 0; c < chunkCount; c++) {
    const lo = c * chunkSize, hi = Math.min(count, lo + chunkSize);
    const start = p;
    dv.setUint32(p + 4, hi - lo, true);
    dv.setUint32(p + 8, 0xffffffff, true);
    dv.setUint32(p + 12, src[lo], true);
    p += DP_CHUNK_HEADER_BYTES;
    out[p++] = 0; // source coding: LEB128 steps
    for (let k = lo + 1; k < hi; k++) {
      let x = src[k] - src[k - 1];
      while (x >= 128) { out[p++] = (x & 0x7f) | 0x80; x = Math.floor(x / 128); }
      out[p++] = x;
    }
    for (let k = lo; k < hi; k++) {
      for (let i = 0; i < 3; i++) {
        out[p + i] = dps.diffuse ? dps.diffuse[3 * k + i] : 200;
        out[p + 3 + i] = dps.specular ? dps.specular[3 * k + i] : 255;
        dv.setFloat32(p + 6 + 4 * i, dps.position[3 * k + i], true);
        dv.setFloat32(p + 18 + 4 * i, dps.u[3 * k + i], true);
        dv.setFloat32(p + 30 + 4 * i, dps.v[3 * k + i], true);
        dv.setFloat32(p + 42 + 4 * i, dps.n[3 * k + i], true);
      }
      dv.setFloat32(p + 54, dps.ku[k], true);
      dv.setFloat32(p + 58, dps.kv[k], true);
      if (dps.sized && dps.sized[k]) {
        out[p + 62] = 1;
        dv.setFloat32(p + 63, dps.a[k], true);
        dv.setFloat32(p + 67, dps.b[k], true);
        p += 71;
      } else {
        out[p + 62] = 0;
        p += 63;
      }
    }
    dv.setUint32(start, p - start - DP_CHUNK_HEADER_BYTES, true);
    dv.setUint32(start + 16, crc32(out, start + DP_CHUNK_HEADER_BYTES, p, crc32(out, start, start + 16)), true);
  }
  return out;
}

/**
 * Recomputes every checksum of a .dp file in place (tests: corrupt a field, reseal, and
 * check that the structural validation, not only the checksum, refuses it). Walks the
 * chunks by their declared sizes and stops where those run out.
 */
export function resealDP(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const hb = dv.getUint32(60, true);
  if (hb < DP_HEADER_BYTES + 4 || hb > bytes.length) return bytes;
  dv.setUint32(hb - 4, crc32(bytes, 0, hb - 4), true);
  for (let p = hb; p + DP_CHUNK_HEADER_BYTES <= bytes.length;) {
    const end = p + DP_CHUNK_HEADER_BYTES + dv.getUint32(p, true);
    if (end > bytes.length) break;
    dv.setUint32(p + 16, crc32(bytes, p + DP_CHUNK_HEADER_BYTES, end, crc32(bytes, p, p + 16)), true);
    p = end;
  }
  return bytes;
}
