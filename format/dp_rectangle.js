// The DP's rectangle and principal ratio from its curvatures (SPEC §1), as a reader
// computes them for records that store no size (docs/FORMAT.md, size tag 0).

/** s = sqrt(2 eps - eps^2) and the eps/delta rectangle of SPEC §1. */
export function rectangleFromCurvature(ku, kv, eps, delta) {
  const s = Math.sqrt(2 * eps - eps * eps);
  return [halfWidth(ku, s, delta), halfWidth(kv, s, delta)];
}

/** One half-extent of that rectangle for curvature k, s as above: min(delta, s/|k|). */
export function halfWidth(k, s, delta) {
  return k === 0 ? delta : Math.min(delta, s / Math.abs(k));
}

/** rho = kv / ku in [-1, 1]; 1 where both curvatures vanish (SPEC §1). */
export function rhoOf(ku, kv) {
  if (ku === 0) return kv === 0 ? 1 : Math.sign(kv);
  const r = kv / ku;
  return r > 1 ? 1 : r < -1 ? -1 : r;
}
