// What the WebGL renderer can draw of a scene: it works in 32-bit floats and squares
// camera-space distances (lighting, the splats' screen size), so a bounding box reaching
// past ±MAX_DRAWABLE_COORDINATE overflows there to Infinity and nothing is drawn, and one
// whose diagonal is under MIN_DRAWABLE_DIAGONAL underflows to zero the same way. The .dp
// decoders refuse what is not a valid file; this refuses valid files that cannot be shown.
export const MAX_DRAWABLE_COORDINATE = 1e18;
export const MIN_DRAWABLE_DIAGONAL = 1e-18;

/** Why a scene with this .dp header cannot be drawn, or null. */
export function undrawableReason(header) {
  const reach = Math.max(...header.bboxMin.map(Math.abs), ...header.bboxMax.map(Math.abs));
  if (reach > MAX_DRAWABLE_COORDINATE) {
    return `its coordinates reach ${reach.toPrecision(3)}, beyond the ±${MAX_DRAWABLE_COORDINATE} the 32-bit renderer can draw`;
  }
  if (header.diagonal < MIN_DRAWABLE_DIAGONAL) {
    return `its bounding box is ${header.diagonal.toPrecision(3)} across, under the ${MIN_DRAWABLE_DIAGONAL} the 32-bit renderer can draw`;
  }
  return null;
}
