// The packed encoding's quantised fields back to numbers (docs/FORMAT.md "Packed record",
// the inverses of wasm/src/dp_codec.cpp).

export const unorm8 = (c) => (c / 255) * 2 - 1;

/** Octahedral code (low byte x, high byte y) → unit vector. */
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

/** v from its angle code about u: θ from the axis least aligned with u, made orthogonal. */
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

/** Signed log-scale curvature: |ku| = exp((m − 1)/32766 · 32 − 16) / diagonal. */
export function decodeCurvature(code, diagonal) {
  const m = code & 0x7fff;
  if (m === 0) return 0;
  const k = Math.exp(((m - 1) / 32766) * 32 - 16) / diagonal;
  return code & 0x8000 ? -k : k;
}

/** A stored half-extent: delta · 2^((code − 128)/16). */
export function decodeExtent(code, delta) {
  return delta * 2 ** ((code - 128) / 16);
}
