// The normal-map set of Lemma 1 against eq. 11 (SPEC §2), and the curvature sign
// convention on a sphere.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  NM_RES, NM_LAYERS, buildNormalMapData, sampleNormalMap, normalModel, exactNormalLocal,
  layerOf, layerRho, rangeY, texelS, texelT,
} from '../../web/render/normal_maps.js';
import { rectangleFromCurvature } from '../../format/dp_rectangle.js';

const unit = (v) => { const l = Math.hypot(...v); return v.map((x) => x / l); };
const angleDeg = (a, b) => {
  const x = unit(a), y = unit(b);
  return (Math.acos(Math.min(1, x[0] * y[0] + x[1] * y[1] + x[2] * y[2])) * 180) / Math.PI;
};
function rng(seed) {
  return () => ((seed = (seed * 1664525 + 1013904223) >>> 0) / 2 ** 32);
}
const data = buildNormalMapData();

test('256 layers of 32×32 texels, rho uniformly spaced in [-1, 1], layer = round((rho+1)/2·255)', () => {
  assert.equal(data.length, NM_LAYERS * NM_RES * NM_RES * 4);
  assert.equal(layerRho(0), -1);
  assert.equal(layerRho(255), 1);
  for (const rho of [-1, -0.5, 0, 0.3, 1]) assert.equal(layerOf(rho), Math.round(((rho + 1) / 2) * 255));
  assert.equal(rangeY(1), 2);
  assert.equal(rangeY(0.01), 16);
});

test('every texel is the unit normal of eq. 11 at its centre', () => {
  let worst = 0;
  for (let k = 0; k < NM_LAYERS; k += 5) {
    for (let j = 0; j < NM_RES; j++) {
      for (let i = 0; i < NM_RES; i++) {
        const o = 4 * ((k * NM_RES + j) * NM_RES + i);
        const t = [data[o], data[o + 1], data[o + 2]];
        assert.ok(Math.abs(Math.hypot(...t) - 1) < 1e-6);
        worst = Math.max(worst, angleDeg(t, normalModel(texelS(i), texelT(j, k), layerRho(k))));
      }
    }
  }
  assert.ok(worst < 1e-4, `worst ${worst}°`);
});

test('Lemma 1: n_p(s1, s2) = n_m(ku s1, ku s2) for either sign of ku', () => {
  const R = rng(3);
  for (let q = 0; q < 2000; q++) {
    const ku = (R() < 0.5 ? -1 : 1) * (0.1 + 20 * R());
    const rho = 2 * R() - 1;
    const s1 = (2 * R() - 1) / Math.abs(ku), s2 = (2 * R() - 1) / Math.abs(ku);
    const a = exactNormalLocal(ku, rho * ku, s1, s2), b = normalModel(ku * s1, ku * s2, rho);
    assert.ok(angleDeg(a, b) < 1e-4, `${angleDeg(a, b)}° at ku ${ku} rho ${rho}`);
  }
});

test('the map lookup follows eq. 11 inside the rectangles (docs/RENDERING.md §2)', () => {
  const R = rng(7);
  const errs = [];
  for (const eps of [0.02, 0.1, 0.3]) {
    for (const kd of [0.1, 0.5, 1, 3, 10]) { // |ku|·delta
      for (let q = 0; q < 1500; q++) {
        const ku = (R() < 0.5 ? -1 : 1) * (0.5 + 10 * R());
        const rho = 2 * R() - 1;
        const [a, b] = rectangleFromCurvature(ku, rho * ku, eps, kd / Math.abs(ku));
        const s1 = (2 * R() - 1) * a, s2 = (2 * R() - 1) * b;
        const got = sampleNormalMap(data, layerOf(rho), ku * s1, ku * s2);
        errs.push(angleDeg(got, exactNormalLocal(ku, rho * ku, s1, s2)));
      }
    }
  }
  errs.sort((x, y) => x - y);
  const med = errs[errs.length >> 1], p99 = errs[Math.floor(errs.length * 0.99)], max = errs[errs.length - 1];
  // measured: median 0.014°, p99 0.45°, max 2.4° (the max at |ku| delta = 10, rho near 0)
  assert.ok(med < 0.05, `median ${med}`);
  assert.ok(p99 < 0.8, `p99 ${p99}`);
  assert.ok(max < 4, `max ${max}`);
});

test('sphere: ku = kv = -1/R tilts the normals outward, within 0.3° of the true sphere', () => {
  const Rad = 2;
  const [a] = rectangleFromCurvature(-1 / Rad, -1 / Rad, 0.02, 10);
  for (const f of [0.25, 0.5, 1]) {
    for (const dir of [[1, 0], [0, 1], [-0.6, 0.8]]) {
      const s1 = f * a * dir[0], s2 = f * a * dir[1];
      const n = unit(exactNormalLocal(-1 / Rad, -1 / Rad, s1, s2));
      // the sphere point below (s1, s2) along ez: its normal is (s1, s2, sqrt(R² − s²))/R
      const r = Math.hypot(s1, s2);
      const truth = [s1, s2, Math.sqrt(Rad * Rad - r * r)];
      assert.ok(n[0] * s1 + n[1] * s2 > 0, 'outward');
      assert.ok(angleDeg(n, truth) < 0.3, `${angleDeg(n, truth)}°`);
      const m = sampleNormalMap(data, layerOf(1), (-1 / Rad) * s1, (-1 / Rad) * s2);
      assert.ok(angleDeg(m, truth) < 0.3);
    }
  }
});
