#!/usr/bin/env node
// Where a big build's WebAssembly memory goes (issue 14, peak memory ≤ 1 GB): builds one model
// with the node core from a file source (read as `diffpoints build` reads it) and prints the
// heap each time a stage starts or the heap grows (it only grows, so the last line of a stage
// is that stage's high-water mark), then the report's peak_memory_bytes and each step's DPs.
//   node bench/heap_by_stage.js MODEL [--levels N] [--workers N] [--eps E] [--tile-size S]
// MODEL: e.g. bench/out/scale/torus-10000000.ply (bench/make_scale_models.js, via scale.js).
import path from 'node:path';
import { parseArgs } from 'node:util';
import { openInputSource } from '../cli/args.js';
import { createCoreInstance } from '../cli/core_node.js';

const { values, positionals } = parseArgs({
  allowPositionals: true,
  options: {
    levels: { type: 'string', default: '4' },
    workers: { type: 'string', default: '2' },
    eps: { type: 'string', default: '0.02' },
    'tile-size': { type: 'string' },
  },
});
if (positionals.length !== 1) {
  console.error('usage: node bench/heap_by_stage.js MODEL [--levels N] [--workers N] [--eps E] [--tile-size S]');
  process.exit(2);
}
const file = positionals[0];
const core = await createCoreInstance();
const mib = () => core.HEAP8.buffer.byteLength / 2 ** 20;
const t0 = performance.now();
let last = '';
console.log('| s | stage | done/total | heap MiB |\n|---:|---|---:|---:|');
const result = core.build(await openInputSource(file), path.basename(file),
  { eps: Number(values.eps), levels: Number(values.levels), workers: Number(values.workers),
    ...(values['tile-size'] ? { tileSize: Number(values['tile-size']) } : {}) },
  (stage, done, total) => {
    const key = `${stage} ${mib()}`;
    if (key === last) return;
    last = key;
    console.log(`| ${((performance.now() - t0) / 1000).toFixed(1)} | ${stage} | ${done}/${total} | ${mib().toFixed(0)} |`);
  });
if (!result.ok) {
  console.error(result.error);
  process.exit(1);
}
const report = JSON.parse(result.report);
console.log(`\npeak_memory_bytes ${report.peak_memory_bytes}, ${report.dps} DPs at level 0, ` +
            `${((performance.now() - t0) / 1000).toFixed(0)} s wall, ${report.workers} workers`);
for (const s of report.hierarchy?.steps ?? [])
  console.log(`step delta ${s.delta.toPrecision(3)}: ${s.dps} DPs, ${s.seam_added} taken back at seams`);
process.exit(0);
