// Two `diffpoints serve` processes over one bucket (moto, server_moto.js): the way past
// one machine. Concurrent identical and distinct uploads across both; kill -9 of either
// in the middle of an upload, which leaves no object behind and the other one serving;
// and, after each restart, both serving every scene.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import { killServers, killed, request, sha256, spawnServe, syntheticScene } from './server_helpers.js';
import { assertConcurrentUploads } from './server_checks.js';
import { startMoto } from './server_moto.js';

const BUCKET = 'dp-shared';
let moto;
const servers = [];
const uploaded = []; // every scene stored so far
const serve = () => spawnServe(['--store', `s3://${BUCKET}/scenes`], { ...process.env, ...moto.env });
const keys = async () => (await moto.keys(BUCKET)).map((key) => key.replace(/^scenes\/|\.dp$/g, ''));

before(async () => {
  moto = await startMoto();
  await moto.createBucket(BUCKET);
  servers.push(await serve(), await serve());
});

after(() => {
  killServers();
  moto?.close();
});

async function servesEverything(port) {
  const downloads = await Promise.all(uploaded.map((body) => request(port, { path: `/scenes/${sha256(body)}.dp` })));
  uploaded.forEach((body, k) => assert.ok(downloads[k].status === 200 && downloads[k].body.equals(body), `scene ${k} from port ${port}`));
}

test('concurrent identical and distinct uploads across two servers', async () => {
  const ids = await assertConcurrentUploads(servers.map((s) => s.port));
  assert.deepEqual(await keys(), [...ids].sort());
  uploaded.push(syntheticScene(1000, 2000), ...Array.from({ length: 25 }, (_, i) => syntheticScene(1001 + i, 500 + 40 * i)));
  assert.deepEqual(uploaded.map(sha256), ids);
});

for (const victim of [0, 1]) {
  test(`kill -9 of server ${victim + 1} mid-upload: no object, the other serves, then both again`, async () => {
    const scene = syntheticScene(2000 + victim, 20000);
    const upload = http.request({ host: '127.0.0.1', port: servers[victim].port, method: 'POST', path: '/api/scenes', agent: false });
    upload.on('error', () => {}); // its server is about to vanish
    upload.write(scene.subarray(0, scene.length >> 1));
    await new Promise((resolve) => setTimeout(resolve, 200));
    await killed(servers[victim].child);
    upload.destroy();
    assert.deepEqual(await keys(), uploaded.map(sha256).sort()); // nothing partial
    await servesEverything(servers[1 - victim].port);

    servers[victim] = await serve();
    // The interrupted scene, sent to both at once: S3 lets exactly one create it.
    const answers = await Promise.all(servers.map(({ port }) => request(port, { method: 'POST', path: '/api/scenes', body: scene })));
    assert.deepEqual(answers.map((r) => r.status).sort(), [200, 201]);
    uploaded.push(scene);
    assert.deepEqual(await keys(), uploaded.map(sha256).sort());
    for (const { port } of servers) await servesEverything(port);
  });
}
