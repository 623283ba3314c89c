// `diffpoints build` and `inspect` end to end on the WebAssembly core.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync, statSync } from 'node:fs';
import path from 'node:path';
import { run, models, tempDir, lastJsonLine } from './cli_helpers.js';

const dir = tempDir();

test('the teapot at grid 70 gives the paper\'s 156,800 DPs with timings per stage', () => {
  const out = path.join(dir, 'teapot.dp');
  const r = run(['build', path.join(models, 'teapot.bpt'), '-o', out, '--no-simplify', '--json']);
  assert.equal(r.code, 0, r.stderr);
  const report = lastJsonLine(r.stdout);
  assert.equal(report.samples, 156800);
  assert.equal(report.dps, 156800);
  assert.equal(report.bytes, statSync(out).size);
  assert.equal(report.eps, 0.02);
  assert.ok(report.delta > 0);
  for (const stage of ['parse', 'curvature', 'sizing', 'encode']) {
    assert.equal(typeof report.timings_ms[stage], 'number', stage);
  }
  // 13 bytes a DP, no size byte on parametric DPs, plus a source bitmask of 1 bit a sample.
  assert.ok(report.bytes_per_dp > 13 && report.bytes_per_dp < 13.3, String(report.bytes_per_dp));
  const raw = run(['build', path.join(models, 'teapot.bpt'), '-o', path.join(dir, 'raw.dp'), '--no-simplify', '--raw', '--json']);
  assert.equal(raw.code, 0, raw.stderr);
  // 62 bytes + the size tag, and the same source coding.
  const rawReport = lastJsonLine(raw.stdout);
  assert.ok(rawReport.bytes_per_dp > 63 && rawReport.bytes_per_dp < 63.3, String(rawReport.bytes_per_dp));

  const h = run(['inspect', out]);
  assert.equal(h.code, 0, h.stderr);
  const header = JSON.parse(h.stdout);
  assert.equal(header.dps, 156800);
  assert.equal(header.grid, 70);
  assert.equal(header.source, 'parametric');
});

test('inspect --points decodes unit frames, |ku| >= |kv| and rectangles from eps/delta', () => {
  const out = path.join(dir, 'teapot10.dp');
  assert.equal(run(['build', path.join(models, 'teapot.bpt'), '-o', out, '--grid', '10', '--no-simplify']).code, 0);
  const r = run(['inspect', out, '--points']);
  assert.equal(r.code, 0, r.stderr);
  const lines = r.stdout.trim().split('\n');
  const header = JSON.parse(lines[0]);
  const points = lines.slice(1).map((l) => JSON.parse(l));
  assert.equal(points.length, 32 * 100);
  const s = Math.sqrt(2 * header.eps - header.eps ** 2);
  for (const p of points) {
    assert.equal(p.src.length, 3);
    for (const k of ['u', 'v', 'n']) assert.ok(Math.abs(Math.hypot(...p[k]) - 1) < 1e-5, k);
    assert.ok(Math.abs(p.ku) >= Math.abs(p.kv) - 1e-6);
    const a = p.ku === 0 ? header.delta : Math.min(header.delta, s / Math.abs(p.ku));
    assert.ok(Math.abs(p.a - a) <= 1e-5 * Math.max(1, a), `a ${p.a} vs ${a}`);
  }
  assert.deepEqual(points[0].src, [0, 0, 0]);
});

test('a mesh builds with one DP per vertex and the enlarged sizes stored', () => {
  const out = path.join(dir, 'spot.dp');
  const r = run(['build', path.join(models, 'spot.obj'), '-o', out, '--no-simplify', '--json']);
  assert.equal(r.code, 0, r.stderr);
  const report = lastJsonLine(r.stdout);
  assert.equal(report.source, 'mesh');
  assert.equal(report.dps, 2930);
  assert.ok(report.enlarged_dps > 0);
  const taubin = run(['build', path.join(models, 'spot.obj'), '-o', out, '--no-simplify', '--json', '--curvature', 'taubin']);
  assert.equal(taubin.code, 0, taubin.stderr);
});

test('build simplifies by default and reports before and after (the flat file)', () => {
  const out = path.join(dir, 'fandisk.dp');
  const r = run(['build', path.join(models, 'fandisk.obj'), '-o', out, '--levels', '1', '--json']);
  assert.equal(r.code, 0, r.stderr);
  const report = lastJsonLine(r.stdout);
  assert.equal(report.dps_before, 6475);
  assert.equal(report.dps_after, report.dps);
  assert.ok(report.dps_after < report.dps_before && report.dps_after > 0.2 * report.dps_before, String(report.dps_after));
  assert.equal(typeof report.timings_ms.simplify, 'number');
  const h = JSON.parse(run(['inspect', out]).stdout);
  assert.equal(h.dps, report.dps_after);
  assert.equal(h.samples, 6475);
  assert.equal(run(['build', path.join(models, 'fandisk.obj'), '-o', out, '--neighbours', '12']).code, 2);
});

const bad = [
  ['empty.obj', '', /empty/],
  ['missing.ply', null, /no such file/],
  ['garbage.bpt', 'hello world\n', /garbage\.bpt/],
  ['nan.obj', 'v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n', /nan\.obj/],
  ['range.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n', /range\.obj/],
  ['truncated.ply', 'ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nproperty float y\nproperty float z\nelement face 10\nproperty list uchar int vertex_indices\nend_header\n\x01\x02', /truncated\.ply/],
  ['model.xyz', '1 2 3\n', /unsupported/],
];
for (const [name, content, reason] of bad) {
  test(`bad input ${name} exits non-zero with a one-line reason`, () => {
    const file = path.join(dir, name);
    if (content !== null) writeFileSync(file, content, 'latin1');
    const r = run(['build', file, '-o', path.join(dir, 'bad.dp'), '--no-simplify']);
    assert.equal(r.code, 1, r.stdout + r.stderr);
    const lines = r.stderr.trim().split('\n');
    assert.equal(lines.length, 1, r.stderr);
    assert.match(lines[0], reason);
    assert.doesNotMatch(r.stderr, /Aborted|RuntimeError|at Object/);
  });
}

test('inspect refuses a file that is not a .dp', () => {
  const file = path.join(dir, 'fake.dp');
  writeFileSync(file, 'not a dp file at all, just text that goes on for more than sixty-four bytes ....');
  const r = run(['inspect', file]);
  assert.equal(r.code, 1);
  assert.match(r.stderr, /fake\.dp.*magic/);
});

test('bad options are usage errors', () => {
  const model = path.join(models, 'spot.obj');
  assert.equal(run(['build', model, '--eps', 'abc', '--no-simplify']).code, 2);
  assert.equal(run(['build', model, '--curvature', 'magic', '--no-simplify']).code, 2);
  const r = run(['build', model, '--eps', '3', '--no-simplify', '-o', path.join(dir, 'e.dp')]);
  assert.equal(r.code, 1);
  assert.match(r.stderr, /eps/);
});
