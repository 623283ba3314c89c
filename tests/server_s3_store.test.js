// The S3 scene store through the AWS SDK against a real S3-compatible server, moto on
// 127.0.0.1 (server_moto.js): objects under the prefix, conditional writes arbitrating
// duplicates, ranges and caching headers on top of ranged GETs, refusals that never reach
// the bucket, and 50 concurrent uploads.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { PutObjectCommand } from '@aws-sdk/client-s3';
import { createAppServer } from '../server/app_server.js';
import { openSceneStore } from '../server/scene_store.js';
import { request, json, sha256, syntheticScene } from './server_helpers.js';
import { assertConcurrentUploads, assertIfRange, assertNotModified, assertOtherRanges, assertRanges } from './server_checks.js';
import { startMoto } from './server_moto.js';

const BUCKET = 'dp-scenes';
const PREFIX = 'shared/v1/';
let moto, srv, port;

before(async () => {
  moto = await startMoto();
  await moto.createBucket(BUCKET);
  const store = await openSceneStore(`s3://${BUCKET}/shared/v1`, { env: moto.env });
  srv = createAppServer({ store, maxUploadBytes: 200_000 });
  await new Promise((resolve) => srv.listen(0, '127.0.0.1', resolve));
  port = srv.address().port;
});

after(() => {
  srv?.close();
  moto?.close();
});

const scene = syntheticScene(11);
const id = sha256(scene);
const get = (headers = {}, method = 'GET') => request(port, { method, path: `/scenes/${id}.dp`, headers });

test('an upload lands as one object under the prefix; the same bytes again answer 200', async () => {
  const first = await request(port, { method: 'POST', path: '/api/scenes', body: scene });
  assert.equal(first.status, 201);
  assert.deepEqual(json(first), { id, url: `/?scene=${id}`, scene: `/scenes/${id}.dp` });
  assert.deepEqual(await moto.keys(BUCKET), [`${PREFIX}${id}.dp`]);
  const again = await request(port, { method: 'POST', path: '/api/scenes', body: scene });
  assert.equal(again.status, 200);
  assert.equal(json(again).id, id);
  assert.deepEqual(await moto.keys(BUCKET), [`${PREFIX}${id}.dp`]);

  const whole = await get();
  assert.equal(whole.status, 200);
  assert.ok(whole.body.equals(scene));
  assert.equal(whole.headers.etag, `"${id}"`);
  assert.equal((await request(port, { path: `/scenes/${'f'.repeat(64)}.dp` })).status, 404);
});

test('an object some other server wrote first makes the upload a 200 (If-None-Match: *)', async () => {
  const other = syntheticScene(14);
  await moto.s3.send(new PutObjectCommand({ Bucket: BUCKET, Key: `${PREFIX}${sha256(other)}.dp`, Body: other }));
  const r = await request(port, { method: 'POST', path: '/api/scenes', body: other });
  assert.equal(r.status, 200);
  assert.equal(json(r).id, sha256(other));
});

test('byte ranges from the bucket', () => assertRanges(get, scene));
test('unsatisfiable, malformed and multiple ranges from the bucket', () => assertOtherRanges(get, scene));
test('If-Range from the bucket', () => assertIfRange(get, scene));
test('If-None-Match from the bucket', () => assertNotModified(get, scene));

test('invalid and oversized uploads never reach the bucket', async () => {
  const before = await moto.keys(BUCKET);
  const corrupted = syntheticScene(12);
  corrupted[200] ^= 1;
  const bad = await request(port, { method: 'POST', path: '/api/scenes', body: corrupted });
  assert.equal(bad.status, 400);
  assert.match(json(bad).error, /checksum mismatch/);
  const big = syntheticScene(13, 4000);
  assert.equal((await request(port, { method: 'POST', path: '/api/scenes', body: big })).status, 413);
  assert.equal((await request(port, { method: 'POST', path: '/api/scenes', body: [big.subarray(0, 1000), big.subarray(1000)] })).status, 413);
  assert.deepEqual(await moto.keys(BUCKET), before);
});

test('50 concurrent uploads: one object each, exactly one 201 among the identical ones', async () => {
  const before = await moto.keys(BUCKET);
  const ids = await assertConcurrentUploads([port]);
  assert.deepEqual(await moto.keys(BUCKET), [...before, ...ids.map((i) => `${PREFIX}${i}.dp`)].sort());
});

test('a malformed s3:// store is refused', async () => {
  await assert.rejects(openSceneStore('s3://', { env: {} }), /expected s3:\/\/bucket\/prefix/);
  await assert.rejects(openSceneStore('s3://Bad_Bucket/x', { env: {} }), /expected s3:\/\/bucket\/prefix/);
});
