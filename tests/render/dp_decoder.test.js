// The .dp decoder (format/dp_decoder.js): round trips, incremental feeding, the packed
// encoding against the core's own decode, and refusal of corrupt or truncated files.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { DPDecoder, decodeDP } from '../../format/dp_decoder.js';
import { DPFormatError } from '../../format/dp_format_error.js';
import { concatChunks } from '../../format/dp_records.js';
import { encodeDP, resealDP } from '../dp_encoder.js';
import { sphereDPs, torusDPs } from '../../web/render/analytic.js';
import { run, models, tempDir } from '../cli_helpers.js';

function sampleFile(chunkSize = 100) {
  const { dps, meta } = torusDPs({ nu: 12, nv: 25 }); // 300 DPs
  dps.sized[7] = 1; // one explicit size
  dps.a[7] = 0.05;
  dps.b[7] = 0.03;
  return { dps, bytes: encodeDP(dps, { ...meta, chunkSize }) };
}

function rejects(bytes, pattern) {
  assert.throws(() => decodeDP(bytes), (e) => {
    assert.ok(e instanceof DPFormatError, `${e}`);
    assert.match(e.message, pattern);
    assert.match(e.message, /at byte \d+/);
    return true;
  });
}

test('raw round trip: every field survives encode → decode', () => {
  const { dps, bytes } = sampleFile();
  const { header, dps: out } = decodeDP(bytes);
  assert.equal(header.dpCount, 300);
  assert.equal(header.chunkCount, 3);
  assert.equal(header.encodingName, 'raw');
  for (const f of ['position', 'u', 'v', 'n', 'ku', 'kv']) {
    assert.deepEqual(Array.from(out[f]), Array.from(Float32Array.from(dps[f])), f);
  }
  assert.deepEqual(Array.from(out.src), Array.from(dps.src));
  assert.equal(out.sized[7], 1);
  assert.equal(out.a[7], Math.fround(0.05));
  // tag 0: sizes from eps/delta (SPEC §1)
  const s = Math.sqrt(2 * header.eps - header.eps ** 2);
  assert.ok(Math.abs(out.a[0] - Math.min(header.delta, s / Math.abs(out.ku[0]))) < 1e-6);
});

test('chunks of every size from 1 DP decode: a 2-DP chunk takes the least payload its coding allows', () => {
  const { dps, meta } = torusDPs({ nu: 2, nv: 3 }); // 6 DPs
  const whole = Array.from(Float32Array.from(dps.position));
  for (const chunkSize of [1, 2, 3, 4, 6]) {
    const { header, dps: out } = decodeDP(encodeDP(dps, { ...meta, chunkSize }));
    assert.equal(header.chunkCount, Math.ceil(6 / chunkSize));
    assert.deepEqual(Array.from(out.position), whole, `chunks of ${chunkSize}`);
  }
});

test('incremental: any split of the bytes gives the same chunks, each as soon as it completes', () => {
  const { bytes } = sampleFile();
  const whole = decodeDP(bytes).dps;
  for (const piece of [1, 7, 64, 1000, 4096]) {
    const dec = new DPDecoder();
    const chunks = [];
    for (let i = 0; i < bytes.length; i += piece) {
      const got = dec.feed(bytes.subarray(i, i + piece));
      for (const c of got) {
        // a chunk is handed out only when its last byte has arrived
        assert.ok(dec.bytesConsumed <= Math.min(bytes.length, i + piece));
        chunks.push(c);
      }
    }
    dec.end();
    assert.equal(chunks.length, 3);
    assert.deepEqual(Array.from(concatChunks(chunks).position), Array.from(whole.position));
  }
});

test('truncated files are refused by end(), at every length', () => {
  const { bytes } = sampleFile();
  for (const len of [0, 3, 63, 64, 67, 80, 1000, bytes.length - 1]) {
    const dec = new DPDecoder();
    dec.feed(bytes.subarray(0, len));
    assert.throws(() => dec.end(), (e) => e instanceof DPFormatError && /truncated/.test(e.message));
  }
});

