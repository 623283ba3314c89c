// The app on a phone (app.css "Narrow screens", app/layout.js): from 320 to 430 px wide no
// element's box leaves the viewport and nothing scrolls sideways, with the menu and the
// panel closed or open; the canvas follows the device pixel ratio; and the camera answers
// touch sent through CDP Input.dispatchTouchEvent as a phone sends it: one finger orbits,
// a pinch zooms, two fingers moving together pan, and a double tap re-frames the model.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { appFixture, startServer, waitLoaded, root } from './app_helpers.js';

const app = appFixture();

async function openPhone(width, height = 844) {
  const context = await app.browser.newContext({ viewport: { width, height }, deviceScaleFactor: 2, hasTouch: true, isMobile: true });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  await page.goto(app.srv.base);
  await waitLoaded(page);
  return { context, page, errors };
}

// Every rendered element, with the part of its box its clipping ancestors leave visible;
// the offenders: visible parts outside the viewport.
function boxesOutside(page) {
  return page.evaluate(() => {
    const W = document.documentElement.clientWidth, H = document.documentElement.clientHeight;
    const out = [];
    for (const el of document.querySelectorAll('body *')) {
      const cs = getComputedStyle(el);
      if (cs.display === 'none' || cs.visibility === 'hidden' || el.closest('[hidden]')) continue;
      const r = el.getBoundingClientRect();
      if (r.width === 0 || r.height === 0) continue;
      let [x0, y0, x1, y1] = [r.left, r.top, r.right, r.bottom];
      for (let a = el.parentElement; a && a !== document.body; a = a.parentElement) {
        if (getComputedStyle(a).overflow === 'visible') continue;
        const c = a.getBoundingClientRect();
        [x0, y0, x1, y1] = [Math.max(x0, c.left), Math.max(y0, c.top), Math.min(x1, c.right), Math.min(y1, c.bottom)];
      }
      if (x1 <= x0 || y1 <= y0) continue; // clipped away (a scrolled-off part of the panel)
      if (x0 < -0.5 || y0 < -0.5 || x1 > W + 0.5 || y1 > H + 0.5) {
        out.push(`${el.tagName.toLowerCase()}${el.id ? `#${el.id}` : ''}.${el.className} [${x0.toFixed(0)},${y0.toFixed(0)} – ${x1.toFixed(0)},${y1.toFixed(0)}] in ${W}x${H}`);
      }
    }
    return { out, scrollWidth: document.documentElement.scrollWidth, W };
  });
}

const rect = (page, sel) => page.locator(sel).boundingBox();
const overlap = (a, b) => a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;

for (const width of [320, 390, 430]) {
  test(`at ${width} px nothing leaves the viewport, with the menu and the panel closed or open`, async () => {
    const { context, page, errors } = await openPhone(width);
    const check = async (what) => {
      const r = await boxesOutside(page);
      assert.equal(r.scrollWidth, r.W, `${what}: the page scrolls sideways`);
      assert.deepEqual(r.out, [], `${what}: boxes outside the viewport`);
    };
    await check('closed');
    const header = await rect(page, 'header');
    assert.ok(header.height < 60, `one header row (${header.height} px)`);
    assert.equal(await page.isVisible('#share'), false, 'the actions wait in the menu');
    // the message spans the width instead of wrapping a word a line
    const message = await rect(page, '#message');
    assert.ok(message.width > 0.9 * (width - 20) && message.height < 70, `message box ${JSON.stringify(message)}`);
    // the closed panel is a bar at the bottom, under the view, not over the header
    const sheet = await rect(page, '#panel-container');
    const view = await rect(page, '#viewport');
    assert.ok(!overlap(sheet, header) && !overlap(sheet, view), `sheet ${JSON.stringify(sheet)}, view ${JSON.stringify(view)}`);
    assert.ok(Math.abs(sheet.y + sheet.height - 844) < 1 && sheet.width === width);
    // the canvas at the device pixel ratio (2)
    const canvas = await page.evaluate(() => { const c = document.querySelector('#viewport canvas'); return { w: c.width, h: c.height, cw: c.clientWidth, ch: c.clientHeight }; });
    assert.deepEqual([canvas.w, canvas.h], [2 * canvas.cw, 2 * canvas.ch]);

    await page.click('#menu-button');
    await check('menu open');
    for (const id of ['download-dp', 'download-png', 'share']) assert.equal(await page.isVisible(`#${id}`), true, `#${id} in the open menu`);
    await page.click('#menu-button');
    assert.equal(await page.isVisible('#share'), false, 'the menu closes again');

    await page.click('#panel > .lil-title');
    await page.waitForTimeout(400); // lil-gui's opening transition
    await check('panel open');
    const open = await rect(page, '#panel-container');
    const view2 = await rect(page, '#viewport');
    assert.ok(open.height > 200 && open.height <= 0.56 * (844 - header.height), `open sheet ${open.height} px`);
    assert.ok(!overlap(open, view2), 'the view ends above the open sheet');
    assert.deepEqual(errors, []);
    await context.close();
  });
}

test('at 320 px, while the scene streams, the progress spans the width inside the viewport', async () => {
  const size = readFileSync(path.join(root, 'public', 'scenes', 'teapot.dp')).length;
  const slow = await startServer({ slow: { '/public/scenes/teapot.dp': size / 6 } }); // ~6 s
  const context = await app.browser.newContext({ viewport: { width: 320, height: 640 }, deviceScaleFactor: 2, hasTouch: true, isMobile: true });
  const page = await context.newPage();
  await page.goto(slow.base);
  await page.waitForFunction(() => (window.diffpoints?.stats?.dps ?? 0) > 0 && window.diffpoints.stats.streaming, null, { timeout: 60000, polling: 50 });
  const r = await boxesOutside(page);
  assert.equal(r.scrollWidth, r.W);
  assert.deepEqual(r.out, []);
  const status = await rect(page, '#status');
  assert.ok(status.width > 0.9 * 300, `status box ${JSON.stringify(status)}`);
  const progress = await rect(page, '#progress');
  assert.ok(progress.width > 0.5 * status.width, `progress bar ${progress.width} px`);
  await context.close();
  await slow.close();
});

test('at 320 px the share box fits, its link across the width', async () => {
  const { context, page, errors } = await openPhone(320, 640);
  await page.click('#menu-button');
  await page.click('#share');
  await page.waitForSelector('#share-box:not([hidden])', { timeout: 30000 });
  await page.waitForFunction(() => window.diffpoints.stats.lastShare?.thumbnail || window.diffpoints.stats.lastShare?.thumbnailError, null, { timeout: 60000 });
  const r = await boxesOutside(page);
  assert.equal(r.scrollWidth, r.W);
  assert.deepEqual(r.out, []);
  const url = await rect(page, '#share-url');
  assert.ok(url.width > 250, `link field ${url.width} px`);
  assert.equal(await page.isVisible('#share'), false, 'the menu closed after the choice');
  assert.deepEqual(errors, []);
  await context.close();
});

test('on a desktop the actions stay in the header and the canvas at 1 CSS pixel', async () => {
  const page = await app.browser.newPage({ viewport: { width: 1280, height: 720 } });
  await page.goto(app.srv.base);
  await waitLoaded(page);
  assert.equal(await page.isVisible('#menu-button'), false);
  const header = await rect(page, 'header');
  for (const id of ['download-dp', 'download-png', 'share']) {
    const b = await rect(page, `#${id}`);
    assert.ok(b.y >= header.y && b.y + b.height <= header.y + header.height && b.x + b.width <= 1280, `#${id} in the header`);
  }
  const canvas = await page.evaluate(() => { const c = document.querySelector('#viewport canvas'); return [c.width, c.height, c.clientWidth, c.clientHeight]; });
  assert.deepEqual(canvas.slice(0, 2), canvas.slice(2));
  await page.close();
});

// --- touch ---------------------------------------------------------------------------------

const camera = (page) => page.evaluate(() => {
  const v = window.diffpoints.viewer;
  const p = v.camera.position.toArray(), t = v.controls.target.toArray();
  return { p, t, dist: Math.hypot(p[0] - t[0], p[1] - t[1], p[2] - t[2]), center: v.scene.center, fit: v.orbit.fitDistance() * v.scene.radius };
});
const sub = (a, b) => a.map((x, i) => x - b[i]);
const len = (a) => Math.hypot(...a);

/** Sends a gesture: fingers[k] is a list of points (x, y) one finger passes, all of one length. */
async function touch(cdp, fingers) {
  const at = (i) => fingers.map((f, id) => ({ x: f[i][0], y: f[i][1], id }));
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(0) });
  for (let i = 1; i < fingers[0].length; i++) await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(i) });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
}
const line = (x0, y0, x1, y1, n = 8) => Array.from({ length: n + 1 }, (_, i) => [x0 + ((x1 - x0) * i) / n, y0 + ((y1 - y0) * i) / n]);

