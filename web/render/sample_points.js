// A stock peer (bench/peers.js): the samples as three.js Points, the way a three.js user
// would draw a point cloud: THREE.PointsMaterial, one world-space size for all (square
// points, z-buffered, size attenuated by depth), a colour a point baked for one view
// (sample_shading.js). The size is 2 · sizeScale · the 90th percentile of the samples'
// radii (the distance to the k-th nearest, as splats.js has them): one size has to cover
// the sparse parts of a sampling whose density varies (patches of unequal size, a
// simplified model), where the median leaves holes;
// three.js attenuates a point's size as size · (H/2) / depth, not by the projection's
// 1 / tan(fov/2), so that factor is put into the size here.
import * as THREE from 'three';

/**
 * @param {object} dps  decoded DPs (position)
 * @param {object} o  { radii (Float32Array), rgb (Float32Array, 3 a sample), visible
 *   (Uint8Array, 0: not drawn), fov (vertical, degrees), sizeScale }
 * @returns {{ draw(renderer, camera), stats, dispose() }}
 */
export function createSamplePoints(dps, o) {
  const keep = [];
  for (let k = 0; k < dps.count; k++) if (o.visible[k]) keep.push(k);
  const position = new Float32Array(3 * keep.length), color = new Float32Array(3 * keep.length);
  keep.forEach((k, i) => {
    for (let c = 0; c < 3; c++) { position[3 * i + c] = dps.position[3 * k + c]; color[3 * i + c] = o.rgb[3 * k + c]; }
  });
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(position, 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(color, 3));
  const sorted = Float32Array.from(o.radii).sort();
  const radius = sorted.length ? sorted[Math.floor(0.9 * (sorted.length - 1))] : 0;
  const size = (2 * radius * o.sizeScale) / Math.tan((o.fov / 2) * Math.PI / 180);
  const material = new THREE.PointsMaterial({ size, sizeAttenuation: true, vertexColors: true });
  const points = new THREE.Points(geometry, material);
  points.frustumCulled = false;
  const scene = new THREE.Scene();
  scene.add(points);
  return {
    stats: { primitives: dps.count, drawn: keep.length, pointRadius: radius * o.sizeScale },
    draw: (r, camera) => r.render(scene, camera),
    dispose() { geometry.dispose(); material.dispose(); },
  };
}
