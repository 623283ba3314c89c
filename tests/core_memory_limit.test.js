// A mesh the core cannot build within its memory is refused before its big allocations, with
// what it needs (wasm/src/build_pipeline.cpp, check_mesh_memory): from a PLY header's vertex
// count before the soup is read, from the soup for other formats. The page passes a limit
// from navigator.deviceMemory; the core's own is WebAssembly's 4 GB. The app's levels -1
// builds what is big as a hierarchy, in tiles.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { callCore } from '../cli/core_node.js';
import { models } from './cli_helpers.js';
import { makeModel } from '../bench/make_scale_models.js';

const igea = readFileSync(path.join(models, 'igea.ply'));
const bunny = readFileSync(path.join(models, 'stanford-bunny.obj'));

test('a flat build over the limit is refused with what it and a hierarchy need', async () => {
  // 134,345 vertices: about 148 MB flat, 17 MB as a hierarchy
  await assert.rejects(callCore('build', igea, 'igea.ply', { levels: 1, memoryLimit: 50e6 }, undefined),
    /^Error: igea\.ply: a mesh of 134345 vertices needs about 148 MB to build as one flat level \(as a hierarchy, the default, about 17 MB\), more than the 50 MB this build may use$/);
  await assert.rejects(callCore('build', bunny, 'bunny.obj', { levels: 1, memoryLimit: 20e6 }, undefined),
    /bunny\.obj: a mesh of \d+ vertices needs about \d+ MB to build as one flat level/);
});

test('a hierarchy within the limit builds; over it, it is refused too', async () => {
  const r = await callCore('build', igea, 'igea.ply', { levels: 0, memoryLimit: 50e6 }, undefined);
  assert.ok(JSON.parse(r.report).dps > 0);
  await assert.rejects(callCore('build', igea, 'igea.ply', { levels: 0, memoryLimit: 10e6 }, undefined),
    /^Error: igea\.ply: a mesh of 134345 vertices needs about 17 MB to build, more than the 10 MB this build may use$/);
});

test('levels -1 (the app\'s): a small mesh flat, one over 2^18 vertices a hierarchy in tiles', async () => {
  const small = await callCore('build', igea, 'igea.ply', { levels: -1, fit: true, compress: true }, undefined);
  const flat = await callCore('build', igea, 'igea.ply', { levels: 1, fit: true, compress: true }, undefined);
  assert.ok(Buffer.from(small.file).equals(Buffer.from(flat.file)), 'Igea (134k vertices) flat, as --levels 1');
  const big = Buffer.from(makeModel('torus', 300000, 5));
  const r = await callCore('build', big, 'torus.ply', { levels: -1 }, undefined);
  const report = JSON.parse(r.report);
  assert.ok(report.samples > 2 ** 18, String(report.samples));
  assert.ok(report.hierarchy.levels.length > 1, JSON.stringify(report.hierarchy.levels));
  assert.ok(report.timings_ms.tiles > 0, 'built in tiles');
  assert.equal(Buffer.from(r.file).readUInt16LE(4), 2, 'a version-2 file');
});
