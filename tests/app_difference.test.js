// The difference view (Viewer.setDifference, render/image_error.js): beside the split view,
// the per-pixel error of the current mode against the reference as a heat map, with the
// PSNR — the number `diffpoints compare` gives for the same two renders.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { PNG } from 'pngjs';
import { compareImages } from '../cli/compare.js';
import { appFixture, openPage, waitLoaded, BACKGROUND, saveShot } from './app_helpers.js';

const app = appFixture();

const settle = (page) => page.waitForFunction(() => window.diffpoints.stats.idle, null, { timeout: 120000, polling: 100 });

test('the difference pane shows the error against the reference and its PSNR', async () => {
  const { page, errors } = await openPage(app.browser, app.srv.base, { viewport: { width: 1260, height: 480 } });
  await waitLoaded(page);
  await page.evaluate(() => { window.diffpoints.viewer.setSplit(true, 'ep'); window.diffpoints.viewer.setDifference(true); });
  await page.waitForTimeout(200);
  await settle(page);
  const s = await page.evaluate(() => window.diffpoints.stats);
  assert.equal(s.difference?.mode, 'dp', JSON.stringify(s.difference));
  assert.ok(s.difference.psnr > 15 && s.difference.psnr < 60, `PSNR ${s.difference.psnr}`);
  // three panes side by side: DP, the baseline, the difference
  const panes = await page.evaluate(() => [...document.querySelectorAll('#viewport .pane')].map((p) => [p.className, p.getBoundingClientRect().width]));
  assert.deepEqual(panes.map((p) => p[0]), ['pane pane-main', 'pane pane-baseline', 'pane pane-difference']);
  assert.match(await page.textContent('.pane-difference .pane-label'), /^\|DP \(normal maps\) − reference\|: PSNR \d+\.\d\d dB$/);

  // the same PSNR as `diffpoints compare` on the two renders the pane compared
  const pair = await page.evaluate(async () => {
    const v = window.diffpoints.viewer;
    const [w, h] = v.difference.size;
    const { canvas } = await v.renderImage({ width: w, height: h, modes: [v.mode, 'reference'] });
    return { w, h, url: canvas.toDataURL('image/png') };
  });
  const both = PNG.sync.read(Buffer.from(pair.url.split(',')[1], 'base64'));
  const half = (k) => {
    const img = new PNG({ width: pair.w, height: pair.h });
    for (let y = 0; y < pair.h; y++) both.data.copy(img.data, 4 * y * pair.w, 4 * (y * 2 * pair.w + k * pair.w), 4 * (y * 2 * pair.w + k * pair.w + pair.w));
    return img;
  };
  const cmp = compareImages(half(0), half(1), { background: BACKGROUND });
  assert.ok(Math.abs(cmp.psnr - s.difference.psnr) < 1e-9, `compare ${cmp.psnr} vs pane ${s.difference.psnr}`);

  // the heat map: background outside the silhouettes, colour where DP and the reference differ
  const heat = await page.evaluate(() => window.diffpoints.viewer.difference.canvas.toDataURL('image/png'));
  const img = PNG.sync.read(Buffer.from(heat.split(',')[1], 'base64'));
  saveShot('difference', img);
  let bg = 0, hot = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    if (img.data[i] === BACKGROUND[0] && img.data[i + 1] === BACKGROUND[1] && img.data[i + 2] === BACKGROUND[2]) bg++;
    else if (img.data[i] > 60) hot++;
  }
  assert.ok(bg > 0.5 * img.width * img.height && hot > 50, `${bg} background, ${hot} hot pixels`);

  // the reference against itself: no error at all
  await page.evaluate(() => window.diffpoints.viewer.setMode('reference'));
  await page.waitForTimeout(200);
  await settle(page);
  const same = await page.evaluate(() => window.diffpoints.stats.difference);
  assert.equal(same.mode, 'reference');
  assert.equal(same.psnr, Infinity);
  assert.deepEqual(errors, []);
  await page.close();
});
