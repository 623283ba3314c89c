// The app in headless Chromium: the default scene streams from the server and is drawn
// while it arrives (the server here sends it slowly enough to see that), with the points
// and bytes received on screen; missing scenes and a missing WebGL2 give messages, never a
// blank canvas.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { startServer, launchBrowser, openPage, waitLoaded, snapshot, foreground, dpHeader, fmt, root } from './app_helpers.js';

// public/scenes/teapot.dp as scripts/make_default_scene.sh wrote it (simplified or not)
const DEFAULT_FILE = readFileSync(path.join(root, 'public', 'scenes', 'teapot.dp'));
const header = dpHeader(DEFAULT_FILE);
const mb = (b) => `${(b / (1 << 20)).toFixed(2)} MB`;
const kbOrMb = (b) => (b < 1 << 20 ? `${(b / 1024).toFixed(1)} KB` : mb(b));
const esc = (t) => t.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');
let srv, browser;

before(async () => {
  // the download lasts about 4 s, longer than the first frames take
  srv = await startServer({ slow: { '/public/scenes/teapot.dp': DEFAULT_FILE.length / 4 } });
  browser = await launchBrowser();
});

after(async () => {
  await browser?.close();
  await srv?.close();
});

test('the default scene streams and is drawn as its chunks arrive', async () => {
  const { page, errors } = await openPage(browser, srv.base);
  // while it streams: points and bytes received on screen
  const streaming = `streaming [\\d,]+ / ${fmt(header.dpCount)} DPs · [\\d.]+ [KM]?B / ${esc(kbOrMb(DEFAULT_FILE.length))}`;
  await page.waitForFunction((re) => new RegExp(re).test(document.getElementById('stats').textContent), streaming, { timeout: 60000 });
  const s = await waitLoaded(page);
  assert.equal(s.error, null);
  assert.equal(s.dpCount, header.dpCount);
  assert.equal(s.dps, header.dpCount);
  assert.equal(s.bytes, s.totalBytes);
  // the first frame came before the download ended, and more followed while it went on
  assert.ok(s.firstFrame, 'a frame was drawn while streaming');
  assert.ok(s.firstFrame.dps > 0 && s.firstFrame.dps < s.dpCount, `first frame: ${s.firstFrame.dps} DPs`);
  assert.ok(s.firstFrame.bytes < s.totalBytes, `first frame after ${s.firstFrame.bytes} of ${s.totalBytes} bytes`);
  assert.ok(s.streamDraws >= 2, `${s.streamDraws} frames while streaming`);
  assert.deepEqual(s.panes.map((p) => [p.mode, p.primitives]), [['dp', header.dpCount]]);
  assert.match(await page.textContent('#message'), new RegExp(`^teapot\\.dp: ${fmt(header.dpCount)} differential points`));
  assert.match(await page.textContent('#core-version'), /core \d+\.\d+\.\d+/);
  const stats = await page.textContent('#stats');
  assert.ok(stats.includes(`${fmt(header.dpCount)} DPs · ${kbOrMb(DEFAULT_FILE.length)} · ${(DEFAULT_FILE.length / header.dpCount).toFixed(2)} bytes/DP`), stats);
  assert.match(stats, /frame \d+ ms/);
  const img = await snapshot(page);
  assert.ok(foreground(img) > 0.05 * img.width * img.height, 'the teapot covers the view');
  assert.equal(await page.isEnabled('#share'), true);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a scene that is not on the server gives a message, not a blank canvas', async () => {
  const { page } = await openPage(browser, `${srv.base}?scene=${'0'.repeat(64)}`);
  await page.waitForSelector('#viewport-message.error', { timeout: 30000 });
  assert.match(await page.textContent('#viewport-message'), /HTTP 404/);
  assert.match(await page.textContent('#message'), /HTTP 404/);
  await page.close();
});

test('a malformed scene id and a malformed view are reported', async () => {
  const { page } = await openPage(browser, `${srv.base}?scene=../../etc#cam=1,2`);
  await page.waitForSelector('#viewport-message.error', { timeout: 30000 });
  assert.match(await page.textContent('#viewport-message'), /no valid scene/);
  const message = await page.textContent('#message');
  assert.match(message, /bad \?scene= parameter/);
  assert.match(message, /ignored malformed link parameters: cam$/);
  await page.close();
});

test('without WebGL2 the page says so', async () => {
  const init = () => {
    const get = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
      return kind === 'webgl2' ? null : get.call(this, kind, ...rest);
    };
  };
  const { page } = await openPage(browser, srv.base, { init });
  await page.waitForSelector('#viewport-message.error', { timeout: 30000 });
  assert.match(await page.textContent('#viewport-message'), /WebGL2 is not available/);
  await page.close();
});

test('cancelling the download keeps what arrived', async () => {
  const { page, errors } = await openPage(browser, srv.base);
  await page.waitForFunction(() => (window.diffpoints?.stats?.dps ?? 0) > 0, null, { timeout: 60000, polling: 50 });
  await page.click('#cancel');
  await page.waitForFunction(() => /cancelled/.test(document.getElementById('message').textContent), null, { timeout: 30000 });
  const m = /^teapot\.dp: cancelled; ([\d,]+) of ([\d,]+) DPs shown$/.exec(await page.textContent('#message'));
  assert.ok(m, await page.textContent('#message'));
  const shown = Number(m[1].replace(/,/g, ''));
  assert.ok(shown > 0 && shown < header.dpCount);
  assert.equal(m[2], fmt(header.dpCount));
  await page.waitForFunction(() => window.diffpoints.stats.idle, null, { timeout: 60000 });
  const s = await page.evaluate(() => window.diffpoints.stats);
  assert.equal(s.dps, shown);
  assert.equal(s.complete, true);
  assert.equal(s.streaming, false);
  assert.equal(await page.isHidden('#status'), true);
  assert.equal(await page.isDisabled('#share'), true, 'a partial scene is not shared');
  assert.deepEqual(errors, []);
  await page.close();
});
