// Lights in the app: each light's diffuse and specular colour set in the panel reach every
// mode's shading (a green diffuse, red specular light shows green where lit and red only
// in the highlight), survive the URL hash, and a link of the older form (one colour a
// light) still opens with that colour for both. The DPs' own diffuse and specular colours
// (per DP) still shade, and the material override still replaces them.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { encodeDP } from './dp_encoder.js';
import { sphereDPs } from '../web/render/analytic.js';
import { encodeHash } from '../web/app/url_state.js';
import {
  startServer, launchBrowser, openPage, waitLoaded, snapshot, meanAbsDiff, dropFile, saveShot, BACKGROUND,
} from './app_helpers.js';

let srv, browser, sphereDP;

before(async () => {
  srv = await startServer();
  browser = await launchBrowser();
  sphereDP = Buffer.from(encodeDP(sphereDPs({ count: 3000 }).dps, { chunkSize: 1000 }));
});

after(async () => {
  await browser?.close();
  await srv?.close();
});

const controller = (scope, name) => scope.locator('.lil-controller', { has: scope.page().locator('.lil-name', { hasText: new RegExp(`^${name}$`) }) });

async function settle(page) {
  await page.waitForTimeout(150);
  await page.waitForFunction(() => window.diffpoints.stats.idle, null, { timeout: 60000, polling: 100 });
}

async function setNumber(page, name, value) {
  const input = controller(page.locator('#panel'), name).locator('input');
  await input.fill(String(value));
  await input.press('Enter');
}

async function setMode(page, mode) {
  await page.evaluate((m) => window.diffpoints.viewer.setMode(m), mode);
  await settle(page);
}

/** Pixel statistics over the model (pixels not the background). */
function stats(img) {
  const s = { model: 0, maxBlue: 0, redHighlight: 0, greenOnly: 0, redPeak: -1, redPeakGreen: 0 };
  const d = img.data;
  for (let i = 0; i < d.length; i += 4) {
    if (d[i] === BACKGROUND[0] && d[i + 1] === BACKGROUND[1] && d[i + 2] === BACKGROUND[2]) continue;
    s.model++;
    s.maxBlue = Math.max(s.maxBlue, d[i + 2]);
    if (d[i] >= 40) s.redHighlight++;
    if (d[i + 1] >= 40 && d[i] <= 3) s.greenOnly++;
    if (d[i] > s.redPeak) { s.redPeak = d[i]; s.redPeakGreen = d[i + 1]; }
  }
  return s;
}

test('a light\'s diffuse and specular colours from the panel shade every mode, and survive the link', async (t) => {
  const { page, errors } = await openPage(browser, srv.base, { defaultScene: sphereDP });
  await waitLoaded(page);
  const panel = page.locator('#panel');
  await setNumber(page, 'count', 1);
  await setNumber(page, 'ambient', 0);
  await settle(page);
  const folder = panel.locator('.lil-gui', { has: page.locator('.lil-title', { hasText: /^Light 1$/ }) }).last();
  await folder.locator('.lil-title').first().click();
  for (const [name, hex] of [['diffuse colour', '#00ff00'], ['specular colour', '#ff0000']]) {
    const text = controller(folder, name).locator('input[type=text]');
    await text.fill(hex);
    await text.blur();
  }
  await settle(page);
  const state = await page.evaluate(() => window.diffpoints.viewState());
  assert.equal(state.lights.length, 1);
  assert.deepEqual(state.lights[0].diffuse, [0, 1, 0]);
  assert.deepEqual(state.lights[0].specular, [1, 0, 0]);
  assert.equal(state.ambient, 0);

  const shots = {};
  for (const mode of ['dp', 'dp-exact', 'ep', 'sp', 'rp']) { // (a .dp without its source has no reference)
    await setMode(page, mode);
    const img = await snapshot(page);
    saveShot(`lights-green-red-${mode}`, img);
    shots[mode] = img;
    const s = stats(img);
    t.diagnostic(`${mode}: ${JSON.stringify(s)}`);
    assert.ok(s.model > 20000, `${mode}: the sphere is drawn (${s.model} px)`);
    assert.ok(s.maxBlue <= 2, `${mode}: no light is blue, yet blue ${s.maxBlue}`);
    assert.ok(s.redHighlight > 20 && s.redHighlight < 0.15 * s.model, `${mode}: a red highlight (${s.redHighlight} of ${s.model} px)`);
    assert.ok(s.greenOnly > 0.3 * s.model, `${mode}: green diffuse without red (${s.greenOnly} of ${s.model} px)`);
    assert.ok(s.redPeak > 50 && s.redPeakGreen > 60, `${mode}: the red peak ${s.redPeak} sits on the lit side (green ${s.redPeakGreen})`);
  }
  await setMode(page, 'dp');

  // the link: both colours in the hash, and a new page from it draws the same
  const hash = encodeHash(state);
  assert.match(hash, /lights=d(,[-0-9.e]+){3},0,1,0,1,0,0(&|$)/);
  const other = await openPage(browser, `${srv.base}#${hash}`, { defaultScene: sphereDP });
  await waitLoaded(other.page);
  await settle(other.page);
  const back = await other.page.evaluate(() => window.diffpoints.viewState());
  assert.deepEqual(back.lights.map((l) => [l.diffuse, l.specular]), [[[0, 1, 0], [1, 0, 0]]]);
  const diff = meanAbsDiff(await snapshot(other.page), shots.dp);
  assert.ok(diff < 0.5, `the linked view differs by ${diff.toFixed(3)} of 255`);
  assert.deepEqual(errors, []);
  assert.deepEqual(other.errors, []);
  await other.page.close();
  await page.close();
});

