// Share: the app uploads its .dp (POST /api/scenes) and shows a link with the camera,
// lights and mode in it; opening the link in a new page streams the scene from
// /scenes/<id>.dp and shows it the same way: the same view state, a near-identical image.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import {
  startServer, launchBrowser, openPage, waitLoaded, snapshot, foreground, meanAbsDiff, buildDP, models, saveShot,
} from './app_helpers.js';

let srv, browser, spotDP;

before(async () => {
  srv = await startServer();
  browser = await launchBrowser();
  spotDP = await buildDP(path.join(models, 'spot.obj'));
});

after(async () => {
  await browser?.close();
  await srv?.close();
});

const controller = (page, name) => page.locator('#panel .lil-controller', { has: page.locator('.lil-name', { hasText: new RegExp(`^${name}$`) }) });

async function settle(page) {
  await page.waitForTimeout(150);
  await page.waitForFunction(() => window.diffpoints.stats.idle, null, { timeout: 60000, polling: 100 });
}

test('a shared link opens the same scene with the same camera, lights and mode', async (t) => {
  const { page, errors } = await openPage(browser, srv.base, { defaultScene: spotDP });
  await waitLoaded(page);

  // orbit with the mouse, pick a mode and change the lights in the panel
  const box = await page.locator('#viewport').boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  await page.mouse.move(cx + 90, cy + 35, { steps: 6 });
  await page.mouse.up();
  await page.mouse.move(cx, cy);
  await page.mouse.wheel(0, -120);
  await controller(page, 'render mode').locator('select').selectOption({ label: 'DP exact (eq. 11)' });
  await controller(page, 'count').locator('input').fill('1');
  await controller(page, 'count').locator('input').press('Enter');
  await controller(page, 'shininess').locator('input').fill('12');
  await controller(page, 'shininess').locator('input').press('Enter');
  await settle(page);
  const state1 = await page.evaluate(() => window.diffpoints.viewState());
  assert.equal(state1.mode, 'dp-exact');
  assert.equal(state1.lights.length, 1);
  assert.equal(state1.shininess, 12);
  const moved = await page.evaluate(() => {
    const v = window.diffpoints.viewer;
    const p = v.camera.position.clone();
    v.resetCamera();
    const d = p.distanceTo(v.camera.position);
    v.camera.position.copy(p);
    v.camera.lookAt(v.controls.target);
    v.controls.update();
    return d;
  });
  assert.ok(moved > 1e-3, 'the mouse moved the camera');
  await settle(page);
  const img1 = await snapshot(page);
  saveShot('share-before', img1);

  // the download buttons: the .dp as loaded, a PNG of the view
  const [dp] = await Promise.all([page.waitForEvent('download'), page.click('#download-dp')]);
  assert.equal(dp.suggestedFilename(), 'teapot.dp'); // the default scene's name (spot's bytes here)
  assert.ok(readFileSync(await dp.path()).equals(spotDP), 'the downloaded .dp is the scene');
  const [png] = await Promise.all([page.waitForEvent('download'), page.click('#download-png')]);
  assert.equal(png.suggestedFilename(), 'teapot-dp-exact.png');
  const shot = PNG.sync.read(readFileSync(await png.path()));
  assert.equal(meanAbsDiff(shot, img1), 0);

  await page.click('#share');
  await page.waitForSelector('#share-box:not([hidden])', { timeout: 30000 });
  const link = await page.inputValue('#share-url');
  assert.match(link, new RegExp(`^${srv.base.replace(/[.]/g, '\\.')}\\?scene=[0-9a-f]{64}#`));
  for (const key of ['mode=dp-exact', 'cam=', 'lights=', 'shin=12', 'up=y']) assert.ok(link.includes(key), `${key} in ${link}`);
  const { id, scene } = await page.evaluate(() => window.diffpoints.stats.lastShare);
  const stored = Buffer.from(await (await fetch(new URL(scene, srv.base))).arrayBuffer());
  assert.ok(stored.equals(spotDP), 'the server holds the uploaded .dp');

  const other = await openPage(browser, link);
  const s2 = await waitLoaded(other.page);
  assert.equal(s2.error, null);
  assert.equal(s2.name, `scene-${id.slice(0, 12)}.dp`);
  await settle(other.page);
  const state2 = await other.page.evaluate(() => window.diffpoints.viewState());
  assert.equal(state2.mode, state1.mode);
  assert.equal(state2.up, state1.up);
  assert.equal(state2.doubleSided, state1.doubleSided);
  assert.equal(state2.shininess, state1.shininess);
  assert.equal(state2.ambient, state1.ambient);
  const close = (a, b, tol) => a.every((x, i) => Math.abs(x - b[i]) <= tol);
  assert.ok(close(state2.camera.position, state1.camera.position, 1e-4), `camera ${state2.camera.position} vs ${state1.camera.position}`);
  assert.ok(close(state2.camera.target, state1.camera.target, 1e-4), `target ${state2.camera.target} vs ${state1.camera.target}`);
  assert.equal(state2.lights.length, 1);
  assert.equal(state2.lights[0].type, state1.lights[0].type);
  assert.ok(close(state2.lights[0].position, state1.lights[0].position, 1e-5));
  assert.ok(close(state2.lights[0].diffuse, state1.lights[0].diffuse, 1e-5));
  assert.ok(close(state2.lights[0].specular, state1.lights[0].specular, 1e-5));

  const img2 = await snapshot(other.page);
  saveShot('share-after', img2);
  const diff = meanAbsDiff(img1, img2);
  t.diagnostic(`mean abs difference ${diff.toFixed(4)}`);
  assert.ok(foreground(img2) > 0.03 * img2.width * img2.height, 'the shared scene is drawn');
  assert.ok(diff < 1, `mean abs difference ${diff.toFixed(3)} of 255`);
  assert.deepEqual(errors, []);
  assert.deepEqual(other.errors, []);
  await other.page.close();
  await page.close();
});
