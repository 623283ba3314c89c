// High-resolution snapshots (web/app/snapshot.js, Viewer.renderImage): a 4× PNG is four
// times the view's size and carries the scene, the view and the build parameters as tEXt
// chunks; rendered in tiles it is the image rendered whole; a chosen width and the overlay
// do what they say. And share uploads a 1200×630 thumbnail that the link's page names.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { PNG } from 'pngjs';
import { readTextChunks } from '../format/png_chunks.js';
import { decodeHash } from '../web/app/url_state.js';
import { startServer, launchBrowser, openPage, waitLoaded, foreground, meanAbsDiff, saveShot } from './app_helpers.js';

let srv, browser, page, errors;

before(async () => {
  srv = await startServer();
  browser = await launchBrowser();
  ({ page, errors } = await openPage(browser, srv.base));
  await waitLoaded(page);
});

after(async () => {
  await browser?.close();
  await srv?.close();
});

async function shoot(opts) {
  const r = await page.evaluate((o) => window.diffpoints.snapshotPNG(o), opts);
  const bytes = Buffer.from(r.bytes, 'base64');
  return { ...r, bytes, img: PNG.sync.read(bytes), text: readTextChunks(bytes) };
}

const viewSize = () => page.evaluate(() => { const c = document.querySelector('#viewport canvas'); return [c.clientWidth, c.clientHeight]; });

test('a 4× snapshot: four times the view, with the scene, view and build as text chunks', async () => {
  const [w, h] = await viewSize();
  const s = await shoot({ scale: 4 });
  assert.deepEqual([s.img.width, s.img.height], [4 * w, 4 * h]);
  assert.ok(foreground(s.img) > 0.05 * s.img.width * s.img.height, 'the teapot is in it');
  const scene = JSON.parse(s.text['diffpoints:scene']);
  const stats = await page.evaluate(() => window.diffpoints.stats);
  assert.equal(scene.name, 'teapot.dp');
  assert.equal(scene.dpCount, stats.dpCount);
  assert.equal(scene.source, 'parametric');
  const view = decodeHash(s.text['diffpoints:view']);
  const state = await page.evaluate(() => window.diffpoints.viewState());
  assert.deepEqual(view.ignored, []);
  assert.equal(view.state.mode, 'dp');
  assert.equal(view.state.up, state.up);
  assert.ok(view.state.camera.position.every((x, i) => Math.abs(x - state.camera.position[i]) < 1e-5));
  const build = JSON.parse(s.text['diffpoints:build']);
  assert.ok(Math.abs(build.eps - 0.02) < 1e-6 && build.grid > 1 && build.encoding === 'compressed', s.text['diffpoints:build']);
  assert.deepEqual(JSON.parse(s.text['diffpoints:image']), { width: 4 * w, height: 4 * h, scale: 4, panes: 1, tiles: 1, tile: [4 * w, 4 * h], overlay: false });
  assert.match(s.text.Software, /^diffpoints \(core \d+\.\d+\.\d+\)$/);
});

test('rendered in tiles, the snapshot is the snapshot rendered whole', async () => {
  const whole = await shoot({ scale: 2 });
  const tiled = await shoot({ scale: 2, maxTile: 256 });
  assert.ok(tiled.tiles >= 4, `${tiled.tiles} tiles`);
  assert.deepEqual([tiled.img.width, tiled.img.height], [whole.img.width, whole.img.height]);
  let differ = 0;
  for (let i = 0; i < whole.img.data.length; i += 4) if (whole.img.data.readUInt32LE(i) !== tiled.img.data.readUInt32LE(i)) differ++;
  saveShot('snapshot-tiled', tiled.img);
  // the same rasterisation up to rounding in the offset frusta: a few edge pixels at most
  assert.ok(differ < 1e-3 * whole.img.width * whole.img.height, `${differ} pixels differ`);
  assert.ok(meanAbsDiff(whole.img, tiled.img) < 0.1);
  // and the screen is given back: the canvas at its size, redrawn
  const [w, h] = await viewSize();
  assert.deepEqual(await page.evaluate(() => { const c = document.querySelector('#viewport canvas'); return [c.width, c.height]; }), [w, h]);
});

test('a chosen width, the 8192-px limit, and the overlay', async () => {
  const [w, h] = await viewSize();
  const s = await shoot({ width: 1000 });
  assert.equal(s.img.width, 1000);
  assert.equal(s.img.height, Math.floor((h * 1000) / w));
  const big = await page.evaluate(() => window.diffpoints.snapshotPNG({ width: 9000 }).catch((e) => e.message));
  assert.match(big, /from 16 to 8192, not 9000/);
  const plain = await shoot({ scale: 1 });
  const over = await shoot({ scale: 1, overlay: true });
  assert.equal(JSON.parse(over.text['diffpoints:image']).overlay, true);
  // the caption sits top left; the rest of the image is the same
  let inCaption = 0, elsewhere = 0;
  for (let y = 0; y < plain.img.height; y++) {
    for (let x = 0; x < plain.img.width; x++) {
      const i = 4 * (y * plain.img.width + x);
      if (plain.img.data.readUInt32LE(i) === over.img.data.readUInt32LE(i)) continue;
      if (y < 40 && x < 400) inCaption++; else elsewhere++;
    }
  }
  assert.ok(inCaption > 200, `${inCaption} caption pixels`);
  assert.equal(elsewhere, 0);
  assert.deepEqual(errors, []);
});

test('share uploads a 1200×630 thumbnail, and the link\'s page names it as og:image', async () => {
  await page.click('#share');
  await page.waitForFunction(() => window.diffpoints.stats.lastShare?.thumbnail || window.diffpoints.stats.lastShare?.thumbnailError, null, { timeout: 60000 });
  const share = await page.evaluate(() => window.diffpoints.stats.lastShare);
  assert.equal(share.thumbnailError, undefined);
  assert.equal(share.thumbnail.thumbnail, `/scenes/${share.id}.png`);
  const res = await fetch(new URL(share.thumbnail.thumbnail, srv.base));
  assert.equal(res.status, 200);
  const bytes = Buffer.from(await res.arrayBuffer());
  const img = PNG.sync.read(bytes);
  assert.deepEqual([img.width, img.height], [1200, 630]);
  saveShot('share-thumbnail', img);
  assert.ok(foreground(img) > 0.03 * 1200 * 630, 'the model is in the thumbnail');
  assert.equal(JSON.parse(readTextChunks(bytes)['diffpoints:scene']).dpCount, (await page.evaluate(() => window.diffpoints.stats)).dpCount);
  const html = await (await fetch(share.link)).text();
  assert.ok(html.includes(`<meta property="og:image" content="${new URL(`/scenes/${share.id}.png`, srv.base).href}">`), 'og:image in the shared page');
  assert.deepEqual(errors, []);
});
