// The compressed encoding (docs/FORMAT.md "Compressed chunk") through the node core and the
// JS decoder (format/compressed_chunk.js): the core's compressed files decode in JS to what
// the C++ decoder gives, within the bounds of the same build written raw (exact f32 values),
// and a file cut short streams every chunk that has arrived whole.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { callCore } from '../cli/core_node.js';
import { decodeCompressedChunk } from '../format/compressed_chunk.js';
import { DPDecoder, decodeDP } from '../format/dp_decoder.js';
import { DPFormatError } from '../format/dp_format_error.js';
import { models, run, tempDir } from './cli_helpers.js';

const DEG = 180 / Math.PI;
const build = async (model, options) => {
  const r = await callCore('build', readFileSync(path.join(models, model)), model, options, undefined);
  return { file: new Uint8Array(r.file), report: JSON.parse(r.report) };
};
const angle = (a, i, b, j, axis) => {
  const dot = a[3 * i] * b[3 * j] + a[3 * i + 1] * b[3 * j + 1] + a[3 * i + 2] * b[3 * j + 2];
  return Math.acos(Math.min(1, axis ? Math.abs(dot) : dot)) * DEG;
};

// A fitted parametric build (sized records) and meshes, several chunks or materials; between
// them the writer picks each of the four prediction modes (asserted below).
const cases = [
  ['teapot.bpt', { grid: 20, fit: true }],
  ['spot.obj', { fit: true }],
  ['fandisk.obj', {}],
  ['suzanne.obj', {}],
];
const modesSeen = new Set();

// The mode byte of every chunk (the payload's second byte, docs/FORMAT.md "Compressed chunk").
function chunkModes(file) {
  const view = new DataView(file.buffer, file.byteOffset), modes = [];
  for (let c = 0, at = view.getUint32(60, true); c < view.getUint32(16, true); c++, at += 20 + view.getUint32(at, true)) {
    modes.push(file[at + 21]);
  }
  return modes;
}

for (const [model, options] of cases) {
  test(`${model}: compressed decodes within the bounds of the raw build, as the C++ decoder does`, async () => {
    const raw = await build(model, { ...options, raw: true });
    const packed = await build(model, options);
    const compressed = await build(model, { ...options, compress: true });
    assert.equal(compressed.report.encoding, 'compressed');
    assert.equal(packed.report.encoding, 'packed');
    assert.ok(compressed.report.bytes < 0.8 * packed.report.bytes, `${compressed.report.bytes} vs ${packed.report.bytes} bytes`);
    for (const m of chunkModes(compressed.file)) modesSeen.add(m);
    const { header, dps } = decodeDP(compressed.file);
    assert.equal(header.encodingName, 'compressed');
    const exact = decodeDP(raw.file).dps;
    assert.equal(dps.count, exact.count);
    const at = new Map(Array.from(exact.src, (s, i) => [s, i]));
    const step = [0, 1, 2].map((c) => (header.bboxMax[c] - header.bboxMin[c]) / 65535);
    // both files hold f32 positions: up to an f32 step of the box's largest coordinate apart
    const f32 = [0, 1, 2].map((c) => Math.max(Math.abs(header.bboxMin[c]), Math.abs(header.bboxMax[c])) * 2 ** -23);
    let worst = { position: 0, u: 0, n: 0, ku: 0 };
    for (let i = 0; i < dps.count; i++) {
      const j = at.get(dps.src[i]);
      assert.ok(j !== undefined, `DP ${i}: source ${dps.src[i]} is not in the raw file`);
      for (let c = 0; c < 3; c++) {
        if (step[c] > 0) worst.position = Math.max(worst.position, (Math.abs(dps.position[3 * i + c] - exact.position[3 * j + c]) - f32[c]) / step[c]);
      }
      worst.u = Math.max(worst.u, angle(dps.u, i, exact.u, j, true));
      worst.n = Math.max(worst.n, angle(dps.n, i, exact.n, j, false));
      if (exact.ku[j] !== 0) worst.ku = Math.max(worst.ku, Math.abs(dps.ku[i] - exact.ku[j]) / Math.abs(exact.ku[j]));
    }
    // f32 outputs: a little slack on top of the coding's bounds
    assert.ok(worst.position <= 0.5 + 1e-6, `position ${worst.position} steps`);
    assert.ok(worst.u <= 0.6 + 0.01 && worst.n <= 0.6 + 0.01, `u ${worst.u}°, n ${worst.n}°`);
    assert.ok(worst.ku <= 1e-3 + 1e-6, `ku ${worst.ku}`);

    const cpp = (await callCore('inspect', compressed.file, model, true)).points.trim().split('\n').map((l) => JSON.parse(l));
    assert.equal(cpp.length, dps.count);
    cpp.forEach((p, i) => {
      for (const [key, field] of [['x', 'position'], ['u', 'u'], ['v', 'v'], ['n', 'n']]) {
        for (let k = 0; k < 3; k++) {
          assert.ok(Math.abs(dps[field][3 * i + k] - p[key][k]) <= 2e-6 * Math.max(1, Math.abs(p[key][k])), `${key} of DP ${i}`);
        }
      }
      for (const key of ['ku', 'kv', 'a', 'b']) assert.ok(Math.abs(dps[key][i] - p[key]) <= 2e-6 * Math.max(1, Math.abs(p[key])), `${key} of DP ${i}`);
      assert.equal(dps.sized[i], p.sized ? 1 : 0);
    });
  });
}

