// Decoder of the compressed chunk coding (the .dp encoding 2; docs/FORMAT.md "Compressed
// chunk"), the twin of wasm/src/dp_compressed_chunk.cpp: per chunk, one rANS table a field,
// a rANS stream of value tokens, then the tokens' low bits. Each DP is predicted from the one
// before it: positions on the 16-bit grid, the frame as a quaternion step, curvature, rho and
// size codes as differences. Frames are computed with the C++ decoder's operations in its
// order, so both decoders agree to the bit.

const MODEL = 0;
const TOKENS = 72;
const CONTEXTS = 11;
const [STEP, POS, POS_N, ROT, CURV, RHO, WIDTH, HEIGHT] = [0, 1, 3, 4, 7, 8, 9, 10];
const SCALE_BITS = 12;
const TOTAL = 1 << SCALE_BITS;
const LOW = 1 << 23;
const ROT_STEP = 0.0070;
const ROT_MAX = 1 << 23;
const CURV_CODES = 16384;
const LOG_RANGE = 16;

// Per context: the symbol of every slot, and each symbol's frequency and cumulative start.
const slotSymbol = new Uint8Array(CONTEXTS * TOTAL);
const freqOf = new Uint16Array(CONTEXTS * TOKENS), startOf = new Uint16Array(CONTEXTS * TOKENS);
// |ku| · diagonal of every magnitude code, computed once (outputs only: no prediction uses it)
let curvatureTable = null;

/** The fewest bytes a compressed payload of `count` DPs can take (a bit a DP, the writer pads). */
export function compressedMinPayload(count) {
  return Math.max(Math.ceil(count / 8), 1 + CONTEXTS + 1 + 4);
}

/** The most: a field's token and low bits take at most 43 bits, plus the tables. */
export function compressedMaxPayload(count) {
  return 1 + CONTEXTS * (1 + 2 * TOKENS) + 5 + 4 + Math.ceil((count * CONTEXTS * 43) / 8);
}

/**
 * Decodes the payload bytes[start, end) of a compressed chunk of `count` DPs into `o` (the
 * chunk arrays of dp_decoder.js: src, position, u, v, n, ku, kv) and the size codes w, h
 * (Uint8Array, w = 0: the eps/delta rectangle). `fail(offset in the payload, message)` must
 * throw. h: { bboxMin, bboxMax, diagonal, sampleCount, sizedRecords }.
 */
