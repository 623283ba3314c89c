// Files whose fields are finite and whose checksums hold, but whose decoded values are not
// drawable (issue 13, defect 3): both decoders, the JS one (which the server validates
// uploads with) and the C++ one (WebAssembly: the CLI's inspect), refuse each.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { loadCore } from '../cli/core_node.js';
import { decodeDP } from '../format/dp_decoder.js';
import { DPFormatError } from '../format/dp_format_error.js';
import { encodeDP, resealDP } from './dp_encoder.js';
import { root } from './cli_helpers.js';

const core = await loadCore();
const packed = readFileSync(path.join(root, 'tests', 'vectors', 'suzanne_packed.dp'));

// A unit-box raw file: 16 DPs on a plane z = 0.5 (with the corners that span the box),
// frames the coordinate axes, ku = 2, kv = -1; `edit(dps)` changes them first.
function rawFile(edit = () => {}) {
  const count = 16;
  const dps = {
    count, position: new Float32Array(3 * count), u: new Float32Array(3 * count), v: new Float32Array(3 * count),
    n: new Float32Array(3 * count), ku: new Float32Array(count).fill(2), kv: new Float32Array(count).fill(-1),
    a: new Float32Array(count), b: new Float32Array(count), sized: new Uint8Array(count),
  };
  for (let k = 0; k < count; k++) {
    dps.position.set([(k % 4) / 3, Math.floor(k / 4) / 3, k === 0 ? 0 : k === 15 ? 1 : 0.5], 3 * k);
    dps.u.set([1, 0, 0], 3 * k);
    dps.v.set([0, 1, 0], 3 * k);
    dps.n.set([0, 0, 1], 3 * k);
  }
  edit(dps);
  return Buffer.from(encodeDP(dps, { delta: 0.05 }));
}

function setF32(bytes, at, x) {
  const copy = Buffer.from(bytes);
  new DataView(copy.buffer, copy.byteOffset).setFloat32(at, x, true);
  return copy;
}

// Both decoders refuse `bytes` with a message holding `why`.
function refusedByBoth(bytes, why) {
  assert.throws(() => decodeDP(bytes), (e) => e instanceof DPFormatError && e.message.includes(why), `JS: ${why}`);
  const r = core.inspect(bytes, 'v.dp', true);
  assert.equal(r.ok, false, `C++ accepted a file the JS decoder refuses (${why})`);
  assert.ok(r.error.includes(why), `C++: ${r.error}`);
}

test('the unedited files decode in both decoders', () => {
  for (const bytes of [packed, rawFile()]) {
    assert.ok(decodeDP(bytes).dps.count > 0);
    assert.ok(core.inspect(bytes, 'v.dp', true).ok);
  }
});

test('a packed file whose box has max equal to min (ku = Infinity) is refused', () => {
  let bytes = packed;
  for (let c = 0; c < 3; c++) bytes = setF32(bytes, 36 + 4 * c, new DataView(packed.buffer, packed.byteOffset).getFloat32(24 + 4 * c, true));
  refusedByBoth(resealDP(bytes), 'the bounding box has no extent');
});

test('delta = 3.4e38 (infinite half-extents) is refused', () => {
  refusedByBoth(resealDP(setF32(packed, 52, 3.4e38)), 'delta is more than 256 bounding-box diagonals');
  refusedByBoth(resealDP(setF32(rawFile(), 52, 3.4e38)), 'delta is more than 256 bounding-box diagonals');
});

test('a box whose diagonal overflows a float is refused', () => {
  const bytes = rawFile((d) => { d.position.set([-3.4e38, -3.4e38, -3.4e38], 0); d.position.set([3.4e38, 3.4e38, 3.4e38], 45); });
  refusedByBoth(bytes, "the bounding box's diagonal overflows");
});

test('a raw position outside the box is refused, with the record it is in', () => {
  const file = rawFile();
  const record3 = 68 + 20 + 16 + 3 * 63; // header, chunk header, source steps, 3 records
  const bytes = resealDP(setF32(file, record3 + 6, 3.4e38));
  refusedByBoth(bytes, 'chunk 0, DP 3: position outside the bounding box');
  assert.throws(() => decodeDP(bytes), (e) => e.offset === record3);
});

test('zero frames, frames at ±3.4e38 and u = v are refused', () => {
  for (const x of [0, 3.4e38, -3.4e38]) {
    refusedByBoth(rawFile((d) => { for (const f of ['u', 'v', 'n']) d[f].fill(x, 15, 18); }), 'DP 5: degenerate frame');
  }
  refusedByBoth(rawFile((d) => d.v.set([1, 0, 0], 15)), 'DP 5: degenerate frame');
  refusedByBoth(rawFile((d) => d.n.set([0, 0, -1], 15)), 'DP 5: degenerate frame'); // n = v x u
});

test('stored half-extents beyond 256 max(delta, diagonal) are refused; at the bound they are kept', () => {
  const sized = (a) => rawFile((d) => { d.sized[7] = 1; d.a[7] = a; d.b[7] = 0.1; });
  refusedByBoth(sized(3.4e38), 'DP 7: rectangle half-extent outside');
  refusedByBoth(sized(500), 'DP 7: rectangle half-extent outside'); // the bound is 256 sqrt(3) = 443
  assert.equal(decodeDP(sized(400)).dps.a[7], 400);
  assert.ok(core.inspect(sized(400), 'v.dp', true).ok);
});

test('a flat DP takes a = b = delta: a delta of 256 diagonals is kept, more is refused', () => {
  const flat = rawFile((d) => { d.ku.fill(0); d.kv.fill(0); });
  const largest = Math.fround(256 * Math.sqrt(3));
  assert.equal(decodeDP(resealDP(setF32(flat, 52, largest))).dps.a[0], largest);
  refusedByBoth(resealDP(setF32(flat, 52, largest * 1.01)), 'delta is more than 256');
});
