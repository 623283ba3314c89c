// Colours baked per sample for the peer renderers (bench/peers.js: Spark's Gaussians and
// three.js Points), which draw one colour a primitive and have no lights of ours: the
// flat shading of our splats (shaders/splat.vert, one colour from the sample's normal with
// exact light and half vectors at its centre) and shadeLight of shaders/lighting_frag.glsl,
// evaluated once for one eye. A normal facing away from the eye is flipped (doubleSided)
// or the sample is marked hidden, as splat.vert drops it. Browser and node.

/**
 * @param {object} dps  decoded DPs (position, n, diffuse, specular; dp_records.js)
 * @param {{ lights: object[], ambient: number[], shininess: number }} rig  lights.js
 * @param {number[]} eye  the camera's position
 * @param {{ doubleSided?: boolean }} [o]
 * @returns {{ rgb: Float32Array (3 a sample, 0..1, finishColor's floor of 2/255), visible: Uint8Array }}
 */
export function shadeSamples(dps, rig, eye, { doubleSided = false } = {}) {
  const n = dps.count, rgb = new Float32Array(3 * n), visible = new Uint8Array(n);
  const lights = rig.lights.map((l) => ({
    point: l.type === 'point',
    at: l.type === 'point' ? l.position : unit(l.direction),
    diffuse: l.diffuse, specular: l.specular,
  }));
  const floor = 2 / 255;
  for (let k = 0; k < n; k++) {
    const x = [dps.position[3 * k], dps.position[3 * k + 1], dps.position[3 * k + 2]];
    let nx = dps.n[3 * k], ny = dps.n[3 * k + 1], nz = dps.n[3 * k + 2];
    const w = unit([eye[0] - x[0], eye[1] - x[1], eye[2] - x[2]]);
    if (nx * w[0] + ny * w[1] + nz * w[2] < 0) {
      if (!doubleSided) continue;
      nx = -nx; ny = -ny; nz = -nz;
    }
    visible[k] = 1;
    for (let c = 0; c < 3; c++) rgb[3 * k + c] = rig.ambient[c] * dps.diffuse[3 * k + c] / 255;
    for (const l of lights) {
      const ld = l.point ? unit([l.at[0] - x[0], l.at[1] - x[1], l.at[2] - x[2]]) : l.at;
      const h = unit([ld[0] + w[0], ld[1] + w[1], ld[2] + w[2]]);
      const diff = Math.max(0, nx * ld[0] + ny * ld[1] + nz * ld[2]);
      const spec = Math.max(0, nx * h[0] + ny * h[1] + nz * h[2]) ** rig.shininess;
      for (let c = 0; c < 3; c++) {
        const kd = dps.diffuse[3 * k + c] / 255, sk = (dps.specular[3 * k + c] / 255) * spec;
        rgb[3 * k + c] += l.diffuse[c] * (kd * diff + sk) + (l.specular[c] - l.diffuse[c]) * sk;
      }
    }
    for (let c = 0; c < 3; c++) rgb[3 * k + c] = Math.min(1, Math.max(floor, rgb[3 * k + c]));
  }
  return { rgb, visible };
}

function unit(v) {
  const l = Math.hypot(v[0], v[1], v[2]) || 1;
  return [v[0] / l, v[1] / l, v[2] / l];
}
