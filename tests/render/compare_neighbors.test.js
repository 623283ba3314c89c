// compare (PSNR over the union of silhouettes, SSIM, holes), the splats' k-NN radii (the
// core's kthNeighbourDistances, as the page calls it) and the EP masks.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { compareImages } from '../../cli/compare.js';
import { callCore } from '../../cli/core_node.js';
import { ellipseMaskData, MASK_RES } from '../../web/render/splats.js';

function image(w, h, fill) {
  const data = new Uint8Array(4 * w * h);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
    const c = fill(x, y);
    data.set([...c, 255], 4 * (y * w + x));
  }
  return { width: w, height: h, data };
}
const disc = (r, col) => (x, y) => ((x - 32) ** 2 + (y - 32) ** 2 <= r * r ? col : [0, 0, 0]);

test('identical images: infinite PSNR, SSIM 1, no holes', () => {
  const a = image(64, 64, disc(20, [200, 100, 50]));
  const r = compareImages(a, a);
  assert.equal(r.psnr, Infinity);
  assert.ok(Math.abs(r.ssim - 1) < 1e-9);
  assert.equal(r.holes, 0);
  assert.equal(r.unionPixels, r.referencePixels);
});

test('SSIM falls below 1 with noise, the more the noisier, and stays 1 for an equal copy', () => {
  let seed = 7;
  const rand = () => ((seed = (seed * 1103515245 + 12345) >>> 0) / 2 ** 32) - 0.5;
  const shade = (x, y) => [100 + x, 80 + y, 60];
  const ref = image(64, 64, shade);
  const noisy = (amp) => image(64, 64, (x, y) => shade(x, y).map((c) => Math.max(1, Math.min(255, Math.round(c + amp * rand())))));
  const [mild, strong] = [compareImages(noisy(20), ref).ssim, compareImages(noisy(80), ref).ssim];
  assert.ok(mild < 0.999 && strong < mild, `SSIM ${mild}, ${strong}`);
  assert.ok(Math.abs(compareImages(image(64, 64, shade), ref).ssim - 1) < 1e-9);
  // a flat grey of the right mean keeps the luminance and loses all the contrast
  const sharp = image(64, 64, (x, y) => ((x >> 2) + (y >> 2)) % 2 ? [200, 200, 200] : [40, 40, 40]);
  const blurred = image(64, 64, () => [120, 120, 120]);
  assert.ok(compareImages(blurred, sharp).ssim < 0.1);
});

test('holes and extra pixels are counted against the reference silhouette', () => {
  const ref = image(64, 64, disc(20, [200, 100, 50]));
  const img = image(64, 64, (x, y) => (x === 32 && y === 32 ? [0, 0, 0] : disc(22, [200, 100, 50])(x, y)));
  const r = compareImages(img, ref);
  assert.equal(r.holes, 1);
  assert.equal(r.interiorHoles, 1);
  assert.ok(r.extra > 0);
  // PSNR over the union: error 200/100/50 on (extra + 1) pixels of the union
  const mse = ((r.extra + 1) * (200 ** 2 + 100 ** 2 + 50 ** 2)) / (3 * r.unionPixels);
  assert.ok(Math.abs(r.psnr - 10 * Math.log10(255 ** 2 / mse)) < 1e-9);
});

test('k-th nearest neighbour distances (the core) equal brute force', async () => {
  let s = 9;
  const rnd = () => ((s = (s * 1664525 + 1013904223) >>> 0) / 2 ** 32);
  const n = 600, pos = new Float32Array(3 * n);
  for (let i = 0; i < n; i++) { // points on a sphere (a surface, like DPs)
    const z = 2 * rnd() - 1, t = 2 * Math.PI * rnd(), r = Math.sqrt(1 - z * z);
    pos.set([r * Math.cos(t), r * Math.sin(t), z], 3 * i);
  }
  const before = pos.slice();
  for (const k of [1, 6, 8]) {
    const { distances: d } = await callCore('kthNeighbourDistances', pos, k);
    assert.ok(d instanceof Float32Array && d.length === n);
    for (let i = 0; i < n; i += 37) {
      const all = [];
      for (let j = 0; j < n; j++) {
        if (j === i) continue;
        const dx = pos[3 * j] - pos[3 * i], dy = pos[3 * j + 1] - pos[3 * i + 1], dz = pos[3 * j + 2] - pos[3 * i + 2];
        all.push(dx * dx + dy * dy + dz * dz);
      }
      all.sort((a, b) => a - b);
      assert.equal(d[i], Math.fround(Math.sqrt(all[k - 1])), `point ${i}, k = ${k}`);
    }
  }
  assert.deepEqual(pos, before, 'the positions are read, not changed');
  await assert.rejects(callCore('kthNeighbourDistances', [0, 0, 0], 8), /position must be a typed array/);
});

test('EP masks: layer i is the ellipse of aspect (i + 0.5)/256 on [-1, 1]²', () => {
  const m = ellipseMaskData();
  const at = (k, i, j) => m[(k * MASK_RES + j) * MASK_RES + i];
  const mid = MASK_RES / 2;
  assert.equal(at(255, mid, mid), 255); // inside the near-circle
  assert.equal(at(255, 0, 0), 0); // corner outside
  assert.equal(at(40, mid, mid + 8), 0); // q ≈ 0.16: thin
  assert.ok(at(40, 2, mid) > 128); // but long
  assert.equal(at(40, mid + 8, mid), 255);
});
