#!/usr/bin/env node
// Drop to pixels in the app, per model: a file dropped on the page (headless Chromium,
// SwiftShader) until its first DP frame, then the reference mode until its first frame,
// and the page's memory after both: JS heap and array buffers, after a garbage collection
// (the core's worker is not in it). --root runs another checkout's app (an older commit,
// for a before/after table from one run), each on its own server, taking turns run by run.
//   node bench/drop_to_frame.js [--root DIR]... [--runs 3] [model ...]
//   (models: file names in tests/fixtures/models, or paths; default bunny, Igea, spot)
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { parseArgs } from 'node:util';

const here = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const { values, positionals } = parseArgs({
  allowPositionals: true,
  options: { root: { type: 'string', multiple: true }, runs: { type: 'string', default: '3' } },
});
const roots = (values.root ?? [here]).map((r) => path.resolve(r));
const runs = Number(values.runs);
const files = (positionals.length ? positionals : ['stanford-bunny.obj', 'igea.ply', 'spot.obj'])
  .map((f) => (f.includes('/') ? path.resolve(f) : path.join(here, 'tests', 'fixtures', 'models', f)));
const median = (xs) => xs.slice().sort((a, b) => a - b)[Math.floor(xs.length / 2)];

const { launchBrowser } = await import(pathToFileURL(path.join(here, 'tests', 'app_helpers.js')));

async function measure(browser, base, file) {
  const page = await browser.newPage({ viewport: { width: 900, height: 540 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const name = path.basename(file);
  await page.route(`**/__bench/${name}`, (r) => r.fulfill({ status: 200, body: readFileSync(file) }));
  await page.goto(base);
  await page.waitForFunction(() => window.diffpoints?.stats.loads >= 1 && window.diffpoints.stats.idle, null, { timeout: 120000, polling: 50 });
  await page.evaluate(async (n) => { window.benchFile = new File([await (await fetch(`/__bench/${n}`)).blob()], n); }, name);
  const t = await page.evaluate(async () => {
    const wait = (ok) => new Promise((resolve) => { const tick = () => (ok() ? resolve() : setTimeout(tick, 10)); tick(); });
    const d = window.diffpoints;
    const t0 = performance.now();
    d.openFiles([window.benchFile]);
    await wait(() => d.stats.loads >= 2 && d.stats.idle);
    const dp = d.stats.firstFrame.at - t0;
    const t1 = performance.now();
    d.viewer.setMode('reference');
    await wait(() => d.stats.panes[0]?.unit === 'triangles' && d.stats.idle && d.stats.frameMs !== null);
    return { dp, reference: performance.now() - t1, error: d.stats.error };
  });
  if (t.error || errors.length) throw new Error(`${name}: ${t.error ?? errors[0]}`);
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('HeapProfiler.collectGarbage');
  // the JS heap and the array buffers' backing stores (typed arrays live there)
  const heap = await cdp.send('Runtime.getHeapUsage');
  await page.close();
  return { ...t, heapMB: (heap.usedSize + (heap.backingStorageSize ?? NaN)) / 2 ** 20 };
}

const browser = await launchBrowser();
const servers = [];
const rows = [];
try {
  for (const root of roots) {
    const { startServer } = await import(pathToFileURL(path.join(root, 'tests', 'app_helpers.js')));
    servers.push(await startServer());
  }
  for (const file of files) {
    const all = roots.map(() => []);
    // the checkouts take turns, who goes first alternating, so the host's swings hit both
    for (let i = 0; i < runs; i++) {
      for (let j = 0; j < roots.length; j++) {
        const r = (i % 2 ? roots.length - 1 - j : j);
        all[r].push(await measure(browser, servers[r].base, file));
      }
    }
    roots.forEach((root, r) => rows.push({
      root, model: path.basename(file), dp: median(all[r].map((m) => m.dp)),
      reference: median(all[r].map((m) => m.reference)), heapMB: median(all[r].map((m) => m.heapMB)),
    }));
  }
} finally {
  for (const srv of servers) await srv.close();
  await browser.close();
}
process.stdout.write(`median of ${runs} runs; drop → first DP frame, reference mode → first frame, page JS heap + array buffers after GC\n`);
process.stdout.write('| checkout | model | drop → DP frame (ms) | → reference frame (ms) | page memory (MB) |\n|---|---|---|---|---|\n');
for (const r of rows) process.stdout.write(`| ${r.root} | ${r.model} | ${r.dp.toFixed(0)} | ${r.reference.toFixed(0)} | ${r.heapMB.toFixed(1)} |\n`);
