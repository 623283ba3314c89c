// Shared links that unfurl (server/share_routes.js): a scene's thumbnail is checked as a
// real 1200×630 PNG of capped size before it is stored under the scene's id — in the local
// directory store and in the S3 store (against moto's S3 server, tests/server_moto.js) — and GET /?scene=<id>
// answers the app's page with Open Graph and Twitter card tags: the title with the DP
// count, og:image at /scenes/<id>.png once there is a thumbnail, none before.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { deflateSync } from 'node:zlib';
import { PNG } from 'pngjs';
import { createAppServer } from '../server/app_server.js';
import { openSceneStore } from '../server/scene_store.js';
import { MAX_THUMBNAIL_BYTES } from '../server/scene_thumbnail.js';
import { crc32 } from '../format/crc32.js';
import { readChunks } from '../format/png_chunks.js';
import { dpHeader, root } from './app_helpers.js';
import { startMoto } from './server_moto.js';

const SCENE = readFileSync(path.join(root, 'tests', 'vectors', 'teapot_grid3_packed.dp'));
const fmt = (n) => Number(n).toLocaleString('en-US');

function png(width, height, seed = 1) {
  const img = new PNG({ width, height });
  for (let i = 0; i < img.data.length; i++) img.data[i] = (i * seed * 2654435761) >>> 24;
  return PNG.sync.write(img);
}
const THUMB = png(1200, 630);

const servers = [];
let dir, moto;
const listen = (srv) => new Promise((resolve) => srv.listen(0, '127.0.0.1', () => resolve(`http://127.0.0.1:${srv.address().port}`)));

before(async () => {
  dir = mkdtempSync(path.join(os.tmpdir(), 'diffpoints-share-'));
  moto = await startMoto();
  await moto.createBucket('dp-scenes');
  const stores = {
    local: await openSceneStore(dir),
    s3: await openSceneStore('s3://dp-scenes/shared', { env: moto.env }),
  };
  for (const [name, store] of Object.entries(stores)) {
    const srv = createAppServer({ store });
    servers.push({ name, srv, base: await listen(srv) });
  }
});

after(async () => {
  for (const { srv } of servers) srv.close();
  moto?.close();
  rmSync(dir, { recursive: true, force: true });
});

const put = (base, id, body, type = 'image/png') => fetch(`${base}/api/scenes/${id}/thumbnail`, { method: 'PUT', headers: { 'Content-Type': type }, body });
const metaOf = (html) => Object.fromEntries([...html.matchAll(/<meta (?:property|name)="([^"]+)" content="([^"]*)">/g)].map((m) => [m[1], m[2]]));

// a PNG with its IDAT's data replaced (and the CRC made right again)
function withIDAT(bytes, data) {
  const c = readChunks(bytes).find((x) => x.type === 'IDAT');
  const head = Buffer.alloc(8), tail = Buffer.alloc(4);
  head.writeUInt32BE(data.length, 0);
  head.write('IDAT', 4, 'latin1');
  tail.writeUInt32BE(crc32(Buffer.concat([head.subarray(4), data])), 0);
  return Buffer.concat([bytes.subarray(0, c.start), head, data, tail, bytes.subarray(c.start + 12 + c.data.length)]);
}

