// Packed records (encoding 1, docs/FORMAT.md "Packed record", SPEC §6): a quantised
// position and frame, a log-scale curvature and rho, the chunk's material, and on meshes
// and fitted files a size byte (two where the rectangle is stored).
import { DP_PACKED_BYTES } from './dp_constants.js';
import { decodeAngleAbout, decodeCurvature, decodeExtent, decodeOctahedral, unorm8 } from './dp_quantisation.js';
import { halfWidth } from './dp_rectangle.js';
import { recordCoding } from './record_coding.js';

function readPackedRecord(r, o, k, h, material) {
  const view = r.view, p = r.p;
  const sized = h.sizedRecords;
  if (p + DP_PACKED_BYTES + (sized ? 1 : 0) > r.end) throw r.error(`chunk ends inside DP record ${k}`);
  for (let c = 0; c < 3; c++) {
    o.position[3 * k + c] = h.bboxMin[c] + (view.getUint16(p + 2 * c, true) / 65535) * (h.bboxMax[c] - h.bboxMin[c]);
  }
  const u = decodeOctahedral(view.getUint16(p + 6, true));
  const v = decodeAngleAbout(u, view.getUint16(p + 8, true));
  o.u.set(u, 3 * k);
  o.v.set(v, 3 * k);
  o.n.set([u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]], 3 * k);
  const ku = decodeCurvature(view.getUint16(p + 10, true), h.diagonal);
  o.ku[k] = ku;
  o.kv[k] = unorm8(view.getUint8(p + 12)) * ku;
  r.p += DP_PACKED_BYTES;
  const w = sized ? view.getUint8(r.p++) : 0;
  let hb = 0;
  if (w !== 0) {
    if (r.p >= r.end) throw r.error(`chunk ends inside DP record ${k}`);
    hb = view.getUint8(r.p);
    if (hb === 0) throw r.error('enlarged DP with a zero height byte');
    r.p++;
  }
  sizeAndColour(o, k, w, hb, h, h.materials[material]);
}

/**
 * DP k's rectangle from its size bytes (w = 0: the eps/delta rectangle of its curvatures,
 * SPEC §1; else width and height codes) and its material's colours. Packed and compressed.
 */
export function sizeAndColour(o, k, w, hb, h, mat) {
  for (let c = 0; c < 3; c++) {
    o.diffuse[3 * k + c] = mat.diffuse[c];
    o.specular[3 * k + c] = mat.specular[c];
  }
  if (w === 0) { // no arrays or powers per DP: this runs for every DP
    const s = Math.sqrt(2 * h.eps - h.eps * h.eps);
    o.a[k] = halfWidth(o.ku[k], s, h.delta);
    o.b[k] = halfWidth(o.kv[k], s, h.delta);
    return;
  }
  const extent = extentsOf(h.delta);
  o.a[k] = extent[w];
  o.b[k] = extent[hb];
  o.sized[k] = 1;
}

// decodeExtent of every code for the last delta asked about
let extentDelta = NaN, extentTable = null;
function extentsOf(delta) {
  if (delta !== extentDelta) {
    extentTable = Float64Array.from({ length: 256 }, (_, c) => decodeExtent(c, delta));
    extentDelta = delta;
  }
  return extentTable;
}

export const packedCoding = recordCoding({
  name: 'packed',
  usesMaterials: true,
  recordBytes: (h) => (h.sizedRecords ? [DP_PACKED_BYTES + 1, DP_PACKED_BYTES + 2] : [DP_PACKED_BYTES, DP_PACKED_BYTES]),
  readRecord: readPackedRecord,
});