test('a link of the older form (one colour a light) opens with that colour diffuse and specular', async () => {
  const { page, errors } = await openPage(browser, `${srv.base}#lights=d,0.3,0.5,0.8,0,0.2,1;p,4,4,4,0.25,0.25,0.25&amb=0`, { defaultScene: sphereDP });
  await waitLoaded(page);
  await settle(page);
  const lights = await page.evaluate(() => window.diffpoints.viewer.lights);
  assert.deepEqual(lights, [
    { type: 'directional', position: [0.3, 0.5, 0.8], diffuse: [0, 0.2, 1], specular: [0, 0.2, 1] },
    { type: 'point', position: [4, 4, 4], diffuse: [0.25, 0.25, 0.25], specular: [0.25, 0.25, 0.25] },
  ]);
  // the panel shows both colours of each light
  const folder = page.locator('#panel .lil-gui', { has: page.locator('.lil-title', { hasText: /^Light 1$/ }) }).last();
  await folder.locator('.lil-title').first().click();
  for (const name of ['diffuse colour', 'specular colour']) {
    assert.match(await controller(folder, name).locator('input[type=text]').inputValue(), /^#?0033ff$/i, name);
  }
  const img = await snapshot(page);
  let red = 0;
  for (let i = 0; i < img.data.length; i += 4) red = Math.max(red, img.data[i] === BACKGROUND[0] && img.data[i + 1] === BACKGROUND[1] ? 0 : img.data[i]);
  assert.ok(red > 20, 'the grey point light still lights the red channel');
  assert.deepEqual(errors, []);
  await page.close();
});

test('each DP\'s own diffuse and specular colour shade it; the material override replaces them', async (t) => {
  const { page, errors } = await openPage(browser, srv.base, { defaultScene: sphereDP });
  await waitLoaded(page);
  // a cap facing the camera: diffuse yellow, specular blue; the rest: diffuse blue, no specular
  const cam = await page.evaluate(() => window.diffpoints.viewer.getCameraState());
  const w = cam.position.map((p, k) => p - cam.target[k]);
  const lw = Math.hypot(...w);
  const toEye = w.map((x) => x / lw);
  const { dps } = sphereDPs({ count: 3000 });
  let cap = 0;
  for (let k = 0; k < dps.count; k++) {
    const facing = dps.n[3 * k] * toEye[0] + dps.n[3 * k + 1] * toEye[1] + dps.n[3 * k + 2] * toEye[2];
    const inCap = facing > Math.cos((25 * Math.PI) / 180);
    cap += inCap;
    dps.diffuse.set(inCap ? [255, 255, 0] : [0, 0, 255], 3 * k);
    dps.specular.set(inCap ? [0, 0, 255] : [0, 0, 0], 3 * k);
  }
  assert.ok(cap > 50, `${cap} DPs in the cap`);
  await dropFile(page, 'two-tone.dp', Buffer.from(encodeDP(dps, { chunkSize: 1000 })));
  await waitLoaded(page, 2);
  // one white light from the eye: the highlight is at the cap's centre, in the image centre
  await page.evaluate((dir) => window.diffpoints.viewer.setLights([{ type: 'directional', position: dir, diffuse: [1, 1, 1], specular: [1, 1, 1] }], 40, 0), toEye);
  await settle(page);
  const shots = {};
  for (const mode of ['dp', 'dp-exact', 'ep']) {
    await setMode(page, mode);
    const img = await snapshot(page);
    saveShot(`two-tone-${mode}`, img);
    shots[mode] = img;
    const d = img.data;
    let model = 0, yellow = 0, blueOnly = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] === BACKGROUND[0] && d[i + 1] === BACKGROUND[1] && d[i + 2] === BACKGROUND[2]) continue;
      model++;
      if (d[i] > 150 && d[i + 1] > 150 && d[i + 2] < 100) yellow++;
      if (d[i + 2] > 30 && d[i] <= 2 && d[i + 1] <= 2) blueOnly++;
    }
    const c = 4 * ((img.height >> 1) * img.width + (img.width >> 1));
    const centre = [d[c], d[c + 1], d[c + 2]];
    t.diagnostic(`${mode}: model ${model}, yellow ${yellow}, blue only ${blueOnly}, centre ${centre}`);
    assert.ok(centre[0] > 200 && centre[1] > 200 && centre[2] > 200, `${mode}: yellow diffuse + blue highlight at the centre, got ${centre}`);
    assert.ok(yellow > 0.03 * model, `${mode}: the cap is yellow around its highlight (${yellow} of ${model} px)`);
    assert.ok(blueOnly > 0.3 * model, `${mode}: the rest is blue diffuse, without specular (${blueOnly} of ${model} px)`);
  }
  // the override: every DP red diffuse, no specular; off again, the DPs' own colours return
  await setMode(page, 'dp');
  await page.evaluate(() => window.diffpoints.viewer.setMaterial({ override: true, diffuse: [1, 0, 0], specular: [0, 0, 0] }));
  await settle(page);
  const red = await snapshot(page);
  let notRed = 0, model = 0;
  for (let i = 0; i < red.data.length; i += 4) {
    if (red.data[i] === BACKGROUND[0] && red.data[i + 1] === BACKGROUND[1] && red.data[i + 2] === BACKGROUND[2]) continue;
    model++;
    if (red.data[i + 1] > 2 || red.data[i + 2] > 2) notRed++;
  }
  assert.ok(model > 20000 && notRed === 0, `override: ${notRed} of ${model} px not pure red`);
  await page.evaluate(() => window.diffpoints.viewer.setMaterial({ override: false, diffuse: [1, 0, 0], specular: [0, 0, 0] }));
  await settle(page);
  assert.equal(meanAbsDiff(await snapshot(page), shots.dp), 0);
  assert.deepEqual(errors, []);
  await page.close();
});
