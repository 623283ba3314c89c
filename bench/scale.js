#!/usr/bin/env node
// Build cost against model size (issue 14): per generated model (bench/make_scale_models.js),
// build mode and number of workers, the native (dp_native) and WebAssembly (the CLI) build
// times, as CPU time (user + system: on a host shared by many jobs wall time swings by 10× and
// more) and as wall time (what more workers shorten), the CPU time per input sample, the peak
// memory, the DPs per level, the dense true-surface samples each level leaves uncovered
// (native --holes, coverage.h) and the first step's tiles.
//   node bench/scale.js [--sizes 100k,250k,1m] [--shapes torus,bumpy-sphere] [--levels 1,4]
//                       [--workers 1,2] [--no-wasm] [--no-native] [--no-holes] [--markdown]
// Sizes take k and m suffixes (4m and 10m are options, not defaults: minutes each). --levels
// lists the modes: 1 is today's flat build (one worker: it has no tiles), N > 1 a hierarchy of
// N levels, built with each count of --workers. Models are cached in bench/out/scale/
// (ignored by git).
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { makeModel } from './make_scale_models.js';
import { markdownTable } from './markdown_table.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const native = path.join(root, 'build', 'native', 'dp_native');
const cli = path.join(root, 'bin', 'diffpoints.js');
const out = path.join(root, 'bench', 'out', 'scale');
const { values } = parseArgs({
  options: {
    sizes: { type: 'string', default: '100k,250k,1m' },
    shapes: { type: 'string', default: 'torus,bumpy-sphere' },
    levels: { type: 'string', default: '1,4' },
    workers: { type: 'string', default: '1,2' },
    'no-wasm': { type: 'boolean', default: false },
    'no-native': { type: 'boolean', default: false },
    'no-holes': { type: 'boolean', default: false },
    markdown: { type: 'boolean', default: false },
  },
});
const count = (s) => Math.round(parseFloat(s) * ({ k: 1e3, m: 1e6 }[s.slice(-1).toLowerCase()] ?? 1));
const sizes = values.sizes.split(',').map(count);
const shapes = values.shapes.split(',');
const modes = values.levels.split(',').map(Number);
const workerCounts = values.workers.split(',').map(Number);

const perLevel = (report) => (report.hierarchy ? report.hierarchy.levels.map((l) => l.dps) : [report.dps]);

// The command's JSON report, with cpu_ms and wall_ms of the whole process from /usr/bin/time
// (the CLI: node's start and all; dp_native: reading the file … encode, and --holes after).
// dp_native's own cpu_ms (up to the end of the build) is kept where it gives one.
function run(command, args) {
  const times = path.join(out, `time-${process.pid}.txt`);
  const r = spawnSync('/usr/bin/time', ['-f', '%U %S %e', '-o', times, command, ...args], { encoding: 'utf8', maxBuffer: 1 << 26 });
  if (r.status !== 0) throw new Error(`${path.basename(command)} ${args.join(' ')}: ${r.stderr || r.error}`);
  const report = JSON.parse(r.stdout.trim().split('\n').pop());
  const [user, system, elapsed] = readFileSync(times, 'utf8').trim().split('\n').pop().split(' ').map(Number);
  report.cpu_ms ??= (user + system) * 1e3;
  report.wall_ms ??= elapsed * 1e3;
  return report;
}


function fixed(x, digits) {
  return Number.isFinite(x) ? x.toFixed(digits) : '-';
}

