// Cross-language test vectors (tests/vectors, made by make_vectors.sh): the C++ decoder
// (WebAssembly) and the JS decoder (format/dp_decoder.js) must both reproduce the
// committed expectation for every DP of every file, and both refuse every file of
// tests/vectors/refused.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { loadCore } from '../cli/core_node.js';
import { DPDecoder, decodeDP } from '../format/dp_decoder.js';
import { root } from './cli_helpers.js';
import { assertSameDp } from './dp_compare.js';

const dir = path.join(root, 'tests', 'vectors');
const vectors = readdirSync(dir).filter((f) => f.endsWith('.dp'));
const core = await loadCore();

function expected(name) {
  const lines = readFileSync(path.join(dir, name.replace(/\.dp$/, '.jsonl')), 'utf8').trim().split('\n');
  return { header: JSON.parse(lines[0]), points: lines.slice(1).map((l) => JSON.parse(l)) };
}

// The JS decoder keeps f32 arrays: agree to single precision.
function near(actual, want, what) {
  const tol = 2e-6 * Math.max(1, Math.abs(want));
  assert.ok(Math.abs(actual - want) <= tol, `${what}: ${actual} vs ${want}`);
}

test('the vectors cover the three encodings, both source kinds and fitted parametric sizes', () => {
  const kinds = new Set(vectors.map((f) => { const { header } = expected(f); return `${header.encoding}/${header.source}`; }));
  assert.deepEqual([...kinds].sort(), ['compressed/mesh', 'compressed/parametric', 'packed/mesh', 'packed/parametric', 'raw/mesh', 'raw/parametric']);
  const fitted = vectors.filter((f) => expected(f).header.flags === 1);
  assert.deepEqual(fitted, ['teapot_grid4_fit_compressed.dp', 'teapot_grid4_fit_packed.dp']);
  // their records carry sizes: some DPs shrunk below their eps/delta rectangles
  for (const f of fitted) assert.ok(expected(f).points.some((p) => p.sized), `${f}: a fitted DP with a stored size`);
});

test('the compressed vectors cover references and the previous-DP fallback (FORMAT.md modes 0, 3)', () => {
  const modes = new Set();
  for (const f of vectors.filter((name) => expected(name).header.encoding === 'compressed')) {
    const bytes = readFileSync(path.join(dir, f)), view = new DataView(bytes.buffer, bytes.byteOffset);
    // each chunk's payload opens with the model byte, then the mode byte
    for (let c = 0, at = view.getUint32(60, true); c < view.getUint32(16, true); c++, at += 20 + view.getUint32(at, true)) {
      assert.equal(bytes[at + 20], 1, `${f}: model`);
      modes.add(bytes[at + 21]);
    }
  }
  assert.deepEqual([...modes].sort(), [0, 3]);
});

for (const file of vectors) {
  const bytes = readFileSync(path.join(dir, file));
  const want = expected(file);

  test(`${file}: the C++ decoder reproduces the expected DPs`, () => {
    const r = core.inspect(bytes, file, true);
    assert.ok(r.ok, r.error);
    const got = r.points.trim().split('\n').map((l) => JSON.parse(l));
    assert.deepEqual(got, want.points);
    assert.deepEqual(JSON.parse(r.header), want.header);
  });

  test(`${file}: the JS decoder reproduces the expected DPs`, () => {
    const { header, dps } = decodeDP(bytes);
    assert.equal(dps.count, want.points.length);
    assert.equal(header.dpCount, want.header.dps);
    assert.equal(header.sampleCount, want.header.samples);
    want.points.forEach((p, i) => assertSameDp(dps, i, p, want.header.grid));
  });
}

test('teapot_grid3_material_return.dp holds what it pins: a material that comes back with lower sources, a 2-DP chunk', () => {
  const dec = new DPDecoder();
  const chunks = dec.feed(readFileSync(path.join(dir, 'teapot_grid3_material_return.dp')));
  dec.end();
  assert.deepEqual(chunks.map((c) => c.material), [0, 1, 0]);
  assert.ok(chunks[2].src[0] < chunks[0].src[chunks[0].count - 1]);
  assert.equal(chunks[2].count, 2);
});

// Each refused vector, and what each decoder must say about it (make_order_vectors.js).
const REFUSED = {
  // two consecutive chunks of one material, the second's sources lower
  'teapot_grid3_source_order.dp': { cpp: /source indices out of order/, js: /source index 0 does not increase/ },
  // the first compressed coding (model 0, replaced before a release): an unknown model now
  'compressed_model_0.dp': { cpp: /unknown compressed chunk model/, js: /unknown compressed chunk model/ },
  // 2^24 + 1 materials: refused from the first 64 bytes
  'material_count_cap.dp': {
    cpp: /material_count 16777217 is more than a file may hold \(16777216\) \(at byte 56\)/,
    js: /material_count 16777217 is more than a file may hold \(16777216\) \(at byte 56\)/,
  },
};

test('every refused vector is refused by both decoders, for its reason', () => {
  const refusedDir = path.join(dir, 'refused');
  assert.deepEqual(readdirSync(refusedDir).sort(), Object.keys(REFUSED).sort());
  for (const [file, want] of Object.entries(REFUSED)) {
    const bytes = readFileSync(path.join(refusedDir, file));
    const r = core.inspect(bytes, file, true);
    assert.equal(r.ok, false, `${file}: the C++ decoder accepted it`);
    assert.match(r.error, want.cpp, file);
    assert.throws(() => decodeDP(bytes), want.js, file);
    // streaming, the file's length unknown: the same refusal
    assert.throws(() => new DPDecoder().feed(bytes), want.js, file);
  }
});
