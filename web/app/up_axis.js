// The up axis a scene first opens with (the panel's "up axis" control changes it after).
// In order:
//   1. the link's `up=` (url_state.js), where the scene was shared;
//   2. the file, where its format says: glTF is +Y up (glTF 2.0 §3.4); the parametric
//      inputs (.bpt patch sets, OBJ free-form NURBS) are taken as the paper's Z-up;
//   3. the shape, for the formats that say nothing (OBJ, PLY, OFF, STL meshes; a .dp
//      made from one): the axis, y or z, along which the model stands on a flat base —
//      how a scan or a printed part stands. A base is the DPs within 2% of the box's
//      extent from its bottom whose normal is within 10° of the axis (either way: scans'
//      normals are not always outward); its footprint is the box of their positions
//      across the axis, as a fraction of the model's box across it. Footprints, unlike
//      counts or areas, do not depend on how densely the surface was sampled: a sphere's
//      pole makes a footprint of ~3%, a cylinder's cap one of ~100%. A base counts when
//      its footprint is at least 30% and twice that along the other axis;
//   4. else y, the convention of those formats' usual sources.
const BASE_BAND = 0.02;
const BASE_COS = Math.cos((10 * Math.PI) / 180);
const MIN_FOOTPRINT = 0.3;

/** 'y' or 'z' where the file's format fixes the up axis, else null. */
export function upFromFile(name, header) {
  if (/\.(gltf|glb)$/i.test(name ?? '')) return 'y';
  if (header?.source === 'parametric') return 'z';
  return null;
}

/**
 * The flat-base rule on decoded DPs (position, n). Returns { up: 'y' | 'z' | null,
 * footprint: { y, z } }.
 */
export function upFromShape(dps, bboxMin, bboxMax) {
  const footprint = {};
  for (const [axis, i] of [['y', 1], ['z', 2]]) {
    const [j, k] = [0, 1, 2].filter((c) => c !== i);
    const bottom = bboxMin[i] + BASE_BAND * (bboxMax[i] - bboxMin[i]);
    const lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    for (let d = 0; d < dps.count; d++) {
      if (dps.position[3 * d + i] > bottom || Math.abs(dps.n[3 * d + i]) < BASE_COS) continue;
      [j, k].forEach((c, m) => {
        lo[m] = Math.min(lo[m], dps.position[3 * d + c]);
        hi[m] = Math.max(hi[m], dps.position[3 * d + c]);
      });
    }
    const across = (bboxMax[j] - bboxMin[j]) * (bboxMax[k] - bboxMin[k]);
    footprint[axis] = hi[0] > lo[0] && hi[1] > lo[1] && across > 0 ? ((hi[0] - lo[0]) * (hi[1] - lo[1])) / across : 0;
  }
  const [best, other] = footprint.z > footprint.y ? ['z', 'y'] : ['y', 'z'];
  const up = footprint[best] >= MIN_FOOTPRINT && footprint[best] >= 2 * footprint[other] ? best : null;
  return { up, footprint };
}
