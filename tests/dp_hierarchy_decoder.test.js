// The JS reader of version-2 files (format/dp_hierarchy_decoder.js, format/dp_cut.js) against
// the C++ one (wasm/src/dp_file_v2.cpp through the WebAssembly core's inspect --points): on
// hierarchies built by the core, whole, cut short anywhere and corrupted, both keep the same
// nodes, say the same file is incomplete and draw the same cut, record for record.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { loadCore } from '../cli/core_node.js';
import { makeModel } from '../bench/make_scale_models.js';
import { DPDecoder } from '../format/dp_decoder.js';
import { DPFormatError } from '../format/dp_format_error.js';
import { DPHierarchyDecoder, decodeHierarchy } from '../format/dp_hierarchy_decoder.js';
import { cutRecords, drawnCut } from '../format/dp_cut.js';
import { models, run, tempDir } from './cli_helpers.js';
import { assertSameDp } from './dp_compare.js';

const dir = tempDir();
const core = await loadCore();

function build(name, model, args) {
  const out = path.join(dir, `${name}.dp`);
  const r = run(['build', model, '-o', out, '--levels', '3', '--node-dps', '64', ...args]);
  assert.equal(r.code, 0, r.stderr);
  return readFileSync(out);
}

const torusModel = path.join(dir, 'torus.ply');
writeFileSync(torusModel, makeModel('torus', 20000, 3));
const files = {
  torus: build('torus', torusModel, ['--delta', '0.1', '--eps', '0.05']),
  teapot: build('teapot', path.join(models, 'teapot.bpt'), ['--grid', '6']),
};

// Both readers on the same bytes: the same nodes present, the same cut, the same records.
function assertSameCut(bytes, what) {
  const r = core.inspect(bytes, what, true);
  assert.ok(r.ok, `${what}: ${r.error}`);
  const cHeader = JSON.parse(r.header);
  const points = r.points.trim() === '' ? [] : r.points.trim().split('\n').map((l) => JSON.parse(l));
  const dec = decodeHierarchy(bytes);
  assert.deepEqual(dec.present, cHeader.nodes.map((n) => n.present), `${what}: nodes present`);
  assert.equal(dec.incomplete !== null, r.incomplete !== undefined, `${what}: ${dec.incomplete} / ${r.incomplete}`);
  const records = cutRecords(dec.nodes, dec.nodeDps, drawnCut(dec.nodes, dec.present));
  assert.equal(records.length, points.length, `${what}: DPs in the cut`);
  records.forEach(({ level, node, k }, i) => {
    assert.equal(level, points[i].level, `${what}: level of DP ${i}`);
    assertSameDp(dec.nodeDps[node], k, points[i], cHeader.grid, `${what} DP ${i}`);
  });
  return { dec, points, cHeader };
}