test('a field whose table the chunk leaves out is refused, whatever the rANS state', () => {
  // model 1, mode 0, twelve empty tables, a 4-byte stream whose state 2^23 has slot 0: the
  // first DP's first field (table 2) has no table. A zero frequency there once zeroed the
  // state, and renormalising never ended (found by bench/fuzz_js_decoder.js --reseal).
  const payload = Uint8Array.of(1, 0, ...new Array(12).fill(0), 4, 0x00, 0x80, 0x00, 0x00);
  const h = { bboxMin: [0, 0, 0], bboxMax: [1, 1, 1], diagonal: Math.sqrt(3), sampleCount: 10, sizedRecords: false };
  const o = { src: new Uint32Array(1), position: new Float32Array(3), u: new Float32Array(3), v: new Float32Array(3), n: new Float32Array(3), ku: new Float32Array(1), kv: new Float32Array(1) };
  assert.throws(() => decodeCompressedChunk(payload, 0, payload.length, 1, 0, h, o, new Uint8Array(1), new Uint8Array(1), (at, m) => { throw new Error(m); }),
    /compressed chunk codes a field its tables leave out/);
});

test('the cases above exercise all four prediction modes in both decoders', () => {
  assert.deepEqual([...modesSeen].sort(), [0, 1, 2, 3]);
});

test('a compressed file cut short streams every whole chunk, with the values of the whole file', async () => {
  const { file } = await build('teapot.bpt', { grid: 20, simplify: false, compress: true });
  const whole = new DPDecoder({ totalBytes: file.length }).feed(file);
  assert.ok(whole.length >= 3, `${whole.length} chunks`);
  const ends = [];
  let at = new DataView(file.buffer, file.byteOffset).getUint32(60, true);
  for (let c = 0; c < whole.length; c++) {
    at += 20 + new DataView(file.buffer, file.byteOffset).getUint32(at, true);
    ends.push(at);
  }
  for (const cut of [ends[0] - 1, ends[0], ends[1] + 7, ends[whole.length - 2]]) {
    const dec = new DPDecoder();
    const got = dec.feed(file.subarray(0, cut));
    const expect = ends.filter((e) => e <= cut).length;
    assert.equal(got.length, expect, `cut at ${cut}`);
    got.forEach((c, k) => {
      for (const field of ['src', 'position', 'u', 'v', 'n', 'ku', 'kv', 'a', 'b']) assert.deepEqual(c[field], whole[k][field]);
    });
    assert.throws(() => dec.end(), (e) => e instanceof DPFormatError && /truncated/.test(e.message));
  }
});

test('build --compress writes a compressed file; --raw with --compress is refused', () => {
  const dir = tempDir();
  const out = path.join(dir, 'spot.dp');
  const r = run(['build', path.join(models, 'spot.obj'), '--compress', '--levels', '1', '-o', out, '--json']);
  assert.equal(r.code, 0, r.stderr);
  assert.equal(JSON.parse(r.stdout).encoding, 'compressed');
  assert.equal(decodeDP(readFileSync(out)).header.encodingName, 'compressed');
  const both = run(['build', path.join(models, 'spot.obj'), '--compress', '--raw', '-o', out]);
  assert.notEqual(both.code, 0);
  assert.match(both.stderr, /--raw and --compress/);
});
