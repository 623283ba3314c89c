// Decoded values nothing can draw, though every field was finite (docs/FORMAT.md
// "Validation"; dp_header_value_problem and dp_value_problem in wasm/src/dp_file.h).
import { F32_MAX, FRAME_TOLERANCE, MAX_EXTENT_SCALE } from './dp_constants.js';

/** Why the header's values describe no drawable box, or null. */
export function headerValueProblem(h) {
  const diagonal = Math.hypot(h.bboxMax[0] - h.bboxMin[0], h.bboxMax[1] - h.bboxMin[1], h.bboxMax[2] - h.bboxMin[2]);
  if (!(diagonal > 0)) return 'the bounding box has no extent (its maximum equals its minimum)';
  if (!(diagonal <= F32_MAX)) return "the bounding box's diagonal overflows a 32-bit float";
  if (!(h.delta <= MAX_EXTENT_SCALE * diagonal)) return 'delta is more than 256 bounding-box diagonals';
  return null;
}

// false for NaN; f32 components cannot overflow a double's square (Math.hypot is slower)
const unitish = (x, y, z) => Math.abs(Math.sqrt(x * x + y * y + z * z) - 1) <= FRAME_TOLERANCE;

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
  const i = 3 * k, u = o.u, v = o.v, n = o.n; // no subarrays: this runs for every DP
  const ux = u[i], uy = u[i + 1], uz = u[i + 2], vx = v[i], vy = v[i + 1], vz = v[i + 2];
  const nx = n[i], ny = n[i + 1], nz = n[i + 2];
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
