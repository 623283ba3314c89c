// Shared by the app's browser tests (tests/app_*.test.js): the app server on an ephemeral
// port with a scene store in a temporary directory, headless Chromium as the renderer
// launches it, and image helpers.
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { before, after } from 'node:test';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { createAppServer } from '../server/app_server.js';
import { openSceneStore } from '../server/scene_store.js';
import { CHROMIUM_ARGS, chromiumPath } from '../cli/render.js';
import { callCore } from '../cli/core_node.js';
import { decodeDP } from '../format/dp_decoder.js';
import { BACKGROUND } from '../web/app/background.js';
import { DEFAULT_BUILD, coreOptions } from '../web/app/build_options.js';

export { DEFAULT_BUILD, coreOptions };

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const models = path.join(root, 'tests', 'fixtures', 'models');
export { BACKGROUND };

/**
 * Starts the app server on a store of its own. Returns { base, close }.
 * slow: { '/url/path': bytesPerSecond } sends those files in pieces over time, so that
 * a download lasts long enough to watch what the page does meanwhile; { '/url/path':
 * { perSecond, body, allowed } } sends `body` (bytes) in place of the file, and never more
 * than allowed() bytes of it where that is given (a download held at a chosen point).
 */
export async function startServer({ slow = {} } = {}) {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'diffpoints-app-test-'));
  const app = createAppServer({ store: await openSceneStore(dir) });
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://x');
    if (slow[url.pathname] && req.method === 'GET') {
      const given = slow[url.pathname];
      const body = given.body ?? readFileSync(path.join(root, url.pathname));
      const piece = 16384, perSecond = given.perSecond ?? given;
      res.writeHead(200, { 'Content-Type': 'application/octet-stream', 'Content-Length': body.length, 'Cache-Control': 'no-store' });
      let at = 0;
      const tick = () => {
        if (res.destroyed) return;
        const end = Math.min(body.length, at + piece, given.allowed?.() ?? Infinity);
        if (end === at) return void setTimeout(tick, 20);
        res.write(body.subarray(at, end));
        at = end;
        if (at >= body.length) res.end();
        else setTimeout(tick, (1000 * piece) / perSecond);
      };
      tick();
      return;
    }
    app.emit('request', req, res);
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const base = `http://127.0.0.1:${server.address().port}/`;
  return {
    base,
    close: () => new Promise((resolve) => {
      server.closeAllConnections?.();
      server.close(() => { rmSync(dir, { recursive: true, force: true }); resolve(); });
    }),
  };
}

export function launchBrowser() {
  return chromium.launch({ executablePath: chromiumPath(), args: CHROMIUM_ARGS, headless: true });
}

/**
 * The app server and a browser for a test file: started before its tests, closed after.
 * Returns { srv, browser }, filled in once they are up.
 */
export function appFixture(options = {}) {
  const f = { srv: null, browser: null };
  before(async () => {
    f.srv = await startServer(options);
    f.browser = await launchBrowser();
  });
  after(async () => {
    await f.browser?.close();
    await f.srv?.close();
  });
  return f;
}

/** A page that collects its errors; `defaultScene` (bytes) replaces the teapot. */
export async function openPage(browser, url, { defaultScene = null, viewport = { width: 900, height: 540 }, init = null } = {}) {
  const page = await browser.newPage({ viewport });
  const errors = [];
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  if (defaultScene) {
    await page.route('**/public/scenes/teapot.dp', (route) => route.fulfill({
      status: 200, contentType: 'application/octet-stream', body: Buffer.from(defaultScene),
    }));
  }
  if (init) await page.addInitScript(init);
  if (url) await page.goto(url);
  return { page, errors };
}

/** Waits until `loads` scenes have loaded and nothing is left to draw. */
export async function waitLoaded(page, loads = 1, timeout = 120000) {
  await page.waitForFunction((n) => {
    const s = window.diffpoints?.stats;
    return s && (s.loads >= n || s.error) && s.idle;
  }, loads, { timeout, polling: 100 });
  return page.evaluate(() => window.diffpoints.stats);
}