test('any flipped bit is caught by the header or chunk checksum', () => {
  const { bytes } = sampleFile();
  for (const at of [5, 30, 50, 64, 64 + 4 + 3, 64 + 4 + 20, 64 + 4 + 200, bytes.length - 1]) {
    const b = Uint8Array.from(bytes);
    b[at] ^= 0x10;
    assert.throws(() => decodeDP(b), (e) => e instanceof DPFormatError && /checksum|magic|version|header_bytes|payload|holds|overruns/.test(e.message), `byte ${at}`);
  }
  const b = Uint8Array.from(bytes);
  b[64 + 4 + 20 + 200] ^= 1; // inside the first chunk's records
  rejects(b, /chunk 0 checksum mismatch/);
});

test('corrupt headers and chunks are refused with the byte offset (checksums resealed)', () => {
  const { bytes } = sampleFile();
  const mutate = (fn) => { const b = Uint8Array.from(bytes); fn(new DataView(b.buffer), b); return resealDP(b); };
  rejects(mutate((d) => d.setUint8(0, 0x41)), /bad magic/);
  rejects(mutate((d) => d.setUint16(4, 3, true)), /version 3/);
  // a version-1 header relabelled 2 lacks the node table version 2 needs
  rejects(mutate((d) => d.setUint16(4, 2, true)), /header_bytes 68 too small/);
  rejects(mutate((d) => d.setUint8(6, 7)), /unknown encoding 7/);
  rejects(mutate((d) => d.setUint32(8, 100000, true)), /dp_count|counts need/);
  rejects(mutate((d) => d.setUint32(60, 64, true)), /header_bytes/);
  rejects(mutate((d) => d.setFloat32(48, 0, true)), /eps/);
  const c0 = 68; // the first chunk, after the 64 + 4 header bytes
  rejects(mutate((d) => d.setUint32(c0 + 4, 0, true)), /holds 0 DPs/);
  rejects(mutate((d) => d.setUint32(c0 + 4, 5000, true)), /holds 5000 DPs/);
  rejects(mutate((d) => d.setUint32(c0, d.getUint32(c0, true) + 1, true)), /disagrees|overruns|impossible|ends inside|checksum/);
  rejects(mutate((d) => d.setUint8(c0 + 20, 9)), /unknown source coding 9/);
  rejects(mutate((d) => d.setUint8(c0 + 21, 0)), /step 0/);
  rejects(mutate((d) => d.setUint32(c0 + 12, 299, true)), /source index|does not increase/);
  // the first record starts after the 20-byte chunk header, the coding byte and 99 steps
  const rec = c0 + 20 + 1 + 99;
  rejects(mutate((d) => d.setFloat32(rec + 6, NaN, true)), /non-finite/);
  rejects(mutate((d) => d.setUint8(rec + 62, 3)), /size tag 3/);
  const extra = new Uint8Array(bytes.length + 1);
  extra.set(bytes);
  rejects(extra, /trailing bytes/);
});

test('random corruption never reads out of bounds: the decoder succeeds or throws DPFormatError', () => {
  const { bytes } = sampleFile(64);
  let seed = 12345;
  const rnd = () => ((seed = (seed * 1103515245 + 12345) >>> 0) / 2 ** 32);
  for (let trial = 0; trial < 400; trial++) {
    const b = Uint8Array.from(bytes);
    const hits = 1 + Math.floor(rnd() * 4);
    for (let h = 0; h < hits; h++) {
      // aim at the headers most of the time: that is where lengths live
      const at = rnd() < 0.6 ? Math.floor(rnd() * 120) : Math.floor(rnd() * b.length);
      b[at] = Math.floor(rnd() * 256);
    }
    if (rnd() < 0.7) resealDP(b);
    const cut = rnd() < 0.3 ? Math.floor(rnd() * b.length) : b.length;
    try {
      const dec = new DPDecoder(rnd() < 0.5 ? {} : { totalBytes: cut });
      for (let i = 0; i < cut; i += 97) dec.feed(b.subarray(i, Math.min(cut, i + 97)));
      dec.end();
    } catch (e) {
      assert.ok(e instanceof DPFormatError, `trial ${trial}: ${e && e.stack}`);
    }
  }
});

