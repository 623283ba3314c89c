// bench/equal_quality.js: the sizes worth having, and a method's cost at a PSNR between,
// at and outside the measured sizes.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { qualityCurve, costAtPsnr } from '../bench/equal_quality.js';

test('a bigger size that looks worse is dropped, the rest sorted by bytes', () => {
  const c = qualityCurve([{ bytes: 400, psnr: 30, ms: 4 }, { bytes: 100, psnr: 20, ms: 1 }, { bytes: 200, psnr: 19, ms: 2 }, { bytes: 300, psnr: 25, ms: 3 }]);
  assert.deepEqual(c.map((p) => p.bytes), [100, 300, 400]);
});

test('between two sizes: geometric in bytes and ms, linear in PSNR', () => {
  const c = qualityCurve([{ bytes: 100, psnr: 20, ms: 2 }, { bytes: 400, psnr: 30, ms: 8 }]);
  const r = costAtPsnr(c, 25);
  assert.equal(r.bound, 'interpolated');
  assert.ok(Math.abs(r.bytes - 200) < 1e-9 && Math.abs(r.ms - 4) < 1e-9, JSON.stringify(r));
  assert.deepEqual(costAtPsnr(c, 30), { bytes: 400, ms: 8, bound: 'exact' });
});

test('outside the measured PSNRs: bounds, never extrapolation', () => {
  const c = qualityCurve([{ bytes: 100, psnr: 20, ms: 2 }, { bytes: 400, psnr: 30, ms: 8 }]);
  assert.deepEqual(costAtPsnr(c, 35), { bytes: 400, ms: 8, bound: 'unreached' });
  assert.deepEqual(costAtPsnr(c, 15), { bytes: 100, ms: 2, bound: 'below' });
  assert.equal(costAtPsnr([], 20), null);
});
