// The attack run of issue 13 as tests, one a defect, on 127.0.0.1, bounded in count and
// time: refusals a plain node client must receive, the /wasm/ allow-list and symlinks, a
// really full disk, stalled uploads against the budget and the pace limits, and a second
// server on the same store.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import http from 'node:http';
import { existsSync, mkdirSync, readdirSync, readFileSync, rmSync, symlinkSync, writeFileSync, openSync, writeSync, closeSync } from 'node:fs';
import path from 'node:path';
import { root, tempDir } from './cli_helpers.js';
import { createAppServer } from '../server/app_server.js';
import { LocalSceneStore } from '../server/local_scene_store.js';
import { DRACO3D_FILES, DRACO3D_PATH } from '../web/app/gltf_to_mesh.js';
import { json, killServers, request, sha256, spawnServe, startServer, syntheticScene, until } from './server_helpers.js';

const parent = tempDir();
after(() => {
  killServers();
  rmSync(parent, { recursive: true, force: true });
});

// One POST with the body written at once (no Expect: 100-continue), as a plain node
// client sends it: the status it received, or the error it got instead.
function postAtOnce(port, body, headers) {
  return new Promise((resolve) => {
    let status = null;
    const req = http.request({ host: '127.0.0.1', port, method: 'POST', path: '/api/scenes', headers, agent: false }, (res) => {
      status = res.statusCode;
      res.resume();
      res.on('end', () => resolve(status));
      res.on('error', () => resolve(status));
    });
    req.on('error', (e) => status ?? resolve(e.code));
    req.end(body);
  });
}

test('defect 1: early refusals reach a client still sending its body', async (t) => {
  const server = await spawnServe(['--store', path.join(parent, 'refusals'), '--max-upload-mb', '8']);
  const oversized = Buffer.alloc(9437184, 7); // declared over the limit: 413 before a byte is read
  const badMagic = Buffer.alloc(7 << 20, 7); // 400 at the first bytes
  const groups = [
    ['Content-Length 9437184 over 8 MiB', oversized, { 'Content-Length': oversized.length }, 413],
    ['7 MiB with a bad magic', badMagic, { 'Content-Length': badMagic.length }, 400],
    ['9 MiB chunked (no length) over 8 MiB', oversized, {}, 413],
  ];
  for (const [name, body, headers, expected] of groups) {
    const got = [];
    for (let round = 0; round < 3; round++) {
      got.push(...(await Promise.all(Array.from({ length: 20 }, () => postAtOnce(server.port, body, headers)))));
    }
    const answered = got.filter((s) => s === expected).length;
    t.diagnostic(`${name}: ${answered} of ${got.length} clients received ${expected}`);
    assert.deepEqual(got.filter((s) => s !== expected), [], name);
  }
  assert.equal((await request(server.port, { method: 'POST', path: '/api/scenes', body: syntheticScene(1) })).status, 201);
});

test('defect 2: /wasm/ serves only the core, node_modules only what the page loads, no symlink out', async () => {
  const srv = await startServer();
  const wasm = path.join(root, 'build', 'wasm');
  // What a CMake build leaves beside the core (planted if this checkout's build lacks it),
  // and a symlink named like the core that leads out of the folder.
  const planted = [];
  const plant = (name, make) => {
    const file = path.join(wasm, name);
    if (existsSync(file)) return;
    make(file);
    planted.push(file);
  };
  try {
    plant('CMakeCache.txt', (f) => writeFileSync(f, `CMAKE_HOME_DIRECTORY:INTERNAL=${root}\n`));
    plant('build.ninja', (f) => writeFileSync(f, 'rule cc\n'));
    plant('libdpcore.a', (f) => writeFileSync(f, '!<arch>\n'));
    plant('third_party_include', (f) => symlinkSync('/usr/include', f));
    plant('dpcore_planted.mjs', (f) => symlinkSync(path.join(root, 'package.json'), f));
    const refused = [
      '/wasm/CMakeCache.txt', '/wasm/build.ninja', '/wasm/.ninja_log', '/wasm/libdpcore.a', '/wasm/cmake_install.cmake',
      '/wasm/CMakeFiles/CMakeOutput.log', '/wasm/third_party_include/stdio.h', '/wasm/third_party_include/Eigen/Core',
      '/wasm/dpcore_planted.mjs', '/wasm/dpcore_node.cjs',
      '/node_modules/three/package.json', '/node_modules/three/src/Three.js', '/node_modules/three/README.md',
      '/node_modules/lil-gui/package.json', '/node_modules/draco3d/package.json', '/node_modules/draco3d/draco_encoder.wasm',
      '/node_modules/@sparkjsdev/spark/package.json', '/node_modules/@sparkjsdev/spark/dist/spark.module.js.map',
    ];
    for (const urlPath of refused) assert.equal((await request(srv.port, { path: urlPath })).status, 404, urlPath);
    // Everything the pages do load stays served: the import maps, the core, the Draco decoders.
    const importMap = JSON.parse(/<script type="importmap">([\s\S]*?)<\/script>/.exec(readFileSync(path.join(root, 'web', 'index.html'), 'utf8'))[1]);
    const renderMap = JSON.parse(/<script type="importmap">([\s\S]*?)<\/script>/.exec(readFileSync(path.join(root, 'web', 'render', 'render_page.html'), 'utf8'))[1]);
    const served = [
      ...Object.values(renderMap.imports).map((target) => (target.endsWith('/') ? `${target}postprocessing/Pass.js` : target)),
      ...Object.values(importMap.imports).map((target) => (target.endsWith('/') ? `${target}loaders/GLTFLoader.js` : target)),
      '/node_modules/three/build/three.core.js', '/node_modules/three/examples/jsm/libs/draco/draco_decoder.wasm',
      ...Object.values(DRACO3D_FILES).map((name) => `${DRACO3D_PATH}${name}`),
      '/wasm/dpcore_web.mjs', '/wasm/dpcore_web.wasm', '/', '/app.js', '/public/scenes/teapot.dp',
    ];
    for (const urlPath of served) assert.equal((await request(srv.port, { path: urlPath, method: 'HEAD' })).status, 200, urlPath);
  } finally {
    for (const file of planted) rmSync(file, { force: true });
    await srv.close();
  }
});

