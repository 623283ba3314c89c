// Extreme scenes and links in the app (issue 13, defect 4): files whose values reach
// ±3.4e38 or whose frames are zero are refused with the reason, never drawn blank as a
// success; a valid file the 32-bit renderer cannot show says so; a link camera at 1e308
// or on its own target is refused like any malformed link parameter, and the scene is
// drawn from the default view.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { encodeDP } from './dp_encoder.js';
import { sphereDPs } from '../web/render/analytic.js';
import { usableCamera, MAX_CAMERA_COORDINATE } from '../web/app/url_state.js';
import { undrawableReason } from '../web/render/drawable_range.js';
import { startServer, launchBrowser, openPage, waitLoaded, snapshot, foreground, dropFile } from './app_helpers.js';

let srv, browser, sphereDP;

before(async () => {
  srv = await startServer();
  browser = await launchBrowser();
  sphereDP = Buffer.from(encodeDP(sphereDPs({ count: 2000 }).dps));
});

after(async () => {
  await browser?.close();
  await srv?.close();
});

// The sphere's DPs with `edit` applied to them.
function sphereWith(edit) {
  const { dps } = sphereDPs({ count: 2000 });
  edit(dps);
  return Buffer.from(encodeDP(dps));
}

const messageOf = (page) => page.textContent('#message');

async function dropAndWait(page, name, bytes) {
  await dropFile(page, name, bytes);
  await page.waitForFunction((n) => document.getElementById('message').textContent.includes(n), name, { timeout: 60000, polling: 100 });
  await page.waitForFunction(() => window.diffpoints.stats.idle, null, { timeout: 60000, polling: 100 });
}

test('a link camera must be usable by 32-bit floats', () => {
  assert.equal(usableCamera([1e308, 1e308, 1e308, 0, 0, 0]), false);
  assert.equal(usableCamera([MAX_CAMERA_COORDINATE * 2, 0, 0, 0, 0, 0]), false);
  assert.equal(usableCamera([1, 2, 3, 1, 2, 3]), false);
  assert.equal(usableCamera([1, 2, 3, 1, 2, 3 + 1e-9]), false); // equal as floats
  assert.equal(usableCamera([0, 0, 0, 0, 0, 0]), false);
  assert.equal(usableCamera([0, 0, 5, 0, 0, 0]), true);
  assert.equal(usableCamera([1e6, 0, 0, 1e6 - 10, 0, 0]), true);
});

test('valid files beyond what the renderer can draw are named as such', () => {
  const h = (lo, hi) => ({ bboxMin: lo, bboxMax: hi, diagonal: Math.hypot(...hi.map((x, i) => x - lo[i])) });
  assert.equal(undrawableReason(h([-1, -1, -1], [1, 1, 1])), null);
  assert.match(undrawableReason(h([1e30, 0, 0], [1.1e30, 1, 1])), /reach 1\.10e\+30, beyond/);
  assert.match(undrawableReason(h([0, 0, 0], [1e-20, 0, 0])), /1\.00e-20 across/);
});

for (const [name, edit, reason] of [
  ['zero-frames.dp', (d) => { d.u.fill(0); d.v.fill(0); d.n.fill(0); }, /DP 0: degenerate frame/],
  ['huge-frames.dp', (d) => { d.u.fill(3.4e38); d.v.fill(-3.4e38); }, /DP 0: degenerate frame/],
  ['huge-positions.dp', (d) => { d.position.set([-3.4e38, -3.4e38, -3.4e38], 0); d.position.set([3.4e38, 3.4e38, 3.4e38], 3); },
    /diagonal overflows a 32-bit float/],
  ['huge-extents.dp', (d) => { d.sized = new Uint8Array(d.count).fill(1); d.a = new Float32Array(d.count).fill(3.4e38); d.b = d.a; },
    /rectangle half-extent outside/],
  ['far-away.dp', (d) => { for (let i = 0; i < d.position.length; i++) d.position[i] = 1e30 + d.position[i] * 1e24; },
    /cannot be shown: its coordinates reach 1\.00e\+30/],
]) {
  test(`${name} is refused with its reason, not drawn blank as a success`, async () => {
    const { page, errors } = await openPage(browser, srv.base, { defaultScene: sphereDP });
    await waitLoaded(page);
    await dropAndWait(page, name, sphereWith(edit));
    const message = await messageOf(page);
    assert.match(message, reason, message);
    assert.doesNotMatch(message, /differential points/, message);
    assert.equal(await page.evaluate(() => window.diffpoints.stats.error !== null), true, 'the message is an error');
    assert.deepEqual(errors, []);
    await page.close();
  });
}

for (const cam of ['1e308,1e308,1e308,0,0,0', '0.5,0.5,2,0.5,0.5,2', '0.5,0.5,2,0.5,0.5,2.00000000001']) {
  test(`#cam=${cam} is refused as a malformed link parameter and the scene is drawn`, async () => {
    const { page } = await openPage(browser, `${srv.base}#cam=${cam}`, { defaultScene: sphereDP });
    // the link's note is an error from the start: wait for the load itself
    await page.waitForFunction(() => window.diffpoints?.stats?.loads >= 1 && window.diffpoints.stats.idle, null, { timeout: 60000, polling: 100 });
    assert.match(await messageOf(page), /differential points.*; ignored malformed link parameters: cam$/);
    assert.ok(foreground(await snapshot(page)) > 1000, 'the sphere is drawn from the default view');
    await page.close();
  });
}