for (const store of ['local', 's3']) {
  test(`${store} store: thumbnails checked and stored under the scene's id; the share page's tags`, async () => {
    const { base } = servers.find((s) => s.name === store);
    const up = await fetch(`${base}/api/scenes`, { method: 'POST', headers: { 'Content-Type': 'application/octet-stream' }, body: SCENE });
    assert.equal(up.status, 201);
    const { id } = await up.json();

    // before a thumbnail: the page opens, with the DP count and no image
    let page = await fetch(`${base}/?scene=${id}`);
    assert.equal(page.status, 200);
    assert.match(page.headers.get('content-type'), /^text\/html/);
    let html = await page.text();
    assert.ok(html.includes('<script type="module" src="app.js"></script>'), 'the app page');
    let meta = metaOf(html);
    const dps = fmt(dpHeader(SCENE).dpCount);
    assert.equal(meta['og:title'], `diffpoints: a shared scene of ${dps} differential points`);
    assert.match(html, new RegExp(`<title>diffpoints: a shared scene of ${dps} differential points</title>`));
    assert.match(meta['og:description'], new RegExp(`^${dps} DPs from 3×3 samples a patch`));
    assert.equal(meta['og:url'], `${base}/?scene=${id}`);
    assert.equal(meta['twitter:card'], 'summary');
    assert.equal(meta['og:image'], undefined);
    assert.equal((await fetch(`${base}/scenes/${id}.png`)).status, 404);

    // refused, each with a 4xx that says why
    const refusals = [
      ['a non-PNG', Buffer.from('GIF89a not a png at all'), 400, /no PNG signature/],
      ['an oversized file', Buffer.concat([THUMB, Buffer.alloc(MAX_THUMBNAIL_BYTES)]), 413, /exceeds the limit/],
      ['a truncated PNG', THUMB.subarray(0, THUMB.length >> 1), 400, /truncated/],
      ['a PNG cut before IEND', THUMB.subarray(0, THUMB.length - 12), 400, /no IEND/],
      ['a corrupted chunk', Buffer.from(THUMB).fill(0, 100, 120), 400, /CRC/],
      ['image data that is not zlib', withIDAT(THUMB, Buffer.from('definitely not deflate')), 400, /does not inflate/],
      ['image data one row short', withIDAT(THUMB, deflateSync(Buffer.alloc(629 * (1 + 4 * 1200)))), 400, /needs/],
      ['another size', png(640, 480), 400, /1200×630 pixels, this PNG is 640×480/],
    ];
    for (const [what, body, status, error] of refusals) {
      const r = await put(base, id, body);
      assert.equal(r.status, status, what);
      assert.match((await r.json()).error, error, what);
    }
    assert.equal((await put(base, id, THUMB, 'image/jpeg')).status, 415);
    assert.equal((await put(base, '0'.repeat(64), THUMB)).status, 404, 'no such scene');
    assert.equal((await fetch(`${base}/api/scenes/${id}/thumbnail`)).status, 405);
    assert.equal((await fetch(`${base}/scenes/${id}.png`)).status, 404, 'nothing refused was stored');
    const scene = await fetch(`${base}/scenes/${id}.dp`);
    assert.ok(Buffer.from(await scene.arrayBuffer()).equals(SCENE), 'the scene stands');

    // accepted once; a second one leaves the first
    const ok = await put(base, id, THUMB);
    assert.equal(ok.status, 201);
    assert.deepEqual(await ok.json(), { id, thumbnail: `/scenes/${id}.png` });
    assert.equal((await put(base, id, png(1200, 630, 7))).status, 200);
    const got = await fetch(`${base}/scenes/${id}.png`);
    assert.equal(got.headers.get('content-type'), 'image/png');
    assert.ok(Buffer.from(await got.arrayBuffer()).equals(THUMB));

    page = await fetch(`${base}/?scene=${id}`);
    html = await page.text();
    meta = metaOf(html);
    assert.equal(meta['og:image'], `${base}/scenes/${id}.png`);
    assert.equal(meta['twitter:image'], `${base}/scenes/${id}.png`);
    assert.equal(meta['twitter:card'], 'summary_large_image');
    assert.deepEqual([meta['og:image:width'], meta['og:image:height']], ['1200', '630']);
    const proxied = await fetch(`${base}/?scene=${id}`, { headers: { 'X-Forwarded-Proto': 'https' } });
    assert.equal(metaOf(await proxied.text())['og:image'], `${base.replace('http:', 'https:')}/scenes/${id}.png`);

    // not a stored scene: the plain page, 404; not an id: the plain page, for the app to report
    const missing = await fetch(`${base}/?scene=${'1'.repeat(64)}`);
    assert.equal(missing.status, 404);
    assert.equal(metaOf(await missing.text())['og:title'], undefined);
    const bad = await fetch(`${base}/?scene=../../etc`);
    assert.equal(bad.status, 200);
    assert.equal(metaOf(await bad.text())['og:title'], undefined);
  });
}
