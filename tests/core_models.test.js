// The WebAssembly core (node flavour) on every shared model and on exact geometry:
// the same sources as the native ctest suite, checked where they actually ship.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { loadCore } from '../cli/core_node.js';
import { models } from './cli_helpers.js';
import { nurbsSphereObj } from './nurbs_fixtures.js';

const core = await loadCore();

function build(bytes, name, options = {}) {
  const r = core.build(bytes, name, { simplify: false, ...options }, undefined);
  if (!r.ok) throw new Error(r.error);
  return { report: JSON.parse(r.report), file: r.file };
}

function points(file, name) {
  const r = core.inspect(file, name, true);
  assert.ok(r.ok, r.error);
  return r.points.trim().split('\n').map((l) => JSON.parse(l));
}

const meshes = [
  ['stanford-bunny.obj', 34834, 69451],
  ['igea.ply', 134345, 268686],
  ['fandisk.obj', 6475, 12946],
  ['spot.obj', 2930, 5856],
  ['suzanne.obj', 510, 967],
];
for (const [file, vertices, faces] of meshes) {
  test(`${file} loads in WebAssembly with ${vertices} vertices and ${faces} faces`, () => {
    const { report } = build(readFileSync(path.join(models, file)), file);
    assert.equal(report.mesh.vertices, vertices);
    assert.equal(report.mesh.faces, faces);
    assert.equal(report.dps, vertices);
  });
}

test('teapot.bpt: 32 patches, 156,800 samples at the paper\'s grid 70', () => {
  const { report } = build(readFileSync(path.join(models, 'teapot.bpt')), 'teapot.bpt');
  assert.equal(report.patches, 32);
  assert.equal(report.samples, 156800);
});


test('a rational NURBS sphere has |ku| = |kv| = 1/R at every sample, poles included', () => {
  const R = 2.5;
  const { file } = build(Buffer.from(nurbsSphereObj(R)), 'sphere.obj', { grid: 12, raw: true });
  const dps = points(file, 'sphere.dp');
  assert.equal(dps.length, 144);
  for (const p of dps) {
    // The raw file stores f32: 1e-6 is its precision, the core itself is exact to ~1e-9 (ctest).
    assert.ok(Math.abs(Math.abs(p.ku) - 1 / R) < 1e-6 / R, `ku ${p.ku}`);
    assert.ok(Math.abs(p.kv - p.ku) < 1e-6 / R, `kv ${p.kv}`);
    const radial = p.x.map((c) => c / R);
    const dot = radial.reduce((s, c, k) => s + c * p.n[k], 0);
    assert.ok(Math.abs(Math.abs(dot) - 1) < 1e-5, `normal ${p.n} at ${p.x}`);
  }
});

// The reference geometry the page draws (wasm/src/reference_geometry.h).
function unitNormals(g) {
  for (let i = 0; i < g.normal.length; i += 3) {
    const l = Math.hypot(g.normal[i], g.normal[i + 1], g.normal[i + 2]);
    if (!(Math.abs(l - 1) < 1e-6)) return `normal ${i / 3} has length ${l}`;
  }
  return null;
}

test('build returns the repaired mesh as the reference geometry, as referenceGeometry reads it', () => {
  const bytes = readFileSync(path.join(models, 'spot.obj'));
  const r = core.build(bytes, 'spot.obj', { simplify: false, reference: true }, undefined);
  assert.ok(r.ok, r.error);
  const g = r.reference;
  const report = JSON.parse(r.report);
  assert.ok(g.position instanceof Float32Array && g.normal instanceof Float32Array && g.index instanceof Uint32Array);
  assert.equal(g.position.length, 3 * report.mesh.vertices);
  assert.equal(g.index.length, 3 * report.mesh.faces);
  assert.equal(g.doubleSided, false);
  assert.ok(g.index.every((v) => v < report.mesh.vertices));
  assert.equal(unitNormals(g), null);
  // closed and outward: the signed volume Σ a·(b × c)/6 is positive
  let volume = 0;
  for (let t = 0; t < g.index.length; t += 3) {
    const [a, b, c] = [0, 1, 2].map((k) => Array.from(g.position.subarray(3 * g.index[t + k], 3 * g.index[t + k] + 3)));
    volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  assert.ok(volume > 0, `volume ${volume}`);
  const alone = core.referenceGeometry(bytes, 'spot.obj');
  assert.ok(alone.ok, alone.error);
  for (const k of ['position', 'normal', 'index']) assert.deepEqual(alone.reference[k], g[k], k);
  assert.equal(core.build(bytes, 'spot.obj', { simplify: false }, undefined).reference, undefined, 'only when asked');
});

test('the reference geometry of patches: teapot.bpt and a NURBS sphere, tessellated 48 × 48 a patch', () => {
  const t = core.referenceGeometry(readFileSync(path.join(models, 'teapot.bpt')), 'teapot.bpt');
  assert.ok(t.ok, t.error);
  assert.deepEqual([t.reference.position.length / 3, t.reference.index.length / 3, t.reference.doubleSided], [32 * 49 * 49, 32 * 2 * 48 * 48, true]);
  assert.equal(unitNormals(t.reference), null);
  const R = 2.5;
  const s = core.referenceGeometry(Buffer.from(nurbsSphereObj(R)), 'sphere.obj').reference;
  assert.equal(s.index.length / 3, 2 * 48 * 48);
  assert.equal(unitNormals(s), null);
  for (let i = 0; i < s.position.length; i += 3) {
    const p = s.position.subarray(i, i + 3), n = s.normal.subarray(i, i + 3);
    const r = Math.hypot(...p);
    assert.ok(Math.abs(r - R) < 1e-6 * R, `vertex ${i / 3} at radius ${r}`);
    // the exact normal is radial (either way round: a patch's orientation is its own), poles included
    assert.ok(Math.abs(Math.abs((p[0] * n[0] + p[1] * n[1] + p[2] * n[2]) / r) - 1) < 1e-5, `normal ${[...n]} at ${[...p]}`);
  }
  const bad = core.referenceGeometry(Buffer.from('ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n'), 'broken.ply');
  assert.equal(bad.ok, false);
  assert.match(bad.error, /^broken\.ply: /);
});

const malformed = [
  ['bad-knots.obj', 'cstype bspline\ndeg 1 1\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nsurf 0 1 0 1 1 2 3 4\nparm u 0 1 0.5 1\nparm v 0 0 1 1\nend\n', /knot/],
  ['absurd.ply', 'ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n', /absurd\.ply/],
  ['absurd.bpt', '1000000000000\n3 3\n', /absurd\.bpt/],
  ['nan.bpt', '1\n1 1\n0 0 0\n1 0 nan\n0 1 0\n1 1 0\n', /nan\.bpt/],
  ['short.stl', 'solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n', /short\.stl/],
  ['faceless.off', 'OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n', /faces/],
];
for (const [name, text, reason] of malformed) {
  test(`malformed ${name} is refused with a reason`, () => {
    const r = core.build(Buffer.from(text, 'latin1'), name, {}, undefined);
    assert.equal(r.ok, false);
    assert.match(r.error, reason);
    assert.match(r.error, new RegExp(name.replace('.', '\\.')));
  });
}
