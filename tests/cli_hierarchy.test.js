// `diffpoints build --levels N` and `inspect` on version-2 files, end to end on the WebAssembly
// core: a generated jittered torus (bench/make_scale_models.js), small enough for CI.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, statSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { run, tempDir, lastJsonLine } from './cli_helpers.js';
import { makeModel } from '../bench/make_scale_models.js';

const dir = tempDir();
const model = path.join(dir, 'torus.ply');
writeFileSync(model, makeModel('torus', 20000, 3));
const out = path.join(dir, 'torus.dp');
// nodes of about 64 DPs: the small model's levels cut into many nodes, as a big one's are
const built = run(['build', model, '-o', out, '--levels', '3', '--delta', '0.1', '--eps', '0.05', '--node-dps', '64', '--json']);
const report = built.code === 0 ? lastJsonLine(built.stdout) : null;

const pointsOf = (stdout) => stdout.trim().split('\n').slice(1).map((l) => JSON.parse(l));

test('build --levels 3 reports its levels, nodes, memory and steps', () => {
  assert.equal(built.code, 0, built.stderr);
  assert.equal(report.levels, 3);
  assert.ok(report.nodes > 3, String(report.nodes));
  assert.equal(report.workers, Math.max(1, os.cpus().length), 'one worker a CPU by default');
  assert.ok(report.peak_memory_bytes > 1 << 20);
  assert.equal(report.bytes, statSync(out).size);
  const [l0, l1, l2] = report.hierarchy.levels;
  assert.equal(report.dps, l0.dps);
  assert.ok(l0.dps > l1.dps && l1.dps > l2.dps, JSON.stringify(report.hierarchy.levels));
  assert.deepEqual(report.hierarchy.levels.map((l) => l.delta), [0.1, 0.2, 0.4]);
  assert.ok(report.hierarchy.start_doublings >= 1);
  for (let j = 0; j < report.hierarchy.steps.length; j++) assert.equal(typeof report.timings_ms[`simplify_step_${j}`], 'number');
  assert.equal(typeof report.timings_ms.simplify, 'number');
});

test('by default a level of fewer than 4,096 DPs is one node, each DP stored once', () => {
  const one = path.join(dir, 'one-node.dp');
  const r = run(['build', model, '-o', one, '--levels', '3', '--delta', '0.1', '--eps', '0.05', '--json']);
  assert.equal(r.code, 0, r.stderr);
  const rep = lastJsonLine(r.stdout);
  assert.ok(rep.hierarchy.levels.every((l) => l.dps < 4096), JSON.stringify(rep.hierarchy.levels));
  assert.equal(rep.nodes, 3);
  const inspected = run(['inspect', one, '--json']);
  assert.equal(inspected.code, 0, inspected.stderr);
  const h = lastJsonLine(inspected.stdout);
  assert.equal(h.dps, rep.hierarchy.levels.reduce((s, l) => s + l.dps, 0), 'records: no ring copies');
  assert.ok(rep.bytes < report.bytes, `${rep.bytes} bytes against ${report.bytes} in nodes of 64`);
  assert.equal(run(['build', model, '-o', one, '--node-dps', '0']).code, 2, '--node-dps 0 is a usage error');
});

test('the default build is a hierarchy by the level rule; --levels 1 is the flat version-1 file', () => {
  const auto = path.join(dir, 'auto.dp');
  const a = run(['build', model, '-o', auto, '--delta', '0.1', '--eps', '0.05', '--json']);
  assert.equal(a.code, 0, a.stderr);
  const report = lastJsonLine(a.stdout);
  assert.equal(readFileSync(auto).readUInt16LE(4), 2);
  const dps = report.hierarchy.levels.map((l) => l.dps);
  assert.equal(report.levels, dps.length);
  assert.ok(dps.length >= 2 && dps.length <= 16, String(dps));
  // the rule (docs/HIERARCHY.md): stop once the coarsest is at most 1/32 of level 0, never
  // keeping a level of more than 80% of the one below it
  for (let k = 1; k < dps.length; k++) assert.ok(dps[k] <= 0.8 * dps[k - 1], String(dps));
  for (let k = 1; k < dps.length - 1; k++) assert.ok(32 * dps[k] > dps[0], String(dps));
  report.hierarchy.levels.forEach((l, k) => assert.equal(l.eps, Math.min(1, 0.05 * 4 ** k)));
  const flat = path.join(dir, 'flat.dp');
  const r = run(['build', model, '-o', flat, '--levels', '1', '--json']);
  assert.equal(r.code, 0, r.stderr);
  assert.equal(lastJsonLine(r.stdout).levels, 1);
  assert.equal(lastJsonLine(r.stdout).nodes, 0);
  assert.equal(readFileSync(flat).readUInt16LE(4), 1);
  assert.equal(JSON.parse(run(['inspect', flat]).stdout).version, 1);
});