/** What the panes show, decoded: { width, height, data (RGBA) }. */
export async function snapshot(page) {
  const url = await page.evaluate(() => window.diffpoints.snapshot());
  return PNG.sync.read(Buffer.from(url.split(',')[1], 'base64'));
}

/** 1 for each pixel not the app's background colour, else 0. */
export function foregroundMask(img) {
  const mask = new Uint8Array(img.data.length / 4);
  for (let i = 0; i < img.data.length; i += 4) {
    if (Math.abs(img.data[i] - BACKGROUND[0]) + Math.abs(img.data[i + 1] - BACKGROUND[1]) + Math.abs(img.data[i + 2] - BACKGROUND[2]) > 6) mask[i / 4] = 1;
  }
  return mask;
}

/** Pixels of img's foreground at least `margin` pixels inside it (1, else 0): where a frame must draw. */
export function innerMask(img, margin) {
  const { width, height } = img, fg = foregroundMask(img), out = new Uint8Array(width * height);
  for (let y = margin; y < height - margin; y++) {
    for (let x = margin; x < width - margin; x++) {
      let all = 1;
      for (let dy = -margin; dy <= margin && all; dy++) for (let dx = -margin; dx <= margin; dx++) if (!fg[(y + dy) * width + x + dx]) { all = 0; break; }
      out[y * width + x] = all;
    }
  }
  return out;
}

/** Holes: pixels of `mask` (innerMask of the complete frame) that img leaves background. */
export function holesIn(img, mask) {
  const fg = foregroundMask(img);
  let n = 0;
  for (let i = 0; i < mask.length; i++) if (mask[i] && !fg[i]) n++;
  return n;
}

/** Pixels not the app's background colour. */
export function foreground(img) {
  return foregroundMask(img).reduce((s, x) => s + x, 0);
}

/** Mean absolute difference per channel (0..255) of two images of one size. */
export function meanAbsDiff(a, b) {
  if (a.width !== b.width || a.height !== b.height) throw new Error(`sizes differ: ${a.width}x${a.height} vs ${b.width}x${b.height}`);
  let s = 0, n = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    for (let c = 0; c < 3; c++) s += Math.abs(a.data[i + c] - b.data[i + c]);
    n += 3;
  }
  return s / n;
}

/** Builds a model (a path, or bytes with a name) with the core in node: the .dp bytes. */
export async function buildDP(file, options = coreOptions(DEFAULT_BUILD), name = null) {
  const bytes = typeof file === 'string' ? readFileSync(file) : Buffer.from(file);
  const r = await callCore('build', bytes, name ?? path.basename(file), options, undefined);
  return Buffer.from(r.file);
}

/** The header of a .dp file (format/dp_decoder.js). */
export function dpHeader(bytes) {
  return decodeDP(new Uint8Array(bytes)).header;
}

export const fmt = (n) => Number(n).toLocaleString('en-US');

/** Sets a file on the page's file input. */
export function openFile(page, name, buffer, mimeType = 'application/octet-stream') {
  return page.setInputFiles('#file-input', { name, mimeType, buffer: Buffer.from(buffer) });
}

/** Drops files on the page as a user would (a synthetic drop event with a DataTransfer). */
export async function dropFile(page, name, buffer) {
  await page.evaluate(({ name, b64 }) => {
    const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    const dt = new DataTransfer();
    dt.items.add(new File([bytes], name));
    const zone = document.getElementById('drop-zone');
    for (const type of ['dragenter', 'dragover', 'drop']) {
      zone.dispatchEvent(new DragEvent(type, { bubbles: true, cancelable: true, dataTransfer: dt }));
    }
  }, { name, b64: Buffer.from(buffer).toString('base64') });
}

/** With APP_TEST_SHOTS=dir in the environment, writes the image there (for a look). */
export function saveShot(name, img) {
  const dir = process.env.APP_TEST_SHOTS;
  if (!dir) return;
  mkdirSync(dir, { recursive: true });
  writeFileSync(path.join(dir, `${name}.png`), PNG.sync.write(img));
}
