#!/usr/bin/env node
// A dropped model built in the app (headless Chromium), by the browser's pool of workers (the
// page cross-origin isolated, as the app's server sends it: the threaded core) and by one
// worker (the same page without COOP and COEP: the core without threads). Per model and
// flavour: wall time from the drop to the first DP frame, the time of the tile phase (all
// steps' tiles, the part the pool shares out), peak memory, workers, levels, nodes, DPs and
// bytes. Same input, same options (the app's).
//   node bench/browser_build.js [--runs 1] [--only pool|one] [model ...]
//   (models: file names in tests/fixtures/models, or paths; default igea.ply and the 1M
//   torus of bench/make_scale_models.js, bench/out/scale/torus-1000000.ply, if made)
import { existsSync } from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { launchBrowser } from '../tests/app_helpers.js';
import { createAppServer } from '../server/app_server.js';
import { markdownTable } from './markdown_table.js';

const here = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const { values, positionals } = parseArgs({
  allowPositionals: true,
  options: { runs: { type: 'string', default: '1' }, only: { type: 'string' } },
});
const runs = Number(values.runs);
const defaults = ['igea.ply', path.join(here, 'bench', 'out', 'scale', 'torus-1000000.ply')].filter((f) => f.includes('/') ? existsSync(f) : true);
const files = (positionals.length ? positionals : defaults)
  .map((f) => (f.includes('/') ? path.resolve(f) : path.join(here, 'tests', 'fixtures', 'models', f)));
const flavours = [['pool', true], ['one', false]].filter(([name]) => !values.only || values.only === name);

async function measure(browser, base, file, isolated) {
  const page = await browser.newPage({ viewport: { width: 900, height: 540 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  if (!isolated) {
    await page.route(base, async (r) => {
      const response = await r.fetch();
      const headers = { ...response.headers() };
      delete headers['cross-origin-opener-policy'];
      delete headers['cross-origin-embedder-policy'];
      await r.fulfill({ response, headers });
    });
  }
  await page.goto(base);
  await page.waitForFunction(() => window.diffpoints?.stats.loads >= 1 && window.diffpoints.stats.idle, null, { timeout: 120000, polling: 50 });
  const threads = await page.evaluate(() => window.diffpoints.core.threads);
  // Chosen in the page's file input, as a user opens a model: a File backed by the disk,
  // which the core worker reads in slices.
  const t0 = await page.evaluate(() => performance.now());
  await page.setInputFiles('#file-input', file);
  await page.waitForFunction(() => (window.diffpoints.stats.loads >= 2 || window.diffpoints.stats.error) && window.diffpoints.stats.idle,
    null, { timeout: 0, polling: 200 });
  const t = await page.evaluate((t0) => {
    const s = window.diffpoints.stats;
    return { wall: s.firstFrame ? s.firstFrame.at - t0 : NaN, report: s.buildReport, error: s.error, bytes: s.bytes };
  }, t0);
  await page.close();
  if (t.error || errors.length) throw new Error(`${path.basename(file)}: ${t.error ?? errors[0]}`);
  return { ...t, threads };
}

const app = createAppServer();
const server = http.createServer(app.listeners('request')[0]);
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const base = `http://127.0.0.1:${server.address().port}/`;
const browser = await launchBrowser();
const rows = [];
try {
  for (const file of files) {
    for (const [flavour, isolated] of flavours) {
      for (let run = 0; run < runs; run++) {
        const m = await measure(browser, base, file, isolated);
        const r = m.report;
        rows.push([path.basename(file), flavour, r.workers, (m.wall / 1000).toFixed(1), r.timings_ms.tiles === undefined ? '–' : (r.timings_ms.tiles / 1000).toFixed(1),
          (r.peak_memory_bytes / 2 ** 20).toFixed(0), r.levels, r.nodes, r.dps.toLocaleString('en-US'), m.bytes.toLocaleString('en-US')]);
        process.stderr.write(`${rows.at(-1).join('  ')}\n`);
      }
    }
  }
} finally {
  await browser.close();
  server.close();
}
const right = (title) => ({ title, right: true });
console.log(markdownTable([{ title: 'model' }, { title: 'core' }, right('workers'), right('drop → frame s'), right('mesh tiles s'),
  right('peak MiB'), right('levels'), right('nodes'), right('DPs'), right('bytes')], rows));