test('inspect prints the levels and nodes; --points is level 0 on a complete file', () => {
  const h = run(['inspect', out]);
  assert.equal(h.code, 0, h.stderr);
  const header = JSON.parse(h.stdout);
  assert.equal(header.version, 2);
  assert.equal(header.complete, true);
  assert.deepEqual(header.levels.map((l) => l.dps), report.hierarchy.levels.map((l) => l.dps));
  assert.equal(header.nodes.length, report.nodes);
  assert.equal(header.nodes[0].parent, null);
  assert.equal(header.nodes[0].level, 2);
  const p = run(['inspect', out, '--points']);
  assert.equal(p.code, 0, p.stderr);
  assert.equal(p.stderr, '');
  const points = pointsOf(p.stdout);
  assert.equal(points.length, report.dps);
  assert.ok(points.every((d) => d.level === 0));
  const two = pointsOf(run(['inspect', out, '--level', '2']).stdout);
  assert.equal(two.length, report.hierarchy.levels[2].dps);
  assert.ok(two.every((d) => d.level === 2));
  assert.notEqual(run(['inspect', out, '--level', '3']).code, 0);
});

test('inspect --points on a partial download prints the coarser cut and says the file is incomplete', () => {
  const bytes = readFileSync(out);
  const header = JSON.parse(run(['inspect', out]).stdout);
  // Cut in the middle of the first level-0 node: the coarsest two levels are whole.
  const first0 = header.nodes.find((n) => n.level === 0);
  const cut = path.join(dir, 'cut.dp');
  writeFileSync(cut, bytes.subarray(0, first0.offset + Math.floor(first0.bytes / 2)));
  const r = run(['inspect', cut, '--points']);
  assert.equal(r.code, 0, r.stderr);
  assert.match(r.stderr, /incomplete/);
  const points = pointsOf(r.stdout);
  assert.ok(points.length > 0);
  assert.ok(points.every((d) => d.level === 1), 'level 1 stands in where level 0 has not arrived');
  assert.equal(points.length, report.hierarchy.levels[1].dps);
});

test('tiles: 1 and 2 workers write the same bytes, every step cut and mended at its borders', () => {
  // Tiles of at least 0.35 (4 rings: 0.57 here) cut the torus (2.8 × 2.8 × 0.8) at the first step.
  const args = (workers, file) => ['build', model, '-o', file, '--levels', '3', '--delta', '0.1', '--eps', '0.05',
    '--tile-size', '0.35', '--workers', String(workers), '--json'];
  const files = [1, 2].map((w) => path.join(dir, `tiled-${w}.dp`));
  const reports = [1, 2].map((w, k) => {
    const r = run(args(w, files[k]));
    assert.equal(r.code, 0, r.stderr);
    return lastJsonLine(r.stdout);
  });
  assert.deepEqual(reports.map((r) => r.workers), [1, 2]);
  const first = reports[0].hierarchy.steps[0];
  assert.ok(first.tiles > 8, JSON.stringify(first));
  assert.ok(first.tile_size >= 0.35, String(first.tile_size));
  assert.ok(readFileSync(files[0]).equals(readFileSync(files[1])), '1 and 2 workers differ');
  assert.deepEqual(reports[1].hierarchy.steps.map((s) => s.dps), reports[0].hierarchy.steps.map((s) => s.dps));
});

test('build refuses a bad --workers or --tile-size', () => {
  for (const bad of ['--workers=0', '--workers=1.5', '--tile-size=-1', '--tile-size=0', '--tile-size=x']) {
    const r = run(['build', model, '-o', path.join(dir, 'bad.dp'), '--levels', '2', bad]);
    assert.equal(r.code, 2, `${bad}: ${r.stderr}`);
    assert.match(r.stderr, new RegExp(bad.split('=')[0]));
  }
});
