// Raw records (encoding 0, docs/FORMAT.md "Raw record"): colours, position and frame as
// f32, the two curvatures, and a size tag with the half-extents it may carry.
import { DP_RECORD_BYTES, DP_RECORD_BYTES_SIZED } from './dp_constants.js';
import { rectangleFromCurvature } from './dp_rectangle.js';
import { recordCoding } from './record_coding.js';

function readRawRecord(r, o, k, h) {
  const view = r.view, p = r.p;
  const f = (off) => {
    const x = view.getFloat32(off, true);
    if (!Number.isFinite(x)) throw r.error('non-finite number', off);
    return x;
  };
  if (p + DP_RECORD_BYTES > r.end) throw r.error(`chunk ends inside DP record ${k}`);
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
    [o.a[k], o.b[k]] = rectangleFromCurvature(o.ku[k], o.kv[k], h.eps, h.delta);
    r.p += DP_RECORD_BYTES;
  } else if (tag === 1) {
    if (p + DP_RECORD_BYTES_SIZED > r.end) throw r.error(`chunk ends inside DP record ${k}`);
    o.a[k] = f(p + 63);
    o.b[k] = f(p + 67);
    if (!(o.a[k] > 0) || !(o.b[k] > 0)) throw r.error('non-positive rectangle size', p + 63);
    o.sized[k] = 1;
    r.p += DP_RECORD_BYTES_SIZED;
  } else {
    throw r.error(`size tag ${tag} (must be 0 or 1)`, p + 62);
  }
}

export const rawCoding = recordCoding({
  name: 'raw',
  usesMaterials: false,
  recordBytes: () => [DP_RECORD_BYTES, DP_RECORD_BYTES_SIZED],
  readRecord: readRawRecord,
});