export function decodeCompressedChunk(bytes, start, end, count, firstSrc, h, o, w, hcode, fail) {
  const size = end - start;
  if (size < Math.ceil(count / 8)) fail(0, 'compressed chunk shorter than a bit a DP');
  let p = start;
  const u8 = () => {
    if (p >= end) fail(p - start, 'compressed chunk ends inside its tables');
    return bytes[p++];
  };
  const varint = () => {
    let v = 0;
    for (let shift = 0; shift < 35; shift += 7) {
      const c = u8();
      if (shift === 28 && c > 0x0f) break;
      v += (c & 0x7f) * 2 ** shift;
      if ((c & 0x80) === 0) return v;
    }
    return fail(p - start, 'malformed varint in a compressed chunk');
  };
  if (u8() !== MODEL) fail(0, 'unknown compressed chunk model');
  const used = new Uint8Array(CONTEXTS);
  for (let c = 0; c < CONTEXTS; c++) {
    const at = p - start;
    const n = u8();
    if (n > TOKENS) fail(at, 'compressed chunk table of more than 72 symbols');
    let sum = 0;
    for (let s = 0; s < n; s++) {
      const f = varint();
      if (f > TOTAL) fail(at, 'compressed chunk table does not sum to 4096');
      if (sum + f <= TOTAL) slotSymbol.fill(s, c * TOTAL + sum, c * TOTAL + sum + f);
      freqOf[c * TOKENS + s] = f;
      startOf[c * TOKENS + s] = sum;
      sum += f;
    }
    if (n > 0 && sum !== TOTAL) fail(at, 'compressed chunk table does not sum to 4096');
    used[c] = n;
  }
  const streamAt = p - start;
  const streamBytes = varint();
  if (streamBytes > end - p) fail(streamAt, 'compressed chunk stream overruns the chunk');
  let rp = p;
  const rEnd = p + streamBytes;
  let over = false;
  const next = () => (rp < rEnd ? bytes[rp++] : ((over = true), 0));
  let x = next() * 2 ** 24 + next() * 2 ** 16 + next() * 2 ** 8 + next();
  if (x < LOW || x >= 2 ** 31) { over = true; x = LOW; }
  let bp = rEnd, bitbuf = 0, bitcnt = 0, bitsOver = false;
  const bits = (n) => { // n ≤ 23: bitbuf stays below 2^31
    while (bitcnt < n) {
      bitbuf |= (bp < end ? bytes[bp] : ((bitsOver = true), 0)) << bitcnt;
      bp++;
      bitcnt += 8;
    }
    const v = bitbuf & ((1 << n) - 1);
    bitbuf >>>= n;
    bitcnt -= n;
    return v;
  };
  const value = (c) => {
    if (used[c] === 0) fail(streamAt, 'compressed chunk codes a field its tables leave out');
    const slot = x & (TOTAL - 1);
    const t = slotSymbol[c * TOTAL + slot];
    x = freqOf[c * TOKENS + t] * (x >>> SCALE_BITS) + slot - startOf[c * TOKENS + t];
    while (x < LOW) x = (x << 8) | next();
    if (t < 16) return t;
    const b = 4 + ((t - 16) >> 1), m = 2 | ((t - 16) & 1);
    if (b - 1 <= 23) return m * (1 << (b - 1)) + bits(b - 1);
    const low = bits(16);
    return (m * 2 ** (b - 17) + bits(b - 17)) * 65536 + low;
  };
  const unzig = (z) => (z % 2 === 1 ? -(z + 1) / 2 : z / 2);

  // typed arrays: plain arrays of doubles would box every value they hold
  if (curvatureTable === null) {
    curvatureTable = new Float64Array(CURV_CODES + 1);
    for (let m = 1; m <= CURV_CODES; m++) curvatureTable[m] = Math.exp(((m - 1) / (CURV_CODES - 1)) * 2 * LOG_RANGE - LOG_RANGE);
  }
  const lo = Float64Array.from(h.bboxMin);
  const ext = Float64Array.of(h.bboxMax[0] - lo[0], h.bboxMax[1] - lo[1], h.bboxMax[2] - lo[2]);
  const q = Int32Array.of(32768, 32768, 32768), dq = new Float64Array(3), g = new Float64Array(3);
  let fw = 1, fx = 0, fy = 0, fz = 0; // the frame's quaternion
  let curv = 0, negative = false, rho = 255, pw = 0, ph = 128, src = firstSrc;
  for (let k = 0; k < count; k++) {
    if (k > 0) {
      src += value(STEP) + 1;
      if (src >= h.sampleCount) fail(streamAt, 'bad source index');
    }
    o.src[k] = src;
    // the two axes across the previous frame's normal, then the one along it, predicted to
    // keep the step in that frame's tangent plane (grid units; the C++ order of operations)
    g[0] = 2 * (fx * fz + fw * fy) * ext[0];
    g[1] = 2 * (fy * fz - fw * fx) * ext[1];
    g[2] = (1 - 2 * (fx * fx + fy * fy)) * ext[2];
    let axis = 0;
    for (let c = 1; c < 3; c++) if (Math.abs(g[c]) > Math.abs(g[axis])) axis = c;
    for (let c = 0, t = 0; c < 3; c++) if (c !== axis) dq[c] = unzig(value(POS + t++));
    let along = 0;
    if (g[axis] !== 0) {
      let sum = 0;
      for (let c = 0; c < 3; c++) if (c !== axis) sum += g[c] * dq[c];
      along = Math.min(65535, Math.max(-65535, Math.floor(-sum / g[axis] + 0.5)));
    }
    dq[axis] = unzig(value(POS_N)) + along;
    for (let c = 0; c < 3; c++) {
      const v = q[c] + dq[c];
      if (v < 0 || v > 65535) fail(streamAt, 'compressed position off the 16-bit grid');
      q[c] = v;
      o.position[3 * k + c] = lo[c] + (v / 65535) * ext[c];
    }
    const ri = unzig(value(ROT)), rj = unzig(value(ROT + 1)), rk = unzig(value(ROT + 2));
    if (Math.abs(ri) > ROT_MAX || Math.abs(rj) > ROT_MAX || Math.abs(rk) > ROT_MAX) {
      fail(streamAt, 'compressed frame step out of range');
    }
    // frame ⊗ (1, s·i, s·j, s·k), normalised: the C++ decoder's operations in its order
    const dx = ri * ROT_STEP, dy = rj * ROT_STEP, dz = rk * ROT_STEP;
    const nw = fw * 1 - fx * dx - fy * dy - fz * dz;
    const nx = fw * dx + fx * 1 + fy * dz - fz * dy;
    const ny = fw * dy - fx * dz + fy * 1 + fz * dx;
    const nz = fw * dz + fx * dy - fy * dx + fz * 1;
    const inv = 1 / Math.sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
    fw = nw * inv; fx = nx * inv; fy = ny * inv; fz = nz * inv;
    const i3 = 3 * k;
    o.u[i3] = 1 - 2 * (fy * fy + fz * fz); o.u[i3 + 1] = 2 * (fx * fy + fw * fz); o.u[i3 + 2] = 2 * (fx * fz - fw * fy);
    o.v[i3] = 2 * (fx * fy - fw * fz); o.v[i3 + 1] = 1 - 2 * (fx * fx + fz * fz); o.v[i3 + 2] = 2 * (fy * fz + fw * fx);
    o.n[i3] = 2 * (fx * fz + fw * fy); o.n[i3 + 1] = 2 * (fy * fz - fw * fx); o.n[i3 + 2] = 1 - 2 * (fx * fx + fy * fy);
    const cv = value(CURV);
    const m = curv + unzig(Math.floor(cv / 2));
    if (m < 0 || m > CURV_CODES) fail(streamAt, 'compressed curvature code out of range');
    if (m === 0 && cv % 2 === 1) fail(streamAt, 'compressed curvature: a sign on a flat DP');
    curv = m;
    negative = negative !== (cv % 2 === 1);
    const r = rho + unzig(value(RHO));
    if (r < 0 || r > 255) fail(streamAt, 'compressed rho code out of range');
    rho = r;
    const mag = curvatureTable[m] / h.diagonal;
    const ku = negative ? -mag : mag;
    o.ku[k] = ku;
    o.kv[k] = ((rho / 255) * 2 - 1) * ku;
    if (!h.sizedRecords) continue;
    const wc = pw + unzig(value(WIDTH));
    if (wc < 0 || wc > 255) fail(streamAt, 'compressed width code out of range');
    pw = wc;
    w[k] = wc;
    if (wc === 0) continue;
    const hc = ph + unzig(value(HEIGHT));
    if (hc < 1 || hc > 255) fail(streamAt, 'compressed height code out of range');
    ph = hc;
    hcode[k] = hc;
  }
  let zeros = bitbuf === 0;
  for (let i = bp; i < end && zeros; i++) zeros = bytes[i] === 0;
  if (over || rp !== rEnd || x !== LOW || bitsOver || !zeros) {
    fail(streamAt, 'compressed chunk stream disagrees with its DP count');
  }
}