test('touch: one finger orbits, a pinch zooms, two fingers pan, a double tap re-frames', async () => {
  const { context, page, errors } = await openPhone(390);
  const cdp = await context.newCDPSession(page);
  const v = await rect(page, '#viewport');
  const cx = v.x + v.width / 2, cy = v.y + v.height / 2;

  const c0 = await camera(page);
  await touch(cdp, [line(cx - 60, cy, cx + 60, cy + 30)]);
  const c1 = await camera(page);
  assert.ok(len(sub(c1.p, c0.p)) > 0.05 * c0.dist, `one finger moved the camera (${len(sub(c1.p, c0.p))})`);
  assert.ok(len(sub(c1.t, c0.t)) < 1e-9, 'an orbit keeps the target');
  assert.ok(Math.abs(c1.dist - c0.dist) < 1e-6 * c0.dist, 'an orbit keeps the distance');

  await touch(cdp, [line(cx - 30, cy, cx - 120, cy), line(cx + 30, cy, cx + 120, cy)]);
  const c2 = await camera(page);
  assert.ok(c2.dist < 0.8 * c1.dist, `fingers apart zoom in: ${c1.dist.toFixed(3)} → ${c2.dist.toFixed(3)}`);

  await touch(cdp, [line(cx - 40, cy, cx - 40, cy + 120), line(cx + 40, cy, cx + 40, cy + 120)]);
  const c3 = await camera(page);
  assert.ok(len(sub(c3.t, c2.t)) > 0.05 * c2.dist, `two fingers together pan: target moved ${len(sub(c3.t, c2.t))}`);
  assert.ok(Math.abs(c3.dist - c2.dist) < 0.05 * c2.dist, 'a pan barely zooms');

  // a double tap: the target back at the centre, the model fitting the view, the direction kept
  // (with timestamps: the page sees taps 30 ms long, 100 ms apart, however slow CDP is)
  const t0 = Date.now() / 1000;
  for (const t of [t0, t0 + 0.1]) {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: cx, y: cy, id: 0 }], timestamp: t });
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [], timestamp: t + 0.03 });
  }
  const c4 = await camera(page);
  assert.ok(len(sub(c4.t, c4.center)) < 1e-6 * c4.fit, `re-framed on the centre: ${c4.t} vs ${c4.center}`);
  assert.ok(Math.abs(c4.dist - c4.fit) < 1e-6 * c4.fit, `at the fitting distance ${c4.fit}: ${c4.dist}`);
  const d3 = sub(c3.p, c3.t), d4 = sub(c4.p, c4.t);
  assert.ok(d3.reduce((s, x, i) => s + x * d4[i], 0) / (len(d3) * len(d4)) > 1 - 1e-9, 'seen from the same side');
  await page.waitForFunction(() => window.diffpoints.stats.idle, null, { timeout: 60000, polling: 100 });
  assert.deepEqual(errors, []);
  await context.close();
});
