// Decoder of the compressed chunk coding (the .dp encoding 2; docs/FORMAT.md "Compressed
// chunk"), the twin of wasm/src/dp_compressed_chunk.cpp: per chunk, one rANS table a field,
// a rANS stream of value tokens, then the tokens' low bits. Each DP is predicted from a
// reference, one of the last 128 DPs: positions on the 16-bit grid against the reference's
// osculating paraboloid, the frame as a quaternion step against the turn its curvatures
// predict, curvature, rho and size codes as differences. Every value a prediction uses is
// computed with the C++ decoder's operations in its order, so both decoders agree to the bit.

const MODEL = 1;
// the payload's second byte (dp_compressed_chunk.cpp Mode): bit 0, each DP predicted from
// the previous one (no reference symbols); bit 1, to first order (no curvature predictions)
const [PREVIOUS, FIRST_ORDER, MODES] = [1, 2, 4];
const TOKENS = 72;
const UNUSED = 127; // the symbol of every slot of a table the chunk leaves out
const CONTEXTS = 12;
const [STEP, REF, POS, POS_N, ROT, CURV, RHO, WIDTH, HEIGHT] = [0, 1, 2, 4, 5, 8, 9, 10, 11];
const WINDOW = 128; // a power of two: the ring of reference states
const SCALE_BITS = 12;
const TOTAL = 1 << SCALE_BITS;
const LOW = 1 << 23;
const ROT_STEP = 0.0070;
const ROT_MAX = 1 << 23;
const CURV_CODES = 16384;
const LOG_RANGE = 16;

// Per context: the symbol of every slot (bytes, to stay in cache), and per symbol (128 a
// context) its frequency (bits 12…24, up to 4096) and cumulative start (bits 0…11).
const slotSymbol = new Uint8Array(CONTEXTS * TOTAL);
const symbolRange = new Uint32Array(CONTEXTS * 128);
// UNUSED's range is the whole table, so the state stays in [2^23, 2^31) until wide()
// refuses the symbol (a zero frequency would zero the state: renormalising would not end)
for (let c = 0; c < CONTEXTS; c++) symbolRange[c * 128 + UNUSED] = TOTAL << 12;
// |ku| · diagonal of every magnitude code, computed once
let curvatureTable = null;

// e^y for |y| ≤ 16 with + and × only, as the C++ coder computes it (predictions use it)
function expExactlyRepeatable(y) {
  const t = y / 1048576;
  let e = 1 + t * (1 + t * (0.5 + t * (1 / 6 + t * (1 / 24))));
  for (let k = 0; k < 20; k++) e *= e;
  return e;
}

// round half up, clamped to ±limit, 0 for NaN (dp_compressed_chunk.cpp round_clamped)
const roundClamped = (v, limit) => (v === v ? Math.min(limit, Math.max(-limit, Math.floor(v + 0.5))) : 0);

// The ring of reference states, a typed array a field (no per-DP objects).
const ringQ = new Int32Array(3 * WINDOW), ringF = new Float64Array(4 * WINDOW), ringK = new Float64Array(2 * WINDOW);
const ringC = new Int32Array(5 * WINDOW); // curv, negative, rho, w, h
const coderState = new Uint32Array(2); // the rANS state x, the low bits' buffer
const FIELDS = 8; // tables POS … RHO, coded in every DP
const fields = new Uint32Array(FIELDS);

/** The fewest bytes a compressed payload of `count` DPs can take (a bit a DP, the writer pads). */
export function compressedMinPayload(count) {
  return Math.max(Math.ceil(count / 8), 2 + CONTEXTS + 1 + 4);
}

