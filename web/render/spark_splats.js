// A real peer (bench/peers.js): the samples drawn by Spark (@sparkjsdev/spark, a three.js
// Gaussian-splat renderer) as flat Gaussians, one a sample: a 2D Gaussian on the tangent
// plane (Spark's 2DGS: a zero third scale; rotation taking z to the sample's normal and x
// to its u), isotropic with sigma = sigmaScale · r, r the distance to the k-th nearest
// sample (the radii of splats.js), opacity 1, and the colour baked per sample for one view
// (sample_shading.js). Spark stores them in its 16-byte PackedSplats (centres as half
// floats, so they are given about the box centre and the mesh is placed there) and sorts
// them back to front on every view change (a GPU depth pass read back, a worker's sort,
// the order uploaded): draw() awaits that update before it renders, so a frame never
// reuses an earlier view's order. The module (3 MB) is loaded on first use.
import * as THREE from 'three';

let sparkModule = null;

/**
 * @param {object} dps  decoded DPs (position, u, n)
 * @param {object} o  { renderer, radii (Float32Array), rgb (Float32Array, 3 a sample),
 *   center ([x, y, z]), sigmaScale }
 * @returns {Promise<{ draw(renderer, camera): Promise<void>, stats, spzBytes(): Promise<number>, dispose() }>}
 */
export async function createSparkSplats(dps, o) {
  sparkModule ??= await import('@sparkjsdev/spark');
  const { SparkRenderer, SplatMesh, PackedSplats, writeSpz } = sparkModule;
  const n = dps.count;
  if (!(o.radii?.length === n) || !(o.rgb?.length === 3 * n)) throw new Error('spark: give one radius and one colour a sample');
  const packed = new PackedSplats({ maxSplats: n });
  const center = new THREE.Vector3(), scales = new THREE.Vector3(), q = new THREE.Quaternion(), color = new THREE.Color();
  const nv = new THREE.Vector3(), uv = new THREE.Vector3(), vv = new THREE.Vector3(), basis = new THREE.Matrix4();
  const sigma = o.sigmaScale;
  for (let k = 0; k < n; k++) {
    center.set(dps.position[3 * k] - o.center[0], dps.position[3 * k + 1] - o.center[1], dps.position[3 * k + 2] - o.center[2]);
    nv.fromArray(dps.n, 3 * k).normalize();
    uv.fromArray(dps.u, 3 * k).addScaledVector(nv, -uv.dot(nv)).normalize(); // u ⟂ n, as the DP frame is
    vv.crossVectors(nv, uv);
    q.setFromRotationMatrix(basis.makeBasis(uv, vv, nv));
    const s = sigma * o.radii[k];
    scales.set(s, s, 0);
    color.setRGB(o.rgb[3 * k], o.rgb[3 * k + 1], o.rgb[3 * k + 2]);
    packed.pushSplat(center, scales, q, 1, color);
  }
  const spark = new SparkRenderer({ renderer: o.renderer, autoUpdate: false, enable2DGS: true });
  const mesh = new SplatMesh({ packedSplats: packed });
  await mesh.initialized;
  mesh.position.fromArray(o.center);
  const scene = new THREE.Scene();
  scene.add(spark);
  scene.add(mesh);
  return {
    stats: { primitives: n, packedBytes: 16 * n, sigmaScale: sigma },
    async draw(r, camera) {
      await spark.update({ scene, camera });
      // Spark turns its colours from sRGB to linear unless the output is sRGB; ours are the
      // shaded values written as they are (our renderer's linear output, no management)
      const space = r.outputColorSpace;
      r.outputColorSpace = THREE.SRGBColorSpace;
      r.render(scene, camera);
      r.outputColorSpace = space;
    },
    // Spark's compressed file format (SPZ: fixed-point positions, quantised scales,
    // rotations and colours, gzipped), as Spark writes it
    async spzBytes() { return (await writeSpz(packed)).fileBytes.length; },
    dispose() { spark.dispose(); mesh.dispose(); packed.dispose(); },
  };
}