test('defect 5: a really full disk answers 507 with a reason, and a stored scene still 200', async (t) => {
  const mnt = path.join(parent, 'full');
  mkdirSync(mnt);
  try {
    execFileSync('mount', ['-t', 'tmpfs', '-o', 'size=2m', 'tmpfs', mnt], { stdio: 'pipe' });
  } catch (e) {
    t.skip(`cannot mount a 2 MiB tmpfs here (needs root): ${String(e.stderr || e.message).trim()}`);
    return;
  }
  let store, server;
  try {
    // 256 KiB in memory: the small scenes are hashed before any write, the large ones
    // stream to a .part file, so both ways meet the full disk.
    store = await LocalSceneStore.open(path.join(mnt, 'store'), { memoryBytes: 256 << 10 });
    server = createAppServer({ store });
    await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
    const port = server.address().port;
    const upload = (body) => request(port, { method: 'POST', path: '/api/scenes', body });
    const small = syntheticScene(51, 2000);
    const large = syntheticScene(52, 10000);
    assert.ok(small.length < 256 << 10 && large.length > 256 << 10);
    assert.equal((await upload(small)).status, 201);
    assert.equal((await upload(large)).status, 201);
    // Fill the rest of the disk.
    const filler = path.join(mnt, 'filler');
    const fd = openSync(filler, 'w');
    try {
      for (const block = Buffer.alloc(64 << 10, 1); ;) writeSync(fd, block);
    } catch (e) {
      assert.equal(e.code, 'ENOSPC');
    } finally {
      closeSync(fd);
    }
    for (const [name, body] of [['small', syntheticScene(53, 2000)], ['large', syntheticScene(54, 10000)]]) {
      const r = await upload(body);
      assert.equal(r.status, 507, `a new ${name} scene`);
      assert.match(json(r).error, /no space left \(ENOSPC\)/);
    }
    for (const [name, body] of [['small', small], ['large', large]]) {
      const r = await upload(body);
      assert.equal(r.status, 200, `the ${name} scene again`);
      assert.equal(json(r).id, sha256(body));
    }
    assert.deepEqual(readdirSync(path.join(mnt, 'store', '.incoming')), []);
    assert.deepEqual(readdirSync(path.join(mnt, 'store')).filter((n) => n.endsWith('.dp')).sort(), [`${sha256(small)}.dp`, `${sha256(large)}.dp`].sort());
    // Space again: new scenes go in.
    rmSync(filler);
    assert.equal((await upload(syntheticScene(53, 2000))).status, 201);
  } finally {
    if (server) await new Promise((resolve) => server.close(resolve));
    store?.close();
    execFileSync('umount', [mnt]);
  }
});

// An upload of `body` that sends the first `sent` bytes and then nothing; `answer`
// resolves the response it is finally given (or the error that ended it).
function stalledUpload(port, body, sent) {
  const req = http.request({ host: '127.0.0.1', port, method: 'POST', path: '/api/scenes', headers: { 'Content-Length': body.length }, agent: false });
  const answer = new Promise((resolve) => {
    req.on('response', (res) => {
      const parts = [];
      res.on('data', (c) => parts.push(c));
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, body: Buffer.concat(parts) }));
    });
    req.on('error', (e) => resolve({ status: e.code }));
  });
  req.write(body.subarray(0, sent));
  return { req, answer };
}

