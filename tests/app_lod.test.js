// A version-2 scene (a DP hierarchy) in the page, downloaded slowly: the whole model shows
// early at a coarse level, no frame has a hole (a pixel of the finished model's silhouette
// left background), and the DP budget caps what is drawn.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { readFileSync } from 'node:fs';
import { appFixture, foreground, holesIn, innerMask, models, openPage, saveShot, snapshot, waitLoaded } from './app_helpers.js';
import { run, tempDir } from './cli_helpers.js';
import { decodeHierarchy } from '../format/dp_hierarchy_decoder.js';

const out = path.join(tempDir(), 'teapot3.dp');
const built = run(['build', path.join(models, 'teapot.bpt'), '-o', out, '--levels', '3', '--grid', '16']);
assert.equal(built.code, 0, built.stderr);
const file = readFileSync(out);
const { header } = decodeHierarchy(file);
const PER_SECOND = Math.ceil(file.length / 12); // about 12 s for the whole file

const f = appFixture({ slow: { '/public/scenes/teapot.dp': { perSecond: PER_SECOND, body: file } } });

test('a slow version-2 download: the whole model early, no hole at any sampled moment', async () => {
  const { page, errors } = await openPage(f.browser, null);
  const samples = [];
  await page.goto(f.srv.base);
  for (let t = 0; t < 200; t++) {
    const s = await page.evaluate(() => window.diffpoints?.stats);
    // from the first frame that draws anything (nothing is drawn before the whole coarsest level)
    if (s?.lod?.drawn > 0) samples.push({ stats: s, img: await snapshot(page) });
    if (s?.loads >= 1 && s.idle) break;
    await page.waitForTimeout(150);
  }
  const done = await waitLoaded(page);
  const final = await snapshot(page);
  saveShot('lod_final', final);
  assert.deepEqual(errors, []);
  assert.equal(done.lod.nodesLoaded, header.nodes.length);
  assert.deepEqual(done.lod.levels, [0]);
  const mask = innerMask(final, 2);
  const area = mask.reduce((s, x) => s + x, 0);
  assert.ok(area > 5000, `the finished model covers ${area} pixels`);
  const early = samples.filter((s) => s.stats.lod.bytesLoaded < 0.5 * file.length);
  assert.ok(samples[0].stats.lod.bytesLoaded <= 0.25 * file.length, `first frame after ${samples[0].stats.lod.bytesLoaded} of ${file.length} bytes`);
  assert.deepEqual(samples[0].stats.lod.levels, [2], 'the first frame is the coarsest level');
  assert.ok(early.length >= 2, `${early.length} samples before half the bytes`);
  for (const [k, s] of samples.entries()) {
    const h = holesIn(s.img, mask);
    saveShot(`lod_${k}`, s.img);
    assert.equal(h, 0, `${h} holes after ${s.stats.lod.bytesLoaded} of ${file.length} bytes (levels ${s.stats.lod.levels})`);
  }
  await page.close();
});

test('the DP budget (from the link) caps what is drawn at every moment', async () => {
  const floor = header.nodes.reduce((s, n) => s + (n.level === 2 ? n.dpCount : 0), 0);
  const budget = floor + 500;
  const { page, errors } = await openPage(f.browser, `${f.srv.base}#budget=${budget}`);
  const seen = [];
  for (let t = 0; t < 200; t++) {
    const s = await page.evaluate(() => window.diffpoints?.stats);
    if (s?.lod) seen.push(s);
    if (s?.loads >= 1 && s.idle) break;
    await page.waitForTimeout(100);
  }
  const done = await waitLoaded(page);
  assert.deepEqual(errors, []);
  assert.ok(seen.length > 3);
  for (const s of [...seen, done]) {
    assert.equal(s.lod.budget, budget);
    assert.ok(s.lod.drawn <= budget, `${s.lod.drawn} DPs drawn, budget ${budget}`);
    for (const p of s.panes) assert.ok(p.primitives <= budget, `${p.primitives} primitives`);
  }
  assert.equal(done.lod.nodesLoaded, header.nodes.length);
  assert.equal(done.lod.limited, true);
  assert.ok(done.lod.levels.includes(1) || done.lod.levels.includes(2), String(done.lod.levels));
  assert.match(await page.textContent('#stats'), new RegExp(`budget ${budget.toLocaleString('en-US')} \\(reached\\)`));
  await page.close();
});

// A shared scene whose plain download stops after the coarsest level: the rest comes by Range
// in the view's order, or, where the server refuses the ranges, an error and the coarse level.
async function sharedScene(refuseRanges) {
  const res = await fetch(`${f.srv.base}api/scenes`, { method: 'POST', body: file });
  const answer = await res.text();
  assert.ok(res.ok, answer);
  const { id } = JSON.parse(answer);
  const coarseEnd = header.nodes.filter((n) => n.level === 2).reduce((e, n) => n.offset + n.bytes, 0);
  const { page, errors } = await openPage(f.browser, null);
  const ranges = [];
  await page.route('**/scenes/*.dp', async (route) => {
    const range = route.request().headers().range;
    if (range) {
      ranges.push(range);
      if (refuseRanges) return route.fulfill({ status: 416, body: 'range not satisfiable\n', headers: { 'Content-Range': `bytes */${file.length}` } });
      return route.continue();
    }
    return route.fulfill({ status: 200, contentType: 'application/octet-stream', body: file.subarray(0, coarseEnd) });
  });
  await page.goto(`${f.srv.base}?scene=${id}`);
  await waitLoaded(page);
  await page.waitForFunction(() => window.diffpoints.stats.idle && window.diffpoints.stats.lod?.wanted !== undefined, null, { timeout: 60000 });
  return { page, errors, ranges };
}

test('a shared version-2 scene cut short: the missing nodes come by HTTP Range, coarse and near first', async () => {
  const { page, errors, ranges } = await sharedScene(false);
  await page.waitForFunction((n) => window.diffpoints.stats.lod.nodesLoaded === n && window.diffpoints.stats.idle, header.nodes.length, { timeout: 60000 });
  const s = await page.evaluate(() => window.diffpoints.stats);
  assert.deepEqual(errors, []);
  assert.ok(ranges.length >= 2, `${ranges.length} range requests`);
  assert.deepEqual(s.lod.levels, [0]);
  // the first range asked for is a level-1 node: coarse before fine
  const start = Number(/bytes=(\d+)-/.exec(ranges[0])[1]);
  assert.equal(header.nodes.find((n) => n.offset === start)?.level, 1);
  await page.close();
});

test('a range the server cannot satisfy: an error, and the coarse level stays on screen', async () => {
  const { page, ranges } = await sharedScene(true);
  // the error log, not the message line: the download's own end may speak after it
  await page.waitForFunction(() => window.diffpoints.stats.errors.some((e) => /could not fetch nodes/.test(e)), null, { timeout: 60000 });
  const s = await page.evaluate(() => window.diffpoints.stats);
  assert.ok(ranges.length >= 1);
  assert.ok(s.errors.some((e) => /HTTP 416.*the coarser level stays on screen/.test(e)), s.errors.join('\n'));
  assert.deepEqual(s.lod.levels, [2]);
  assert.ok(s.lod.drawn > 0);
  const img = await snapshot(page);
  assert.ok(foreground(img) > 5000, 'the coarse model is drawn');
  await page.close();
});
