// The browser's pool of workers (issue 14): the app's server makes the page cross-origin
// isolated, so its core worker loads the threaded flavour and a hierarchy's tiles are built
// in parallel, one Web Worker a thread; the bytes are those of one worker.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { appFixture, openPage, waitLoaded } from './app_helpers.js';
import { callCore } from '../cli/core_node.js';
import { makeModel } from '../bench/make_scale_models.js';

const f = appFixture();

// The torus of tests/cli_hierarchy.test.js, cut by tiles of 0.35 into more than 8 at step 1.
const torus = makeModel('torus', 20000, 3);
const options = { levels: 3, delta: 0.1, eps: 0.05, tileSize: 0.35 };

test('an isolated page builds tiles on a pool of workers, into the bytes of one', async () => {
  const { page, errors } = await openPage(f.browser, f.srv.base);
  await waitLoaded(page, 1);
  const page1 = await page.evaluate(() => ({ isolated: self.crossOriginIsolated, cpus: navigator.hardwareConcurrency, threads: window.diffpoints.core.threads }));
  assert.equal(page1.isolated, true, 'COOP and COEP make the page cross-origin isolated');
  assert.equal(page1.threads, Math.max(2, page1.cpus));

  const built = await page.evaluate(async ({ b64, options }) => {
    const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    const steps = new Set();
    const out = await window.diffpoints.core.build(bytes, 'torus.ply', options, (stage) => steps.add(stage));
    let text = '';
    for (let i = 0; i < out.file.length; i += 8192) text += String.fromCharCode(...out.file.subarray(i, i + 8192));
    return { report: out.report, file: btoa(text), stages: [...steps] };
  }, { b64: Buffer.from(torus).toString('base64'), options });
  assert.equal(built.report.workers, page1.threads);
  assert.ok(built.report.hierarchy.steps[0].tiles > 8, JSON.stringify(built.report.hierarchy.steps[0]));
  assert.ok(built.stages.includes('simplify_step_0'), String(built.stages));

  const one = await callCore('build', torus, 'torus.ply', { ...options, workers: 1 }, () => {});
  assert.equal(JSON.parse(one.report).workers, 1);
  assert.ok(Buffer.from(built.file, 'base64').equals(Buffer.from(one.file)), 'the pool and one worker differ');
  assert.deepEqual(errors, []);
  await page.close();
});

test('where the threaded core cannot load, the plain one builds the tiles one after another', async () => {
  const { page } = await openPage(f.browser, null);
  await page.route('**/wasm/dpcore_web_mt.mjs', (route) => route.fulfill({ status: 404, body: 'not here' }));
  await page.goto(f.srv.base);
  const s = await waitLoaded(page, 1);
  assert.equal(s.error, null);
  assert.equal(await page.evaluate(() => self.crossOriginIsolated), true);
  assert.equal(await page.evaluate(() => window.diffpoints.core.threads), 1);
  const report = await page.evaluate(async ({ b64, options }) => {
    const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    return (await window.diffpoints.core.build(bytes, 'torus.ply', options, () => {})).report;
  }, { b64: Buffer.from(torus).toString('base64'), options });
  assert.equal(report.workers, 1);
  assert.ok(report.hierarchy.steps[0].tiles > 8);
  await page.close();
});