test('defect 6: stalled uploads hold at most the budget, are cut by the pace limits, and let go when they end', async () => {
  const scene = syntheticScene(61); // 19 kB
  const big = syntheticScene(60, 4000); // 257 kB
  const paced = await startServer({ maxUploadBytes: 300_000, uploadBudgetBytes: 2 * big.length + 1000, minUploadBytesPerSecond: 10_000, uploadRateWindowMs: 3000 });
  try {
    const stalled = [stalledUpload(paced.port, big, 1000), stalledUpload(paced.port, big, 1000)];
    await until('the budget taken', async () => (await request(paced.port, { method: 'POST', path: '/api/scenes', body: scene })).status === 503);
    const busy = await request(paced.port, { method: 'POST', path: '/api/scenes', body: scene });
    assert.equal(busy.status, 503);
    assert.equal(busy.headers['retry-after'], '5');
    assert.match(json(busy).error, /busy/);
    // Without a length the budget is taken as the bytes arrive: refused at the first.
    assert.equal((await request(paced.port, { method: 'POST', path: '/api/scenes', body: [scene] })).status, 503);
    // Waiting for 100 Continue: refused before it sends a byte.
    assert.equal((await request(paced.port, { method: 'POST', path: '/api/scenes', body: scene, headers: { Expect: '100-continue' } })).status, 503);
    // Below 10 kB/s over 3 s: 408, which the stalled clients do receive.
    for (const { answer } of stalled) {
      const r = await answer;
      assert.equal(r.status, 408);
      assert.match(JSON.parse(r.body).error, /slower than/);
    }
    assert.equal((await request(paced.port, { method: 'POST', path: '/api/scenes', body: syntheticScene(62) })).status, 201);
  } finally {
    await paced.close();
  }

  const timed = await startServer({ maxUploadBytes: big.length, uploadBudgetBytes: big.length + 1000, minUploadBytesPerSecond: 0, uploadTimeoutMs: 3000 });
  try {
    // A client that goes away gives its share back at once.
    const gone = stalledUpload(timed.port, big, 1000);
    await until('the budget taken', async () => (await request(timed.port, { method: 'POST', path: '/api/scenes', body: scene })).status === 503);
    gone.req.destroy();
    await until('the budget given back', async () => (await request(timed.port, { method: 'POST', path: '/api/scenes', body: scene })).status < 300);
    // No rate limit here, but the whole body within 3 s.
    const slow = stalledUpload(timed.port, big, 1000);
    const r = await slow.answer;
    assert.equal(r.status, 408);
    assert.match(JSON.parse(r.body).error, /took longer than 3 s/);
  } finally {
    await timed.close();
  }
});

test('defect 7: a second serve on the same store is refused and leaves the first one alone', async () => {
  const store = path.join(parent, 'shared-store');
  const incoming = path.join(store, '.incoming');
  mkdirSync(incoming, { recursive: true });
  // Left by a process that is gone, and by one that is alive (this one): only the first is
  // anybody's to clean.
  writeFileSync(path.join(incoming, '4194305-0a0b.part'), 'dead');
  writeFileSync(path.join(incoming, `${process.pid}-0c0d.part`), 'alive');
  const first = await spawnServe(['--store', store]);
  assert.deepEqual(readdirSync(incoming), [`${process.pid}-0c0d.part`]);
  rmSync(path.join(incoming, `${process.pid}-0c0d.part`));

  const scene = syntheticScene(70, 40000); // 2.5 MB: streamed to a .part file
  const req = http.request({ host: '127.0.0.1', port: first.port, method: 'POST', path: '/api/scenes', agent: false });
  const answer = new Promise((resolve, reject) => {
    req.on('response', (res) => {
      const parts = [];
      res.on('data', (c) => parts.push(c));
      res.on('end', () => resolve({ status: res.statusCode, body: Buffer.concat(parts) }));
    });
    req.on('error', reject);
  });
  req.write(scene.subarray(0, 2_000_000));
  await until('the upload on disk', () => readdirSync(incoming).length === 1);

  const second = await spawnServe(['--store', store]).then(
    () => assert.fail('a second serve started on the same store'),
    (e) => e,
  );
  assert.equal(second.code, 1);
  assert.match(second.stderr, new RegExp(`in use by another diffpoints serve \\(pid ${first.child.pid}\\)`));
  assert.equal(readdirSync(incoming).length, 1);

  req.end(scene.subarray(2_000_000));
  const r = await answer;
  assert.equal(r.status, 201, r.body.toString());
  assert.ok((await request(first.port, { path: `/scenes/${sha256(scene)}.dp` })).body.equals(scene));
});
