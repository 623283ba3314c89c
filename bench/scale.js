#!/usr/bin/env node
// Build cost against model size (issue 14): per generated model (bench/make_scale_models.js)
// and build mode, the native (dp_native) and WebAssembly (the CLI) build times as CPU time
// (user + system: on a host shared by many jobs wall time swings by 10× and more), the time per
// input sample, the peak memory, the DPs per level and the dense true-surface samples each
// level leaves uncovered (native --holes, coverage.h). One worker: the pool does not exist yet.
//   node bench/scale.js [--sizes 100k,250k,1m] [--shapes torus,bumpy-sphere] [--levels 1,4]
//                       [--no-wasm] [--no-native] [--no-holes]
// Sizes take k and m suffixes (4m and 10m are options, not defaults: minutes each). --levels
// lists the modes: 1 is today's flat build, N > 1 a hierarchy of N levels. Models are cached
// in bench/out/scale/ (ignored by git).
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { makeModel } from './make_scale_models.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const native = path.join(root, 'build', 'native', 'dp_native');
const cli = path.join(root, 'bin', 'diffpoints.js');
const out = path.join(root, 'bench', 'out', 'scale');
const { values } = parseArgs({
  options: {
    sizes: { type: 'string', default: '100k,250k,1m' },
    shapes: { type: 'string', default: 'torus,bumpy-sphere' },
    levels: { type: 'string', default: '1,4' },
    'no-wasm': { type: 'boolean', default: false },
    'no-native': { type: 'boolean', default: false },
    'no-holes': { type: 'boolean', default: false },
  },
});
const count = (s) => Math.round(parseFloat(s) * ({ k: 1e3, m: 1e6 }[s.slice(-1).toLowerCase()] ?? 1));
const sizes = values.sizes.split(',').map(count);
const shapes = values.shapes.split(',');
const modes = values.levels.split(',').map(Number);

const perLevel = (report) => (report.hierarchy ? report.hierarchy.levels.map((l) => l.dps) : [report.dps]);

// The command's JSON report, with cpu_ms: its own (dp_native: up to the end of the build) or
// the process's user + system time from /usr/bin/time (the CLI: node's start and all).
function run(command, args) {
  const times = path.join(out, `time-${process.pid}.txt`);
  const r = spawnSync('/usr/bin/time', ['-f', '%U %S', '-o', times, command, ...args], { encoding: 'utf8', maxBuffer: 1 << 26 });
  if (r.status !== 0) throw new Error(`${path.basename(command)} ${args.join(' ')}: ${r.stderr || r.error}`);
  const report = JSON.parse(r.stdout.trim().split('\n').pop());
  const [user, system] = readFileSync(times, 'utf8').trim().split('\n').pop().split(' ').map(Number);
  report.cpu_ms ??= (user + system) * 1e3;
  return report;
}
const buildMs = (report) => report.cpu_ms;

mkdirSync(out, { recursive: true });
const rows = [];
for (const shape of shapes) {
  for (const n of sizes) {
    const model = path.join(out, `${shape}-${n}.ply`);
    if (!existsSync(model)) writeFileSync(model, makeModel(shape, n));
    for (const levels of modes) {
      const flags = levels > 1 ? ['--levels', String(levels)] : [];
      const nat = values['no-native'] ? null
        : run(native, [model, '-o', path.join(out, 'native.dp'), ...flags, ...(values['no-holes'] ? [] : ['--holes'])]);
      const wasm = values['no-wasm'] ? null : run('node', [cli, 'build', model, '-o', path.join(out, 'wasm.dp'), '--json', ...flags]);
      rows.push({ shape, n: (nat ?? wasm).samples, levels, nat: nat ?? wasm, natMissing: !nat, wasm });
      printRow(rows.at(-1));
    }
  }
}
printRatios();

function header() {
  console.log('times: CPU seconds of the build (native: reading the file … encode; wasm: the whole CLI process); µs/s: per input sample;');
  console.log('native MB: peak RSS of dp_native; wasm MB: the WebAssembly memory after the CLI\'s build (its peak);');
  console.log('DPs and holes per level, finest first (holes: dense samples, 4 a triangle, no rectangle covers); 1 worker');
  console.log(['shape'.padEnd(12), 'vertices'.padStart(9), 'levels'.padStart(6), 'start'.padStart(5), 'native s'.padStart(9),
    'µs/s'.padStart(6), 'nat MB'.padStart(7), 'wasm s'.padStart(8), 'µs/s'.padStart(6), 'wasm MB'.padStart(8),
    '  DPs per level', ' | holes per level'].join(' '));
}

function printRow(r) {
  if (rows.length === 1) header();
  const natMs = r.natMissing ? NaN : buildMs(r.nat), wasmMs = r.wasm ? buildMs(r.wasm) : NaN;
  console.log([r.shape.padEnd(12), String(r.n).padStart(9), String(r.levels).padStart(6),
    String(r.nat.hierarchy ? r.nat.hierarchy.start_doublings : '-').padStart(5),
    (natMs / 1e3).toFixed(2).padStart(9), ((natMs * 1e3) / r.n).toFixed(1).padStart(6),
    (r.natMissing ? NaN : r.nat.peak_memory_bytes / 2 ** 20).toFixed(0).padStart(7),
    (wasmMs / 1e3).toFixed(2).padStart(8), ((wasmMs * 1e3) / r.n).toFixed(1).padStart(6),
    (r.wasm ? r.wasm.peak_memory_bytes / 2 ** 20 : NaN).toFixed(0).padStart(8),
    ' ', perLevel(r.nat).join(' '), '|', (r.nat.uncovered ?? ['-']).join(' ')].join(' '));
}

// Per mode and shape: the time per sample of the largest size over that of the smallest.
function printRatios() {
  console.log('\ntime per sample, largest size over smallest (same run):');
  for (const shape of shapes) {
    for (const levels of modes) {
      const mine = rows.filter((r) => r.shape === shape && r.levels === levels);
      if (mine.length < 2) continue;
      const [a, b] = [mine[0], mine.at(-1)];
      const ratio = (rep) => (buildMs(rep(b)) / b.n) / (buildMs(rep(a)) / a.n);
      const wasm = a.wasm && b.wasm ? ratio((r) => r.wasm).toFixed(2) : '-';
      const nat = a.natMissing ? '-' : ratio((r) => r.nat).toFixed(2);
      console.log(`  ${shape} levels ${levels}: ${b.n} / ${a.n} vertices: native ${nat}, wasm ${wasm}`);
    }
  }
}
