// Checks of the scene routes that every store must pass, shared by the local-directory
// tests and the S3 ones (against moto): byte ranges, If-Range, If-None-Match, and many
// concurrent uploads. `get(headers, method)` fetches the stored scene `body`.
import assert from 'node:assert/strict';
import { request, json, sha256, syntheticScene } from './server_helpers.js';

/** Single byte ranges: first bytes, open-ended, suffix, clamped end, and HEAD. */
export async function assertRanges(get, body) {
  const n = body.length;
  const cases = [
    ['bytes=0-63', 0, 63],
    ['bytes=1000-', 1000, n - 1],
    ['bytes=-100', n - 100, n - 1],
    [`bytes=${n - 10}-${n + 500}`, n - 10, n - 1],
    [`bytes=-${n + 7}`, 0, n - 1],
  ];
  for (const [range, start, end] of cases) {
    const r = await get({ Range: range });
    assert.equal(r.status, 206, range);
    assert.equal(r.headers['content-range'], `bytes ${start}-${end}/${n}`, range);
    assert.equal(r.headers['content-length'], String(end - start + 1), range);
    assert.deepEqual(r.body, body.subarray(start, end + 1), range);
  }
  const head = await get({ Range: 'bytes=0-9' }, 'HEAD');
  assert.equal(head.status, 206);
  assert.equal(head.body.length, 0);
}

/** Unsatisfiable ranges are 416 with the size; malformed or multiple ones get the whole file. */
export async function assertOtherRanges(get, body) {
  for (const range of [`bytes=${body.length}-`, `bytes=${body.length + 5}-${body.length + 9}`, 'bytes=-0']) {
    const r = await get({ Range: range });
    assert.equal(r.status, 416, range);
    assert.equal(r.headers['content-range'], `bytes */${body.length}`, range);
  }
  for (const range of ['bytes=0-9,20-29', 'bytes=9-0', 'items=0-9', 'bytes=x-y', 'bytes=-']) {
    const r = await get({ Range: range });
    assert.equal(r.status, 200, range);
    assert.deepEqual(r.body, body, range);
  }
}

/** If-Range with the ETag keeps the range, anything else gets the whole file. */
export async function assertIfRange(get, body) {
  const kept = await get({ Range: 'bytes=0-9', 'If-Range': `"${sha256(body)}"` });
  assert.equal(kept.status, 206);
  assert.equal(kept.body.length, 10);
  const dropped = await get({ Range: 'bytes=0-9', 'If-Range': '"something-else"' });
  assert.equal(dropped.status, 200);
  assert.deepEqual(dropped.body, body);
}

/** If-None-Match with the ETag answers 304 without a body. */
export async function assertNotModified(get, body) {
  const id = sha256(body);
  for (const tag of [`"${id}"`, `W/"${id}"`, `"other", "${id}"`, '*']) {
    const r = await get({ 'If-None-Match': tag });
    assert.equal(r.status, 304, tag);
    assert.equal(r.body.length, 0, tag);
    assert.equal(r.headers.etag, `"${id}"`, tag);
    assert.equal(r.headers['cache-control'], 'public, max-age=31536000, immutable', tag);
  }
  const miss = await get({ 'If-None-Match': '"other"' });
  assert.equal(miss.status, 200);
}

/**
 * 50 uploads at once, spread over the servers on `ports`, half of them one file and half
 * all different: exactly one of the identical uploads answers 201, every distinct file is
 * created once, and every scene reads back byte for byte from every server. Resolves the
 * ids uploaded (the caller checks the store holds those and nothing else).
 */
export async function assertConcurrentUploads(ports, seed = 1000) {
  const same = syntheticScene(seed, 2000);
  const distinct = Array.from({ length: 25 }, (_, i) => syntheticScene(seed + 1 + i, 500 + 40 * i));
  // Interleaved, and the large ones sent in pieces so the uploads overlap on the wire.
  const bodies = distinct.flatMap((d) => [same, d]);
  const answers = await Promise.all(bodies.map((body, i) => request(ports[i % ports.length], {
    method: 'POST',
    path: '/api/scenes',
    body: i % 4 === 0 ? [body.subarray(0, 4096), body.subarray(4096)] : body,
  })));
  const sameAnswers = answers.filter((_, i) => i % 2 === 0);
  const statuses = sameAnswers.map((r) => r.status);
  assert.equal(statuses.filter((s) => s === 201).length, 1, `${statuses}`);
  assert.equal(statuses.filter((s) => s === 200).length, 24, `${statuses}`);
  for (const r of sameAnswers) assert.equal(json(r).id, sha256(same));
  answers.filter((_, i) => i % 2 === 1).forEach((r, k) => {
    assert.equal(r.status, 201);
    assert.equal(json(r).id, sha256(distinct[k]));
  });
  const scenes = [same, ...distinct];
  for (const port of ports) {
    const downloads = await Promise.all(scenes.map((body) => request(port, { path: `/scenes/${sha256(body)}.dp` })));
    scenes.forEach((body, k) => {
      assert.equal(downloads[k].status, 200);
      assert.ok(downloads[k].body.equals(body), `scene ${k} differs from its upload`);
    });
  }
  return scenes.map(sha256);
}
