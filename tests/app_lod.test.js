// A version-2 scene (a DP hierarchy) in the page, downloaded slowly: the whole model shows
// early at a coarse level, no frame has a hole (a pixel of the finished model's silhouette
// left background), and the DP budget caps what is drawn.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { readFileSync } from 'node:fs';
import { appFixture, foregroundMask, models, openPage, saveShot, snapshot, waitLoaded } from './app_helpers.js';
import { run, tempDir } from './cli_helpers.js';
import { decodeHierarchy } from '../format/dp_hierarchy_decoder.js';

const out = path.join(tempDir(), 'teapot3.dp');
const built = run(['build', path.join(models, 'teapot.bpt'), '-o', out, '--levels', '3', '--grid', '16']);
assert.equal(built.code, 0, built.stderr);
const file = readFileSync(out);
const { header } = decodeHierarchy(file);
const PER_SECOND = Math.ceil(file.length / 12); // about 12 s for the whole file

const f = appFixture({ slow: { '/public/scenes/teapot.dp': { perSecond: PER_SECOND, body: file } } });

// The finished frame's foreground, eroded by `margin` pixels: where every frame must draw.
function inner(img, margin) {
  const { width, height } = img;
  const fg = foregroundMask(img);
  const out = new Uint8Array(width * height);
  for (let y = margin; y < height - margin; y++) {
    for (let x = margin; x < width - margin; x++) {
      let all = 1;
      for (let dy = -margin; dy <= margin && all; dy++) for (let dx = -margin; dx <= margin; dx++) if (!fg[(y + dy) * width + x + dx]) { all = 0; break; }
      out[y * width + x] = all;
    }
  }
  return out;
}

// Pixels of `mask` that img leaves background.
function holes(img, mask) {
  const fg = foregroundMask(img);
  let n = 0;
  for (let i = 0; i < mask.length; i++) if (mask[i] && !fg[i]) n++;
  return n;
}

test('a slow version-2 download: the whole model early, no hole at any sampled moment', async () => {
  const { page, errors } = await openPage(f.browser, null);
  const samples = [];
  await page.goto(f.srv.base);
  for (let t = 0; t < 200; t++) {
    const s = await page.evaluate(() => window.diffpoints?.stats);
    if (s?.lod?.nodesLoaded > 0) samples.push({ stats: s, img: await snapshot(page) });
    if (s?.loads >= 1 && s.idle) break;
    await page.waitForTimeout(150);
  }
  const done = await waitLoaded(page);
  const final = await snapshot(page);
  saveShot('lod_final', final);
  assert.deepEqual(errors, []);
  assert.equal(done.lod.nodesLoaded, header.nodes.length);
  assert.deepEqual(done.lod.levels, [0]);
  const mask = inner(final, 2);
  const area = mask.reduce((s, x) => s + x, 0);
  assert.ok(area > 5000, `the finished model covers ${area} pixels`);
  const early = samples.filter((s) => s.stats.lod.bytesLoaded < 0.5 * file.length);
  assert.ok(early.length >= 2, `${early.length} samples before half the bytes`);
  for (const [k, s] of samples.entries()) {
    const h = holes(s.img, mask);
    saveShot(`lod_${k}`, s.img);
    assert.equal(h, 0, `${h} holes after ${s.stats.lod.bytesLoaded} of ${file.length} bytes (levels ${s.stats.lod.levels})`);
  }
  await page.close();
});
