// POST /api/scenes and GET /scenes/<id>.dp against a local store: answers, validation,
// limits, ranges and caching headers.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync } from 'node:fs';
import http from 'node:http';
import { startServer, request, json, sha256, spotScene, syntheticScene } from './server_helpers.js';
import { assertIfRange, assertNotModified, assertOtherRanges, assertRanges } from './server_checks.js';

const LIMIT = 200_000;
let srv, spot, id;

before(async () => {
  spot = spotScene();
  srv = await startServer({ maxUploadBytes: LIMIT, memoryBytes: 0 }); // every upload through a .part file
});

after(() => srv?.close());

const upload = (body, headers = {}) => request(srv.port, { method: 'POST', path: '/api/scenes', body, headers });
const get = (headers = {}, method = 'GET') => request(srv.port, { method, path: `/scenes/${id}.dp`, headers });
const storedScenes = () => readdirSync(srv.dir).filter((n) => n.endsWith('.dp')).sort();

test('an upload answers 201 with the id, the page URL and the scene URL', async () => {
  const r = await upload(spot, { 'Content-Type': 'application/octet-stream' });
  assert.equal(r.status, 201);
  assert.match(r.headers['content-type'], /^application\/json/);
  const body = json(r);
  id = sha256(spot);
  assert.deepEqual(body, { id, url: `/?scene=${id}`, scene: `/scenes/${id}.dp` });
  assert.equal(r.headers.location, body.scene);
  assert.deepEqual(storedScenes(), [`${id}.dp`]);
});

test('the same bytes again answer 200 with the same id and are stored once', async () => {
  const r = await upload(spot);
  assert.equal(r.status, 200);
  assert.equal(json(r).id, id);
  const chunked = await upload([spot.subarray(0, 1000), spot.subarray(1000)]);
  assert.equal(chunked.status, 200);
  assert.equal(json(chunked).id, id);
  assert.deepEqual(storedScenes(), [`${id}.dp`]);
});

test('GET streams the scene with its immutable caching headers; HEAD gives the headers only', async () => {
  const r = await get();
  assert.equal(r.status, 200);
  assert.deepEqual(r.body, spot);
  assert.equal(r.headers['content-length'], String(spot.length));
  assert.equal(r.headers['content-type'], 'application/octet-stream');
  assert.equal(r.headers.etag, `"${id}"`);
  assert.equal(r.headers['cache-control'], 'public, max-age=31536000, immutable');
  assert.equal(r.headers['accept-ranges'], 'bytes');
  const head = await get({}, 'HEAD');
  assert.equal(head.status, 200);
  assert.equal(head.headers['content-length'], String(spot.length));
  assert.equal(head.body.length, 0);
});

test('single byte ranges: first bytes, open-ended, suffix, clamped end', () => assertRanges(get, spot));

test('unsatisfiable ranges answer 416 with the size; malformed or multiple ranges the whole file', () => assertOtherRanges(get, spot));

test('If-Range: the ETag keeps the range, anything else gets the whole file', () => assertIfRange(get, spot));

test('If-None-Match with the ETag answers 304 without a body', () => assertNotModified(get, spot));

test('an unknown id is 404; other methods are 405', async () => {
  const unknown = await request(srv.port, { path: `/scenes/${'0'.repeat(64)}.dp` });
  assert.equal(unknown.status, 404);
  const put = await request(srv.port, { method: 'PUT', path: `/scenes/${id}.dp`, body: spot });
  assert.equal(put.status, 405);
  const getApi = await request(srv.port, { path: '/api/scenes' });
  assert.equal(getApi.status, 405);
  assert.equal(getApi.headers.allow, 'POST');
});

test('malformed uploads answer 400 with the reason and store nothing', async () => {
  const corrupted = Buffer.from(spot);
  corrupted[Math.floor(corrupted.length / 2)] ^= 0x40;
  const cases = [
    ['garbage', Buffer.from('this is not a differential points file, not even close'.repeat(20)), /bad magic/],
    ['empty', Buffer.alloc(0), /truncated/],
    ['truncated (declared length)', spot.subarray(0, spot.length - 100), /need at least|overruns/],
    ['truncated (chunked)', [spot.subarray(0, 5000), spot.subarray(5000, spot.length - 100)], /truncated/],
    ['corrupted byte', corrupted, /checksum mismatch/],
    ['trailing bytes', Buffer.concat([spot, Buffer.from('extra')]), /trailing bytes/],
  ];
  for (const [name, body, reason] of cases) {
    const r = await upload(body);
    assert.equal(r.status, 400, name);
    assert.match(json(r).error, reason, name);
  }
  assert.deepEqual(storedScenes(), [`${id}.dp`]);
  assert.deepEqual(readdirSync(`${srv.dir}/.incoming`), []);
});

test('uploads over the limit answer 413: declared, chunked, and before 100 Continue', async () => {
  const big = syntheticScene(2, 5000); // valid as far as it goes, so only its size is wrong
  assert.ok(big.length > LIMIT);
  const declared = await upload(big);
  assert.equal(declared.status, 413);
  assert.match(json(declared).error, /upload limit of 200000 bytes/);
  // No length: refused once the counted bytes pass the limit, without reading the rest.
  const parts = Array.from({ length: Math.ceil(big.length / 16384) }, (_, i) => big.subarray(16384 * i, 16384 * (i + 1)));
  const chunked = await upload(parts);
  assert.equal(chunked.status, 413);
  const expecting = await upload(big, { Expect: '100-continue' });
  assert.equal(expecting.status, 413);
  // A valid file under the limit still goes through.
  const small = syntheticScene(1);
  const ok = await upload(small, { Expect: '100-continue' });
  assert.equal(ok.status, 201);
  assert.equal(json(ok).id, sha256(small));
  assert.deepEqual(readdirSync(`${srv.dir}/.incoming`), []);
});

test('a compressed upload is refused with 415', async () => {
  const r = await upload(spot, { 'Content-Encoding': 'gzip' });
  assert.equal(r.status, 415);
  assert.match(json(r).error, /Content-Encoding/);
});

test('an upload the client abandons mid-body leaves nothing behind', async () => {
  const scene = syntheticScene(5, 2000);
  const req = http.request({ host: '127.0.0.1', port: srv.port, method: 'POST', path: '/api/scenes', agent: false });
  req.on('error', () => {});
  req.write(scene.subarray(0, 50_000));
  const incoming = () => readdirSync(`${srv.dir}/.incoming`);
  for (let i = 0; i < 500 && incoming().length === 0; i++) await new Promise((resolve) => setTimeout(resolve, 10));
  assert.equal(incoming().length, 1);
  req.destroy();
  for (let i = 0; i < 500 && incoming().length > 0; i++) await new Promise((resolve) => setTimeout(resolve, 10));
  assert.deepEqual(incoming(), []);
  assert.ok(!storedScenes().includes(`${sha256(scene)}.dp`));
});