// [title, width, cell(row)]
const columns = [
  ['shape', 12, (r) => r.shape],
  ['vertices', 9, (r) => String(r.n)],
  ['levels', 6, (r) => String(r.levels)],
  ['workers', 7, (r) => String(r.workers)],
  ['start', 5, (r) => String((r.nat ?? r.wasm).hierarchy?.start_doublings ?? '-')],
  ['tiles', 5, (r) => String((r.nat ?? r.wasm).hierarchy?.steps[0].tiles ?? '-')],
  ['nat cpu s', 9, (r) => fixed(r.nat?.cpu_ms / 1e3, 2)],
  ['nat wall s', 10, (r) => fixed(r.nat?.wall_ms / 1e3, 2)],
  ['µs/s', 6, (r) => fixed((r.nat?.cpu_ms * 1e3) / r.n, 1)],
  ['nat MB', 7, (r) => fixed(r.nat?.peak_memory_bytes / 2 ** 20, 0)],
  ['wasm cpu s', 10, (r) => fixed(r.wasm?.cpu_ms / 1e3, 2)],
  ['wasm wall s', 11, (r) => fixed(r.wasm?.wall_ms / 1e3, 2)],
  ['µs/s', 6, (r) => fixed((r.wasm?.cpu_ms * 1e3) / r.n, 1)],
  ['wasm MB', 8, (r) => fixed(r.wasm?.peak_memory_bytes / 2 ** 20, 0)],
  ['DPs per level', 0, (r) => perLevel(r.nat ?? r.wasm).join(' ')],
  ['holes per level', 0, (r) => (r.nat?.uncovered ?? ['-']).join(' ')],
];
const cells = (r) => columns.map(([, , cell]) => cell(r));

function header() {
  console.log('cpu s: CPU seconds of the build (native: reading the file … encode; wasm: the whole CLI process); wall s: the same in');
  console.log('wall time; µs/s: CPU per input sample; native MB: peak RSS of dp_native; wasm MB: the WebAssembly memory after the');
  console.log('CLI\'s build (its peak); tiles: the first step\'s; DPs and holes per level, finest first (holes: dense samples, 4 a');
  console.log('triangle, no rectangle covers)');
  console.log(columns.map(([title, width], k) => (k === 0 ? title.padEnd(width) : title.padStart(width))).join(' '));
}

function printRow(r) {
  if (rows.length === 1) header();
  console.log(cells(r).map((c, k) => (k === 0 ? c.padEnd(columns[k][1]) : c.padStart(columns[k][1]))).join(' '));
}

// Per mode, workers and shape: the CPU time per sample of the largest size over that of the smallest.
function printRatios() {
  console.log('\nCPU time per sample, largest size over smallest (same run):');
  for (const shape of shapes) {
    for (const levels of modes) {
      for (const workers of levels > 1 ? workerCounts : [1]) {
        const mine = rows.filter((r) => r.shape === shape && r.levels === levels && r.workers === workers);
        if (mine.length < 2) continue;
        const [a, b] = [mine[0], mine.at(-1)];
        const ratio = (rep) => (rep(b).cpu_ms / b.n) / (rep(a).cpu_ms / a.n);
        const wasm = a.wasm && b.wasm ? ratio((r) => r.wasm).toFixed(2) : '-';
        const nat = a.nat && b.nat ? ratio((r) => r.nat).toFixed(2) : '-';
        console.log(`  ${shape} levels ${levels} workers ${workers}: ${b.n} / ${a.n} vertices: native ${nat}, wasm ${wasm}`);
      }
    }
  }
}

mkdirSync(out, { recursive: true });
const rows = [];
for (const shape of shapes) {
  for (const n of sizes) {
    const model = path.join(out, `${shape}-${n}.ply`);
    if (!existsSync(model)) writeFileSync(model, makeModel(shape, n));
    for (const levels of modes) {
      for (const workers of levels > 1 ? workerCounts : workerCounts.slice(0, 1)) {
        const flags = levels > 1 ? ['--levels', String(levels), '--workers', String(workers)] : ['--levels', '1'];
        const nat = values['no-native'] ? null
          : run(native, [model, '-o', path.join(out, 'native.dp'), ...flags, ...(values['no-holes'] ? [] : ['--holes'])]);
        const wasm = values['no-wasm'] ? null : run('node', [cli, 'build', model, '-o', path.join(out, 'wasm.dp'), '--json', ...flags]);
        rows.push({ shape, n: (nat ?? wasm).samples, levels, workers: levels > 1 ? workers : 1, nat, wasm });
        if (!values.markdown) printRow(rows.at(-1));
      }
    }
  }
}
if (values.markdown) process.stdout.write(markdownTable(columns.map(([title]) => ({ title, right: true })), rows.map(cells)));
printRatios();
