// One decoded DP of the JS decoder (format/dp_records.js arrays, index i) against the C++
// decoder's JSON of it (inspect --points): equal to single precision, the JS arrays being f32.
import assert from 'node:assert/strict';

function near(actual, want, what) {
  const tol = 2e-6 * Math.max(1, Math.abs(want));
  assert.ok(Math.abs(actual - want) <= tol, `${what}: ${actual} vs ${want}`);
}

/** grid: the file header's grid (parametric sources are [patch, i, j] in JSON, flat in JS). */
export function assertSameDp(dps, i, p, grid, what = `DP ${i}`) {
  const src = Array.isArray(p.src) ? (p.src[0] * grid + p.src[1]) * grid + p.src[2] : p.src;
  assert.equal(dps.src[i], src, `src of ${what}`);
  for (const [key, field] of [['x', 'position'], ['u', 'u'], ['v', 'v'], ['n', 'n']]) {
    for (let k = 0; k < 3; k++) near(dps[field][3 * i + k], p[key][k], `${key}[${k}] of ${what}`);
  }
  for (const key of ['ku', 'kv', 'a', 'b']) near(dps[key][i], p[key], `${key} of ${what}`);
  assert.equal(dps.sized[i], p.sized ? 1 : 0, `sized of ${what}`);
  for (let k = 0; k < 3; k++) {
    assert.equal(dps.diffuse[3 * i + k], p.diffuse[k], `diffuse of ${what}`);
    assert.equal(dps.specular[3 * i + k], p.specular[k], `specular of ${what}`);
  }
}