/** The most: a field's token and low bits take at most 43 bits, plus the tables. */
export function compressedMaxPayload(count) {
  return 2 + CONTEXTS * (1 + 2 * TOKENS) + 5 + 4 + Math.ceil((count * CONTEXTS * 43) / 8);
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
  const mode = u8();
  if (mode >= MODES) fail(1, 'unknown compressed chunk mode');
  for (let c = 0; c < CONTEXTS; c++) {
    const at = p - start;
    const n = u8();
    if (n > TOKENS) fail(at, 'compressed chunk table of more than 72 symbols');
    let sum = 0;
    for (let s = 0; s < n; s++) {
      const f = varint();
      if (f > TOTAL) fail(at, 'compressed chunk table does not sum to 4096');
      if (sum + f <= TOTAL) slotSymbol.fill(s, c * TOTAL + sum, c * TOTAL + sum + f);
      symbolRange[c * 128 + s] = (f << 12) | (sum & 0xfff);
      sum += f;
    }
    if (n > 0 && sum !== TOTAL) fail(at, 'compressed chunk table does not sum to 4096');
    // a table left out decodes to a symbol past the tokens, which value() refuses
    if (n === 0) slotSymbol.fill(UNUSED, c * TOTAL, (c + 1) * TOTAL);
  }
  const streamAt = p - start;
  const streamBytes = varint();
  if (streamBytes > end - p) fail(streamAt, 'compressed chunk stream overruns the chunk');
  let rp = p;
  const rEnd = p + streamBytes;
  let over = false;
  const next = () => (rp < rEnd ? bytes[rp++] : ((over = true), 0));
  // The rANS state and the bit buffer reach 2^31: held in a typed array, not in variables the
  // closures share (V8 would box every such value as a heap number, a garbage a symbol).
  const st = coderState;
  st[0] = next() * 2 ** 24 + next() * 2 ** 16 + next() * 2 ** 8 + next();
  if (st[0] < LOW || st[0] >= 2 ** 31) { over = true; st[0] = LOW; }
  st[1] = 0;
  let bp = rEnd, bitcnt = 0, bitsOver = false;
  const bits = (n) => { // n ≤ 23: the buffer stays below 2^31
    while (bitcnt < n) {
      st[1] |= (bp < end ? bytes[bp] : ((bitsOver = true), 0)) << bitcnt;
      bp++;
      bitcnt += 8;
    }
    const buf = st[1];
    st[1] = buf >>> n;
    bitcnt -= n;
    return buf & ((1 << n) - 1);
  };
  // Reads past the stream's end read zeros and leave rp beyond rEnd (checked at the end).
  const value = (c) => {
    let x = st[0];
    const slot = x & (TOTAL - 1), t = slotSymbol[c * TOTAL + slot], range = symbolRange[c * 128 + t];
    x = (range >>> 12) * (x >>> SCALE_BITS) + slot - (range & 0xfff);
    while (x < LOW) {
      x = (x << 8) | (rp < rEnd ? bytes[rp] : 0);
      rp++;
    }
    st[0] = x;
    return t < 16 ? t : wide(t);
  };
  const wide = (t) => { // a token with low bits, or a table the chunk left out
    if (t >= TOKENS) fail(streamAt, 'compressed chunk codes a field its tables leave out');
    const b = 4 + ((t - 16) >> 1), m = 2 | ((t - 16) & 1);
    if (b - 1 <= 23) return m * (1 << (b - 1)) + bits(b - 1);
    const low = bits(16);
    return (m * 2 ** (b - 17) + bits(b - 17)) * 65536 + low;
  };
  const unzig = (z) => (z >>> 1) ^ -(z & 1); // an int32 for every z < 2^32

  if (curvatureTable === null) {
    curvatureTable = new Float64Array(CURV_CODES + 1);
    for (let m = 1; m <= CURV_CODES; m++) curvatureTable[m] = expExactlyRepeatable(((m - 1) / (CURV_CODES - 1)) * 2 * LOG_RANGE - LOG_RANGE);
  }
  const lo0 = h.bboxMin[0], lo1 = h.bboxMin[1], lo2 = h.bboxMin[2];
  const e0 = h.bboxMax[0] - lo0, e1 = h.bboxMax[1] - lo1, e2 = h.bboxMax[2] - lo2;
  const diagonal = Math.sqrt(e0 * e0 + e1 * e1 + e2 * e2); // the C++ order (not Math.hypot)
  const TURN = 2 * ROT_STEP, second = (mode & FIRST_ORDER) === 0;
  const oSrc = o.src, oPos = o.position, oU = o.u, oV = o.v, oN = o.n, oKu = o.ku, oKv = o.kv, sized = h.sizedRecords;
  let src = firstSrc, at = 0, filled = 0;
  for (let k = 0; k < count; k++) {
    if (k > 0) {
      src += value(STEP) + 1;
      if (src >= h.sampleCount) fail(streamAt, 'bad source index');
    }
    oSrc[k] = src;
    // the reference: the chunk-start state, or one of the last WINDOW DPs
    let q0 = 32768, q1 = 32768, q2 = 32768, fw = 1, fx = 0, fy = 0, fz = 0, rku = 0, rkv = 0;
    let curv = 0, negative = 0, rho = 255, pw = 0, ph = 128;
    if (filled > 0) {
      const back = mode & PREVIOUS ? 0 : value(REF);
      if (back >= filled) fail(streamAt, 'compressed reference before the chunk\'s first DP');
      const r = (at - 1 - back + 2 * WINDOW) & (WINDOW - 1);
      q0 = ringQ[3 * r]; q1 = ringQ[3 * r + 1]; q2 = ringQ[3 * r + 2];
      fw = ringF[4 * r]; fx = ringF[4 * r + 1]; fy = ringF[4 * r + 2]; fz = ringF[4 * r + 3];
      rku = ringK[2 * r]; rkv = ringK[2 * r + 1];
      curv = ringC[5 * r]; negative = ringC[5 * r + 1]; rho = ringC[5 * r + 2]; pw = ringC[5 * r + 3]; ph = ringC[5 * r + 4];
    }
    // the reference's axes (dp_compressed_chunk.cpp axes_of)
    const u0 = 1 - 2 * (fy * fy + fz * fz), u1 = 2 * (fx * fy + fw * fz), u2 = 2 * (fx * fz - fw * fy);
    const v0 = 2 * (fx * fy - fw * fz), v1 = 1 - 2 * (fx * fx + fz * fz), v2 = 2 * (fy * fz + fw * fx);
    const g0 = 2 * (fx * fz + fw * fy) * e0, g1 = 2 * (fy * fz - fw * fx) * e1, g2 = (1 - 2 * (fx * fx + fy * fy)) * e2;
    // the two axes across the reference's normal, then the one along it, predicted to put
    // the step on the reference's paraboloid (normal_axis, along_normal)
    const axis = Math.abs(g1) > Math.abs(g0) ? (Math.abs(g2) > Math.abs(g1) ? 2 : 1) : Math.abs(g2) > Math.abs(g0) ? 2 : 0;
    // fields 2…9 follow in every DP: read in one loop (one call site V8 inlines), then used
    for (let c = 0; c < FIELDS; c++) fields[c] = value(POS + c);
    const ta = unzig(fields[0]), tb = unzig(fields[1]);
    let d0 = axis === 0 ? 0 : ta, d1 = axis === 0 ? ta : axis === 1 ? 0 : tb, d2 = axis === 2 ? 0 : tb;
    const ga = axis === 0 ? g0 : axis === 1 ? g1 : g2;
    let along = 0;
    if (ga !== 0) {
      let sum = 0, s0 = d0, s1 = d1, s2 = d2;
      if (axis !== 0) sum += g0 * d0;
      if (axis !== 1) sum += g1 * d1;
      if (axis !== 2) sum += g2 * d2;
      if (axis === 0) s0 = -sum / ga; else if (axis === 1) s1 = -sum / ga; else s2 = -sum / ga;
      let height = 0;
      if (second) {
        const t0 = (s0 * e0) / 65535, t1 = (s1 * e1) / 65535, t2 = (s2 * e2) / 65535;
        const a = 0 + t0 * u0 + t1 * u1 + t2 * u2, b = 0 + t0 * v0 + t1 * v1 + t2 * v2;
        height = 0.5 * (rku * a * a + rkv * b * b);
      }
      along = roundClamped((65535 * height - sum) / ga, 65535);
    }
    const dn = unzig(fields[POS_N - POS]) + along;
    if (axis === 0) d0 = dn; else if (axis === 1) d1 = dn; else d2 = dn;
    q0 += d0; q1 += d1; q2 += d2;
    if (q0 < 0 || q0 > 65535 || q1 < 0 || q1 > 65535 || q2 < 0 || q2 > 65535) {
      fail(streamAt, 'compressed position off the 16-bit grid');
    }
    const i3 = 3 * k;
    oPos[i3] = lo0 + (q0 / 65535) * e0;
    oPos[i3 + 1] = lo1 + (q1 / 65535) * e1;
    oPos[i3 + 2] = lo2 + (q2 / 65535) * e2;
    // the turn the reference's curvatures predict for the step (predicted_turn), then the
    // coded step from it
    let pi = 0, pj = 0;
    if (second) {
      const t0 = (d0 * e0) / 65535, t1 = (d1 * e1) / 65535, t2 = (d2 * e2) / 65535;
      const a = 0 + t0 * u0 + t1 * u1 + t2 * u2, b = 0 + t0 * v0 + t1 * v1 + t2 * v2;
      pi = roundClamped((rkv * b) / TURN, ROT_MAX);
      pj = roundClamped(-(rku * a) / TURN, ROT_MAX);
    }
    const ri = pi + unzig(fields[ROT - POS]);
    const rj = pj + unzig(fields[ROT + 1 - POS]);
    const rk = unzig(fields[ROT + 2 - POS]);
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
    oU[i3] = 1 - 2 * (fy * fy + fz * fz); oU[i3 + 1] = 2 * (fx * fy + fw * fz); oU[i3 + 2] = 2 * (fx * fz - fw * fy);
    oV[i3] = 2 * (fx * fy - fw * fz); oV[i3 + 1] = 1 - 2 * (fx * fx + fz * fz); oV[i3 + 2] = 2 * (fy * fz + fw * fx);
    oN[i3] = 2 * (fx * fz + fw * fy); oN[i3 + 1] = 2 * (fy * fz - fw * fx); oN[i3 + 2] = 1 - 2 * (fx * fx + fy * fy);
    const cv = fields[CURV - POS];
    const m = curv + unzig(cv >>> 1);
    if (m < 0 || m > CURV_CODES) fail(streamAt, 'compressed curvature code out of range');
    if (m === 0 && (cv & 1) === 1) fail(streamAt, 'compressed curvature: a sign on a flat DP');
    curv = m;
    negative ^= cv & 1;
    const r = rho + unzig(fields[RHO - POS]);
    if (r < 0 || r > 255) fail(streamAt, 'compressed rho code out of range');
    rho = r;
    const mag = m === 0 ? 0 : curvatureTable[m] / diagonal;
    const ku = m === 0 ? 0 : negative ? -mag : mag, kv = ((rho / 255) * 2 - 1) * ku; // +0 when flat, as C++
    oKu[k] = ku;
    oKv[k] = kv;
    if (sized) {
      const wc = pw + unzig(value(WIDTH));
      if (wc < 0 || wc > 255) fail(streamAt, 'compressed width code out of range');
      pw = wc;
      w[k] = wc;
      if (wc !== 0) {
        const hc = ph + unzig(value(HEIGHT));
        if (hc < 1 || hc > 255) fail(streamAt, 'compressed height code out of range');
        ph = hc;
        hcode[k] = hc;
      }
    }
    ringQ[3 * at] = q0; ringQ[3 * at + 1] = q1; ringQ[3 * at + 2] = q2;
    ringF[4 * at] = fw; ringF[4 * at + 1] = fx; ringF[4 * at + 2] = fy; ringF[4 * at + 3] = fz;
    ringK[2 * at] = ku; ringK[2 * at + 1] = kv;
    ringC[5 * at] = curv; ringC[5 * at + 1] = negative; ringC[5 * at + 2] = rho; ringC[5 * at + 3] = pw; ringC[5 * at + 4] = ph;
    at = (at + 1) & (WINDOW - 1);
    if (filled < WINDOW) filled++;
  }
  let zeros = st[1] === 0;
  for (let i = bp; i < end && zeros; i++) zeros = bytes[i] === 0;
  if (over || rp !== rEnd || st[0] !== LOW || bitsOver || !zeros) {
    fail(streamAt, 'compressed chunk stream disagrees with its DP count');
  }
}