// The core writes these files, so a core that drifts from docs/FORMAT.md fails here.
test('the core\'s files: packed and raw decode alike, and packed matches `diffpoints inspect`', () => {
  const dir = tempDir();
  const model = path.join(models, 'suzanne.obj');
  const packed = path.join(dir, 'p.dp'), raw = path.join(dir, 'r.dp');
  for (const [args, file] of [[[], packed], [['--raw'], raw]]) {
    const r = run(['build', model, '--no-simplify', ...args, '-o', file]);
    assert.equal(r.code, 0, r.stderr);
  }
  const P = decodeDP(readFileSync(packed)), R = decodeDP(readFileSync(raw));
  assert.equal(P.header.encodingName, 'packed');
  assert.equal(R.header.encodingName, 'raw');
  assert.equal(P.dps.count, R.dps.count);
  const ang = (x, y, k) => Math.acos(Math.min(1, x[3 * k] * y[3 * k] + x[3 * k + 1] * y[3 * k + 1] + x[3 * k + 2] * y[3 * k + 2])) * 180 / Math.PI;
  for (let k = 0; k < P.dps.count; k++) {
    assert.equal(P.dps.src[k], R.dps.src[k]);
    assert.ok(ang(P.dps.n, R.dps.n, k) < 0.7, `n of DP ${k}`); // FORMAT.md: 0.61° worst
    if (R.dps.ku[k] !== 0) assert.ok(Math.abs(P.dps.ku[k] / R.dps.ku[k] - 1) < 1e-3);
    assert.ok(P.dps.a[k] >= R.dps.a[k] * (1 - 1e-3) && P.dps.a[k] <= R.dps.a[k] * 1.045, `a of DP ${k}: ${P.dps.a[k]} vs ${R.dps.a[k]}`);
  }
  // the core's own decode of the packed file
  const lines = run(['inspect', packed, '--points']).stdout.trim().split('\n').slice(1).map((l) => JSON.parse(l));
  assert.equal(lines.length, P.dps.count);
  for (let k = 0; k < lines.length; k++) {
    const c = lines[k];
    for (let i = 0; i < 3; i++) {
      assert.ok(Math.abs(c.x[i] - P.dps.position[3 * k + i]) < 1e-5);
      assert.ok(Math.abs(c.u[i] - P.dps.u[3 * k + i]) < 1e-5);
      assert.ok(Math.abs(c.v[i] - P.dps.v[3 * k + i]) < 1e-5);
    }
    assert.ok(Math.abs(c.ku - P.dps.ku[k]) <= 1e-5 * Math.abs(c.ku) + 1e-9);
    assert.ok(Math.abs(c.a - P.dps.a[k]) <= 1e-5 * c.a);
    assert.deepEqual([...P.dps.diffuse.subarray(3 * k, 3 * k + 3)], c.diffuse);
  }
});

test('analytic sphere DPs: frames are right-handed and the curvature sign makes the sphere convex', () => {
  const { dps } = sphereDPs({ count: 200 });
  for (let k = 0; k < dps.count; k++) {
    const u = dps.u.subarray(3 * k, 3 * k + 3), v = dps.v.subarray(3 * k, 3 * k + 3), n = dps.n.subarray(3 * k, 3 * k + 3);
    const c = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    assert.ok(Math.hypot(c[0] - n[0], c[1] - n[1], c[2] - n[2]) < 1e-6);
    assert.ok(n[0] * dps.position[3 * k] + n[1] * dps.position[3 * k + 1] + n[2] * dps.position[3 * k + 2] > 0.99);
    assert.equal(dps.ku[k], Math.fround(-1));
  }
});