for (const [name, bytes] of Object.entries(files)) {
  test(`${name}: the whole file's cut is level 0, as inspect --points prints it`, () => {
    const { dec, points, cHeader } = assertSameCut(bytes, name);
    assert.equal(dec.incomplete, null);
    assert.equal(dec.header.levels.length, 3);
    assert.deepEqual(dec.header.levels.map((l) => l.dpCount), cHeader.levels.map((l) => l.dps));
    assert.deepEqual(dec.nodes.map((n) => [n.parent === 0xffffffff ? null : n.parent, n.offset, n.bytes, n.dpCount, n.level]),
      cHeader.nodes.map((n) => [n.parent, n.offset, n.bytes, n.dps, n.level]));
    assert.ok(points.length > 0 && points.every((p) => p.level === 0));
    assert.equal(points.length, cHeader.levels[0].dps);
  });

  test(`${name}: cut short anywhere, both readers keep the same nodes and draw the same cut`, () => {
    const { header } = decodeHierarchy(bytes);
    const firstOf = (level) => header.nodes.find((n) => n.level === level && n.bytes > 0);
    const ends = [
      header.headerBytes, header.headerBytes + 1,
      firstOf(1).offset, firstOf(1).offset + (firstOf(1).bytes >> 1),
      firstOf(0).offset, firstOf(0).offset + (firstOf(0).bytes >> 1),
      ...[0.05, 0.1, 0.25, 0.5, 0.75, 0.99].map((f) => Math.floor(bytes.length * f)),
    ].filter((end) => end >= header.headerBytes); // inside the header: refused, below
    const levelsSeen = new Set();
    for (const end of ends) {
      const { dec, points } = assertSameCut(bytes.subarray(0, end), `${name} cut at ${end}`);
      assert.match(dec.incomplete, /cut short/);
      for (const p of points) levelsSeen.add(p.level);
    }
    assert.deepEqual([...levelsSeen].sort(), [0, 1, 2], 'partial files draw coarser levels where finer ones are missing');
    const inHeader = bytes.subarray(0, header.headerBytes - 1);
    assert.equal(core.inspect(inHeader, name, true).ok, false, 'a header cut short: the C++ reader refuses');
    assert.throws(() => decodeHierarchy(inHeader), DPFormatError, 'and the JS one');
  });

  test(`${name}: a corrupted node stops the file there, both readers alike`, () => {
    const { header } = decodeHierarchy(bytes);
    const victim = header.nodes.filter((n) => n.bytes > 0)[5];
    const bad = Uint8Array.from(bytes);
    bad[victim.offset + victim.bytes - 3] ^= 0x5a;
    const { dec } = assertSameCut(bad, `${name} corrupted in node ${victim.index}`);
    assert.match(dec.incomplete, new RegExp(`checksum mismatch.*node ${victim.index} `));
    assert.equal(dec.present.indexOf(false), victim.index);
  });
}

test('nodes fed byte by byte come out in file order as the whole file gives them', () => {
  const bytes = files.torus;
  const dec = new DPHierarchyDecoder({ totalBytes: bytes.length });
  const order = [];
  for (let at = 0; at < bytes.length; at += 97) for (const n of dec.feed(bytes.subarray(at, at + 97))) order.push(n.index);
  dec.end();
  assert.equal(dec.incomplete, null);
  assert.deepEqual(order, dec.nodes.map((n) => n.index));
});

test('nodes added out of order (HTTP Range) decode as in the stream; a wrong range is refused', () => {
  const bytes = files.torus;
  const whole = decodeHierarchy(bytes);
  const dec = new DPHierarchyDecoder();
  dec.feed(bytes.subarray(0, whole.header.headerBytes));
  for (const n of [...dec.nodes].reverse()) {
    const got = dec.addNode(n.index, bytes.subarray(n.offset, n.offset + n.bytes));
    assert.equal(got.error, undefined);
  }
  assert.deepEqual(dec.present, whole.present);
  dec.nodes.forEach((n, i) => assert.deepEqual(dec.nodeDps[i]?.position, whole.nodeDps[i]?.position));
  const n = dec.nodes.find((m) => m.bytes > 0);
  const fresh = new DPHierarchyDecoder();
  fresh.feed(bytes.subarray(0, whole.header.headerBytes));
  assert.ok(fresh.addNode(n.index, bytes.subarray(n.offset, n.offset + n.bytes - 1)).error instanceof DPFormatError);
  assert.ok(fresh.addNode(n.index, bytes.subarray(n.offset + 1, n.offset + n.bytes + 1)).error instanceof DPFormatError);
  assert.equal(fresh.present[n.index], false);
});

test('a bad header or node table, and trailing bytes, refuse the whole file', () => {
  const bytes = files.torus;
  const { header } = decodeHierarchy(bytes);
  const refuse = (b, re) => assert.throws(() => decodeHierarchy(b), (e) => e instanceof DPFormatError && re.test(e.message));
  refuse(bytes.subarray(0, header.headerBytes - 1), /exceeds the file/);
  const flipped = Uint8Array.from(bytes);
  flipped[header.headerBytes - 10] ^= 1;
  refuse(flipped, /header checksum/);
  refuse(Buffer.concat([bytes, Buffer.from([0])]), /trailing bytes/);
  assert.throws(() => new DPDecoder().feed(bytes), /version-2 file/);
});
