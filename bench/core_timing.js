#!/usr/bin/env node
// Parse + curvature + sizing + simplify time per model, native (g++) against WebAssembly (node),
// from the core's own stage timings; median of N runs each, both in this one run.
//   node bench/core_timing.js [--runs 3] [--markdown]
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { createCoreInstance, loadCore } from '../cli/core_node.js';
import { fmtNumber, markdownTable } from './markdown_table.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const models = path.join(root, 'tests', 'fixtures', 'models');
const native = path.join(root, 'build', 'native', 'dp_native');
const { values } = parseArgs({ options: { runs: { type: 'string', default: '3' }, markdown: { type: 'boolean', default: false } } });
const runs = Number(values.runs);

const cases = [
  { name: 'teapot (grid 70)', file: 'teapot.bpt' },
  { name: 'bunny', file: 'stanford-bunny.obj' },
  { name: 'igea', file: 'igea.ply' },
];
const stages = ['parse', 'curvature', 'sizing', 'simplify'];
const median = (xs) => xs.slice().sort((a, b) => a - b)[Math.floor(xs.length / 2)];

const stageTime = (report, stage) =>
  stage === 'total' ? stages.reduce((sum, s) => sum + report.timings_ms[s], 0) : report.timings_ms[stage];

function medianTimings(reports) {
  const t = {};
  for (const s of stages) t[s] = median(reports.map((r) => r.timings_ms[s]));
  t.total = stages.reduce((sum, s) => sum + t[s], 0);
  return t;
}

const core = await loadCore();
const rows = [];
for (const c of cases) {
  const file = path.join(models, c.file);
  const bytes = readFileSync(file);
  const nativeReports = [];
  const wasmReports = [];
  const runNative = () => {
    const n = spawnSync(native, [file], { encoding: 'utf8' });
    if (n.status !== 0) throw new Error(`dp_native ${c.file}: ${n.stderr}`);
    nativeReports.push(JSON.parse(n.stdout.trim()));
  };
  const runWasm = () => {
    const w = core.build(bytes, c.file, {}, undefined);
    if (!w.ok) throw new Error(w.error);
    wasmReports.push(JSON.parse(w.report));
  };
  // Back to back, first one then the other first, so each pair shares the host's speed.
  for (let i = 0; i < runs; i++) {
    if (i % 2) { runWasm(); runNative(); } else { runNative(); runWasm(); }
  }
  // One build in a fresh instance: its memory after the build is the build's peak heap.
  const fresh = await createCoreInstance();
  if (!fresh.build(bytes, c.file, {}, undefined).ok) throw new Error(`${c.file}: build failed`);
  // The host's speed moves within seconds: a ratio of two medians taken apart swings by ±0.15
  // from one call to the next, the median of each pair's own ratio far less.
  const pairedRatio = (stage) => median(nativeReports.map((n, i) => stageTime(wasmReports[i], stage) / stageTime(n, stage)));
  rows.push({ name: c.name, dps: nativeReports[0].dps_before, native: medianTimings(nativeReports),
    wasm: medianTimings(wasmReports), ratio: pairedRatio('total'), simplifyRatio: pairedRatio('simplify'),
    wasmMB: fresh.HEAP8.length / 2 ** 20 });
}

if (values.markdown) {
  process.stdout.write(markdownTable(
    [{ title: 'model' }, { title: 'DPs', right: true }, { title: 'native ms', right: true }, { title: 'WASM ms', right: true },
      { title: 'WASM / native', right: true }, { title: 'simplify, WASM / native', right: true }, { title: 'WASM MB', right: true }],
    rows.map((r) => [r.name, fmtNumber(r.dps), fmtNumber(r.native.total), fmtNumber(r.wasm.total), r.ratio.toFixed(2),
      r.simplifyRatio.toFixed(2), r.wasmMB.toFixed(0)])));
  process.exit(0);
}
const pad = (s, n) => String(s).padStart(n);
console.log(`median of ${runs} runs, milliseconds (wall clock); ratio = WASM / native (total, and simplify alone),`);
console.log('  the median of each back-to-back pair\'s own ratio;');
console.log('wasm MB: the WebAssembly memory after one build in a fresh instance (it only grows: the peak)');
console.log(['model'.padEnd(17), pad('DPs', 8), ...stages.flatMap((s) => [pad(`${s} nat`, 14), pad(`${s} wasm`, 14)]),
  pad('total nat', 10), pad('total wasm', 11), pad('ratio', 6), pad('simplify', 8), pad('wasm MB', 8)].join(' '));
for (const r of rows) {
  console.log([r.name.padEnd(17), pad(r.dps, 8),
    ...stages.flatMap((s) => [pad(r.native[s].toFixed(1), 14), pad(r.wasm[s].toFixed(1), 14)]),
    pad(r.native.total.toFixed(1), 10), pad(r.wasm.total.toFixed(1), 11), pad(r.ratio.toFixed(2), 6),
    pad(r.simplifyRatio.toFixed(2), 8), pad(r.wasmMB.toFixed(0), 8)].join(' '));
}
