// Cross-language test vectors (tests/vectors, made by make_vectors.sh): the C++ decoder
// (WebAssembly) and the JS decoder (web/render/dp_decoder.js) must both reproduce the
// committed expectation for every DP of every file.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { loadCore } from '../cli/core_node.js';
import { decodeDP } from '../web/render/dp_decoder.js';
import { root } from './cli_helpers.js';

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
    want.points.forEach((p, i) => {
      const src = Array.isArray(p.src) ? (p.src[0] * want.header.grid + p.src[1]) * want.header.grid + p.src[2] : p.src;
      assert.equal(dps.src[i], src, `src of DP ${i}`);
      for (const [key, field] of [['x', 'position'], ['u', 'u'], ['v', 'v'], ['n', 'n']]) {
        for (let k = 0; k < 3; k++) near(dps[field][3 * i + k], p[key][k], `${key}[${k}] of DP ${i}`);
      }
      for (const key of ['ku', 'kv', 'a', 'b']) near(dps[key][i], p[key], `${key} of DP ${i}`);
      assert.equal(dps.sized[i], p.sized ? 1 : 0, `sized of DP ${i}`);
      for (let k = 0; k < 3; k++) {
        assert.equal(dps.diffuse[3 * i + k], p.diffuse[k]);
        assert.equal(dps.specular[3 * i + k], p.specular[k]);
      }
    });
  });
}
