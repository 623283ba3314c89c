// kill -9 in the middle of an upload: the server runs as a child process, receives half a
// scene in a slow chunked upload, dies, and is restarted on the same store. Nothing but
// complete scenes may be there or be served, and the leftovers are cleaned at start.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import { readdirSync, readFileSync, rmSync, statSync, writeFileSync, existsSync } from 'node:fs';
import path from 'node:path';
import { tempDir } from './cli_helpers.js';
import { request, json, sha256, syntheticScene, spawnServe, killed, killServers, until } from './server_helpers.js';

const parent = tempDir();
const store = path.join(parent, 'store');
after(() => {
  killServers();
  rmSync(parent, { recursive: true, force: true });
});

const serve = () => spawnServe(['--store', store]);

const incoming = () => readdirSync(path.join(store, '.incoming'));
const scenes = () => readdirSync(store).filter((n) => n.endsWith('.dp')).sort();

test('a kill -9 mid-upload leaves no partial scene, and the restart cleans up', async () => {
  const kept = syntheticScene(3);
  const scene = syntheticScene(4, 40000); // 2.5 MB: more than the store hashes in memory first
  let server = await serve();
  assert.equal((await request(server.port, { method: 'POST', path: '/api/scenes', body: kept })).status, 201);

  // Half the scene, chunked, and then nothing: the upload hangs open until the kill.
  const upload = http.request({ host: '127.0.0.1', port: server.port, method: 'POST', path: '/api/scenes', agent: false });
  upload.on('error', () => {}); // the server is about to vanish under it
  upload.write(scene.subarray(0, scene.length >> 1));
  await until('the partial upload on disk', () => incoming().some((n) => statSync(path.join(store, '.incoming', n)).size > 0));
  await killed(server.child);
  upload.destroy();

  assert.deepEqual(scenes(), [`${sha256(kept)}.dp`]);
  assert.equal(incoming().length, 1); // the dead upload's temp file, as the crash left it
  // A leftover named like a scene must not become one either.
  writeFileSync(path.join(store, '.incoming', `${sha256(scene)}.dp`), scene.subarray(0, 100));

  server = await serve();
  assert.deepEqual(incoming(), []);
  assert.deepEqual(scenes(), [`${sha256(kept)}.dp`]);
  assert.deepEqual(readFileSync(path.join(store, `${sha256(kept)}.dp`)), kept);
  assert.equal((await request(server.port, { path: `/scenes/${sha256(scene)}.dp` })).status, 404);
  const again = await request(server.port, { path: `/scenes/${sha256(kept)}.dp` });
  assert.ok(again.body.equals(kept));

  // The interrupted scene uploads cleanly now.
  const r = await request(server.port, { method: 'POST', path: '/api/scenes', body: scene });
  assert.equal(r.status, 201);
  assert.ok((await request(server.port, { path: json(r).scene })).body.equals(scene));
  await killed(server.child);
  assert.ok(existsSync(path.join(store, `${sha256(scene)}.dp`)));
});
