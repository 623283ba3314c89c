// Cost at equal image quality (bench/peers.js): a method measured at a few sizes gives points
// (bytes, psnr, ms); what would it cost to reach a given PSNR? Between two measured sizes
// the cost is interpolated linearly in PSNR, on log bytes and log ms (both grow about
// geometrically with the sample count); outside the measured PSNRs there is only a bound.

/**
 * The sizes worth having: sorted by bytes, each keeping only if it beats the PSNR of every
 * smaller one (a bigger file that looks worse is never the way to a PSNR).
 * @param {{ bytes: number, psnr: number, ms: number }[]} points
 */
export function qualityCurve(points) {
  const sorted = [...points].filter((p) => Number.isFinite(p.psnr)).sort((a, b) => a.bytes - b.bytes || b.psnr - a.psnr);
  const out = [];
  for (const p of sorted) if (!out.length || p.psnr > out[out.length - 1].psnr) out.push(p);
  return out;
}

/**
 * What the curve costs at `psnr`: { bytes, ms, bound } with bound 'interpolated' (between
 * two sizes), 'exact' (a measured size), 'below' (even the smallest size is better: its
 * cost is an upper bound) or 'unreached' (no size reaches it: the biggest one's cost is a
 * lower bound). null for an empty curve.
 */
export function costAtPsnr(curve, psnr) {
  if (!curve.length) return null;
  const first = curve[0], last = curve[curve.length - 1];
  if (psnr <= first.psnr) return { bytes: first.bytes, ms: first.ms, bound: psnr === first.psnr ? 'exact' : 'below' };
  if (psnr > last.psnr) return { bytes: last.bytes, ms: last.ms, bound: 'unreached' };
  const j = curve.findIndex((p) => p.psnr >= psnr);
  const a = curve[j - 1], b = curve[j];
  if (b.psnr === psnr) return { bytes: b.bytes, ms: b.ms, bound: 'exact' };
  const t = (psnr - a.psnr) / (b.psnr - a.psnr);
  const lerpLog = (x, y) => Math.exp(Math.log(x) + t * (Math.log(y) - Math.log(x)));
  return { bytes: lerpLog(a.bytes, b.bytes), ms: lerpLog(a.ms, b.ms), bound: 'interpolated' };
}
