// Screenshot tests (Playwright, `npx playwright test`; not run by `node --test`): the DP
// teapot (public/scenes/teapot.dp: the simplified, fitted teapot, 19,891 DPs) in every mode of web/render/render_page.html
// — dp, dp-exact, the splat baselines sp / rp / ep, the reference render of the source
// patches, and the debug views — drawn by SwiftShader and compared pixel for pixel with the
// baselines in __snapshots__ (refresh: `npx playwright test --update-snapshots`,
// docs/RENDERING.md). The page is driven as cli/render.js drives it: served by its static
// server, `window.dpRender(params)` once, the same checks on the result.
import { readFileSync } from 'node:fs';
import { test as base, expect } from '@playwright/test';
import { PNG } from 'pngjs';
import { startStaticServer, renderInPage } from '../../cli/render.js';
import { MODES } from '../../web/render/render_modes.js';

const W = 320, H = 240;
const SCENE = { src: '/public/scenes/teapot.dp', dps: 19891 };
const MODEL = { model: '/public/models/teapot.bpt', modelName: 'teapot.bpt' };
// as `diffpoints render public/scenes/teapot.dp --up z --double-sided [--model teapot.bpt]`
const COMMON = { width: W, height: H, up: 'z', doubleSided: true, frames: 0 };

const test = base.extend({
  // one static server of the checkout (ephemeral port) for the worker
  renderServer: [async ({}, use) => {
    const server = await startStaticServer();
    await use(server);
    await server.close();
  }, { scope: 'worker' }],
  // the render page, loaded and ready; `errors` collects page errors and console warnings
  renderPage: async ({ page, renderServer }, use) => {
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') errors.push(m.text()); });
    await page.setViewportSize({ width: W, height: H });
    await page.goto(`${renderServer.url}/render/render_page.html`);
    await page.waitForFunction(() => window.dpReady === true, null, { timeout: 30_000 }).catch(() => {
      throw new Error(`the render page did not load: ${errors.join('; ') || 'timeout'}`);
    });
    await use({ page, errors });
  },
});

for (const mode of MODES) {
  test(`teapot, ${mode}`, async ({ renderPage: { page, errors } }, testInfo) => {
    const params = { ...COMMON, src: SCENE.src, mode, ...(mode === 'reference' ? MODEL : {}) };
    const res = await renderInPage(page, params, errors); // throws on render or WebGL errors
    expect(res.renderer, 'the baselines are SwiftShader renders').toMatch(/SwiftShader/i);
    expect(res.stats.primitives).toBe(SCENE.dps);
    expect([res.width, res.height]).toEqual([W, H]);
    // not blank: the teapot covers ~13% of the frame, and stays inside it
    let covered = 0, border = 0;
    for (let y = 0; y < H; y++) {
      for (let x = 0; x < W; x++) {
        const i = 4 * (y * W + x);
        if (res.rgba[i] | res.rgba[i + 1] | res.rgba[i + 2]) {
          covered++;
          if (x === 0 || y === 0 || x === W - 1 || y === H - 1) border++;
        }
      }
    }
    expect(covered, 'covered pixels').toBeGreaterThan(0.08 * W * H);
    expect(border, 'pixels on the image border').toBe(0);
    const name = `teapot-${mode}.png`;
    await expect(page.locator('canvas')).toHaveScreenshot(name);
    // toHaveScreenshot's pixelmatch skips pixels it takes for anti-aliasing, even at
    // threshold 0 (a changed pixel in smooth shading can pass); so also require the
    // baseline to be exactly the frame the page read back (RGBA, byte for byte)
    const baseline = PNG.sync.read(readFileSync(testInfo.snapshotPath(name, { kind: 'screenshot' })));
    expect([baseline.width, baseline.height]).toEqual([W, H]);
    let differ = 0;
    for (let i = 0; i < baseline.data.length; i += 4) {
      if (baseline.data.readUInt32LE(i) !== res.rgba.readUInt32LE(i)) differ++;
    }
    if (differ) {
      const png = new PNG({ width: W, height: H });
      res.rgba.copy(png.data);
      await testInfo.attach(`${mode}-frame.png`, { body: PNG.sync.write(png), contentType: 'image/png' });
    }
    expect(differ, `pixels of ${name} that differ from the rendered frame`).toBe(0);
  });
}
