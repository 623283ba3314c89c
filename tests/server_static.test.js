// The app's own files: MIME types, compression by Accept-Encoding, revalidation; and the
// header parsers on their own.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { root } from './cli_helpers.js';
import { startServer, request } from './server_helpers.js';
import { createAppServer } from '../server/app_server.js';
import { pickEncoding } from '../server/compression.js';
import { parseRange, noneMatchHit } from '../server/http_headers.js';

let srv;
before(async () => { srv = await startServer(); });
after(() => srv?.close());

const get = (urlPath, headers = {}, method = 'GET') => request(srv.port, { method, path: urlPath, headers });

test('MIME types, application/wasm included', async () => {
  const cases = [
    ['/', 'text/html; charset=utf-8'],
    ['/app.js', 'text/javascript; charset=utf-8'],
    ['/app.css', 'text/css; charset=utf-8'],
    ['/shaders/dp.frag', 'text/plain; charset=utf-8'],
    ['/shaders/dp_fetch.glsl', 'text/plain; charset=utf-8'],
    ['/format/dp_decoder.js', 'text/javascript; charset=utf-8'],
    ['/wasm/dpcore_web.wasm', 'application/wasm'],
    ['/node_modules/three/build/three.module.js', 'text/javascript; charset=utf-8'],
  ];
  for (const [urlPath, type] of cases) {
    const r = await get(urlPath, {}, 'HEAD');
    assert.equal(r.status, 200, urlPath);
    assert.equal(r.headers['content-type'], type, urlPath);
  }
});

test('text assets come compressed as the client asks, identical once decompressed', async () => {
  const file = readFileSync(path.join(root, 'node_modules', 'three', 'build', 'three.module.js'));
  const br = await get('/node_modules/three/build/three.module.js', { 'Accept-Encoding': 'gzip, deflate, br' });
  assert.equal(br.headers['content-encoding'], 'br');
  assert.equal(br.headers.vary, 'Accept-Encoding');
  assert.equal(Number(br.headers['content-length']), br.body.length);
  assert.ok(br.body.length < file.length / 3);
  assert.ok(zlib.brotliDecompressSync(br.body).equals(file));
  const gz = await get('/node_modules/three/build/three.module.js', { 'Accept-Encoding': 'gzip' });
  assert.equal(gz.headers['content-encoding'], 'gzip');
  assert.ok(zlib.gunzipSync(gz.body).equals(file));
  const plain = await get('/node_modules/three/build/three.module.js');
  assert.equal(plain.headers['content-encoding'], undefined);
  assert.equal(plain.headers.vary, 'Accept-Encoding');
  assert.ok(plain.body.equals(file));
  const head = await get('/app.js', { 'Accept-Encoding': 'br' }, 'HEAD');
  assert.equal(head.headers['content-encoding'], 'br');
  assert.equal(head.body.length, 0);
});

test('static files revalidate with their ETag', async () => {
  const first = await get('/index.html', { 'Accept-Encoding': 'br' });
  assert.equal(first.headers['cache-control'], 'no-cache');
  assert.match(first.headers.etag, /^W\/"/);
  const again = await get('/index.html', { 'If-None-Match': first.headers.etag });
  assert.equal(again.status, 304);
  assert.equal(again.body.length, 0);
});

test('unknown files are 404, other methods 405', async () => {
  assert.equal((await get('/no-such-file.js')).status, 404);
  assert.equal((await get('/api/nothing')).status, 404);
  const post = await request(srv.port, { method: 'POST', path: '/index.html', body: Buffer.from('x') });
  assert.equal(post.status, 405);
});

test('without a store the app is served and the scene routes say so', async () => {
  const bare = createAppServer();
  await new Promise((resolve) => bare.listen(0, '127.0.0.1', resolve));
  const { port } = bare.address();
  try {
    assert.equal((await request(port, { path: '/' })).status, 200);
    const upload = await request(port, { method: 'POST', path: '/api/scenes', body: Buffer.from('x') });
    assert.equal(upload.status, 503);
    assert.equal((await request(port, { path: `/scenes/${'a'.repeat(64)}.dp` })).status, 404);
  } finally {
    await new Promise((resolve) => bare.close(resolve));
  }
});

test('pickEncoding honours preferences, q=0 and *', () => {
  assert.equal(pickEncoding(undefined), null);
  assert.equal(pickEncoding('gzip, deflate, br'), 'br');
  assert.equal(pickEncoding('br;q=0, gzip'), 'gzip');
  assert.equal(pickEncoding('br;q=0.5, gzip;q=0.8'), 'gzip');
  assert.equal(pickEncoding('identity'), null);
  assert.equal(pickEncoding('*'), 'br');
  assert.equal(pickEncoding('*;q=0'), null);
  assert.equal(pickEncoding('GZIP'), 'gzip');
});

test('parseRange and noneMatchHit', () => {
  assert.deepEqual(parseRange('bytes=0-9', 100), { start: 0, end: 9 });
  assert.deepEqual(parseRange('bytes=90-', 100), { start: 90, end: 99 });
  assert.deepEqual(parseRange('bytes=-10', 100), { start: 90, end: 99 });
  assert.deepEqual(parseRange('bytes=50-500', 100), { start: 50, end: 99 });
  assert.equal(parseRange('bytes=100-', 100), 'unsatisfiable');
  assert.equal(parseRange('bytes=-0', 100), 'unsatisfiable');
  for (const ignored of [undefined, 'bytes=9-0', 'bytes=0-1,5-6', 'lines=0-1', 'bytes=-', 'bytes=1.5-2']) {
    assert.equal(parseRange(ignored, 100), null, ignored);
  }
  assert.ok(noneMatchHit('"a", W/"b"', '"b"'));
  assert.ok(noneMatchHit('*', '"b"'));
  assert.ok(!noneMatchHit('"ab"', '"b"'));
  assert.ok(!noneMatchHit(undefined, '"b"'));
});
