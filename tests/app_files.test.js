// Opening models in the app: a dropped OBJ is built in the worker with progress by stage
// and then drawn; a .dp opens directly; a glTF goes through GLTFLoader → PLY → the core; a
// corrupt file gives its error and a good one after it still works; cancel stops a build
// and keeps the scene before it. The default scene is replaced by a small one here.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { nurbsSphereObj } from './nurbs_fixtures.js';
import {
  startServer, launchBrowser, openPage, waitLoaded, snapshot, foreground, buildDP, openFile, dropFile, models, dpHeader, fmt, DEFAULT_BUILD,
} from './app_helpers.js';

const SQUARE = 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n';
let srv, browser, smallScene, spotDP, spot, square, octahedron;

before(async () => {
  srv = await startServer();
  browser = await launchBrowser();
  smallScene = await buildDP(path.join(models, 'suzanne.obj'));
  // what the app builds with its default parameters
  spotDP = await buildDP(path.join(models, 'spot.obj'));
  spot = dpHeader(spotDP);
  square = dpHeader(await buildDP(Buffer.from(SQUARE), undefined, 'square.obj'));
  const octa = 'v 2 0 0\nv -2 0 0\nv 0 2 0\nv 0 -2 0\nv 0 0 2\nv 0 0 -2\n' +
    'f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n';
  octahedron = dpHeader(await buildDP(Buffer.from(octa), undefined, 'octahedron.obj'));
});

after(async () => {
  await browser?.close();
  await srv?.close();
});

async function freshPage() {
  const opened = await openPage(browser, srv.base, { defaultScene: smallScene });
  await waitLoaded(opened.page, 1);
  return opened;
}

/** An octahedron as a glTF with its buffer embedded: 6 vertices, 8 triangles. */
function octahedronGLTF() {
  const pos = new Float32Array([1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1]);
  const idx = new Uint16Array([0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5]);
  const bin = Buffer.concat([Buffer.from(pos.buffer), Buffer.from(idx.buffer)]);
  return Buffer.from(JSON.stringify({
    asset: { version: '2.0' },
    scene: 0, scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0, scale: [2, 2, 2] }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }],
    buffers: [{ byteLength: bin.length, uri: `data:application/octet-stream;base64,${bin.toString('base64')}` }],
    bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: 72 }, { buffer: 0, byteOffset: 72, byteLength: 48 }],
    accessors: [
      { bufferView: 0, componentType: 5126, count: 6, type: 'VEC3', min: [-1, -1, -1], max: [1, 1, 1] },
      { bufferView: 1, componentType: 5123, count: 24, type: 'SCALAR' },
    ],
  }));
}

/** The same glTF as a GLB: its JSON (buffer URI dropped) and the buffer as the BIN chunk. */
function toGLB(gltfJson) {
  const json = JSON.parse(gltfJson);
  const bin = Buffer.from(json.buffers[0].uri.split(',')[1], 'base64');
  delete json.buffers[0].uri;
  const pad = (b, c) => Buffer.concat([b, Buffer.alloc((4 - (b.length % 4)) % 4, c)]);
  const j = pad(Buffer.from(JSON.stringify(json)), 0x20), b = pad(bin, 0);
  const head = Buffer.alloc(12);
  head.write('glTF', 0);
  head.writeUInt32LE(2, 4);
  head.writeUInt32LE(12 + 8 + j.length + 8 + b.length, 8);
  const chunk = (data, type) => {
    const h = Buffer.alloc(8);
    h.writeUInt32LE(data.length, 0);
    h.writeUInt32LE(type, 4);
    return Buffer.concat([h, data]);
  };
  return Buffer.concat([head, chunk(j, 0x4e4f534a), chunk(b, 0x004e4942)]);
}

test('a dropped OBJ shows build progress by stage, then its DPs drawn', async () => {
  const { page, errors } = await freshPage();
  await dropFile(page, 'spot.obj', readFileSync(path.join(models, 'spot.obj')));
  // The status bar shows while the core works; a fast build may be done before a poll sees
  // it, so either is fine here: the stages below come from what the bar was given.
  await page.waitForFunction(() => !document.getElementById('status').hidden || window.diffpoints?.stats?.loads >= 2,
    null, { timeout: 30000, polling: 20 });
  const s = await waitLoaded(page, 2);
  assert.equal(s.error, null);
  assert.equal(s.name, 'spot.dp');
  assert.equal(s.dps, spot.dpCount);
  assert.equal(s.panes[0].primitives, spot.dpCount);
  const stages = new Set(s.progressLog.map(([stage]) => stage));
  const want = ['parse', 'curvature', 'sizing', 'encode'].concat(spot.dpCount < spot.sampleCount ? ['simplify'] : [], DEFAULT_BUILD.fit ? ['fit'] : []);
  for (const st of want) assert.ok(stages.has(st), `stage ${st} reported (${[...stages]})`);
  assert.equal(await page.textContent('#message'), `spot.obj: ${fmt(spot.dpCount)} differential points from ${fmt(spot.sampleCount)} samples, ${(spotDP.length / 1024).toFixed(1)} KB (${(spotDP.length / spot.dpCount).toFixed(2)} bytes/DP)`);
  assert.equal(await page.isHidden('#status'), true);
  const img = await snapshot(page);
  assert.ok(foreground(img) > 0.05 * img.width * img.height, 'spot covers the view');

  // a new eps in the panel rebuilds the same model, keeping the view
  const camera = await page.evaluate(() => window.diffpoints.viewState().camera);
  const eps = page.locator('#panel .lil-controller', { has: page.locator('.lil-name', { hasText: /^eps/ }) }).locator('input');
  await eps.fill('0.05');
  await eps.press('Enter');
  const r = await waitLoaded(page, 3);
  assert.equal(r.name, 'spot.dp');
  const h = await page.evaluate(() => window.diffpoints.viewer.scene.header);
  assert.ok(Math.abs(h.eps - 0.05) < 1e-6, `rebuilt with eps ${h.eps}`);
  assert.deepEqual(await page.evaluate(() => window.diffpoints.viewState().camera), camera);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a corrupt file shows its error and a good file after it still works', async () => {
  const { page } = await freshPage();
  await openFile(page, 'broken.ply', 'ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n');
  await page.waitForSelector('#message.error', { timeout: 30000 });
  assert.match(await page.textContent('#message'), /broken\.ply/);

  const bad = Buffer.from(spotDP);
  bad[Math.floor(bad.length / 2)] ^= 0x55;
  await openFile(page, 'corrupt.dp', bad);
  await page.waitForFunction(() => /corrupt\.dp/.test(document.getElementById('message').textContent), null, { timeout: 30000 });
  assert.match(await page.textContent('#message'), /corrupt\.dp: .*checksum mismatch/);
  assert.equal(await page.isVisible('#message.error'), true);

  await openFile(page, 'notes.txt', 'hello');
  await page.waitForFunction(() => /notes\.txt/.test(document.getElementById('message').textContent), null, { timeout: 30000 });
  assert.match(await page.textContent('#message'), /notes\.txt: not a model/);

  const before = (await page.evaluate(() => window.diffpoints.stats)).loads;
  await openFile(page, 'square.obj', SQUARE, 'text/plain');
  const s = await waitLoaded(page, before + 1);
  assert.match(await page.textContent('#message'), new RegExp(`^square\\.obj: ${square.dpCount} differential points`));
  assert.equal(await page.isVisible('#message.error'), false);
  assert.equal(s.dps, square.dpCount);
  await page.close();
});

test('a .dp opens directly; glTF and GLB are built through the worker; a bad Draco file is refused', async () => {
  const { page, errors } = await freshPage();
  await openFile(page, 'spot.dp', spotDP);
  let s = await waitLoaded(page, 2);
  assert.equal(s.name, 'spot.dp');
  assert.equal(s.dps, spot.dpCount);
  assert.equal(s.bytes, spotDP.length);
  assert.deepEqual(s.progressLog, [], 'no build: the .dp was decoded directly');
  assert.match(await page.textContent('#message'), new RegExp(`^spot\\.dp: ${fmt(spot.dpCount)} differential points`));

  await openFile(page, 'octahedron.gltf', octahedronGLTF(), 'model/gltf+json');
  s = await waitLoaded(page, 3);
  assert.equal(s.error, null);
  assert.equal(s.name, 'octahedron.dp');
  assert.equal(s.dps, octahedron.dpCount);
  assert.match(await page.textContent('#message'), new RegExp(`^octahedron\\.gltf: ${octahedron.dpCount} differential points from 6 samples`));
  const box = await page.evaluate(() => window.diffpoints.viewer.scene.header.bboxMax);
  assert.ok(Math.abs(box[0] - 2) < 1e-3, `node scale applied: bbox max ${box}`);

  await openFile(page, 'octahedron.glb', toGLB(octahedronGLTF()));
  s = await waitLoaded(page, 4);
  assert.equal(s.name, 'octahedron.dp');
  assert.equal(s.dps, octahedron.dpCount);

  await openFile(page, 'bad.drc', Buffer.from('DRACO but not really'));
  await page.waitForFunction(() => /bad\.drc/.test(document.getElementById('message').textContent), null, { timeout: 30000 });
  assert.match(await page.textContent('#message'), /bad\.drc: not a readable Draco file/);
  assert.equal((await page.evaluate(() => window.diffpoints.stats)).name, 'octahedron.dp');
  assert.deepEqual(errors.filter((e) => !/Draco|DRACO/.test(e)), []);
  await page.close();
});

test('cancel stops a build and keeps the scene before it', async () => {
  const { page } = await freshPage();
  const teapot = readFileSync(path.join(models, 'teapot.bpt'));
  await openFile(page, 'teapot.bpt', teapot, 'text/plain');
  await page.waitForSelector('#cancel:visible', { timeout: 30000 });
  await page.click('#cancel');
  await page.waitForFunction(() => /cancelled/.test(document.getElementById('message').textContent), null, { timeout: 30000 });
  assert.match(await page.textContent('#message'), /teapot\.bpt: build cancelled; the previous scene stays/);
  const s = await page.evaluate(() => window.diffpoints.stats);
  assert.equal(s.name, 'teapot.dp'); // the default scene's name (its bytes are suzanne's here)
  assert.equal(await page.isHidden('#status'), true);
  // the worker restarted: a build after the cancel still works
  await openFile(page, 'square.obj', SQUARE, 'text/plain');
  await page.waitForFunction(() => /^square\.obj: \d+ differential points/.test(document.getElementById('message').textContent), null, { timeout: 60000 });
  await page.close();
});


test('OFF, STL and free-form OBJ build in the worker; the reference mode draws their source', async () => {
  const { page, errors } = await freshPage();
  const tetra = [[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]];
  const faces = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]];
  const off = `OFF\n4 4 0\n${tetra.map((v) => v.join(' ')).join('\n')}\n${faces.map((f) => `3 ${f.join(' ')}`).join('\n')}\n`;
  const stl = `solid t\n${faces.map((f) => `facet normal 0 0 0\nouter loop\n${f.map((i) => `vertex ${tetra[i].join(' ')}`).join('\n')}\nendloop\nendfacet`).join('\n')}\nendsolid t\n`;
  let loads = 1;
  for (const [name, text] of [['tetra.off', off], ['tetra.stl', stl]]) {
    await openFile(page, name, text, 'text/plain');
    const s = await waitLoaded(page, ++loads);
    assert.equal(s.error, null, name);
    assert.equal(s.name, name.replace(/\.\w+$/, '.dp'));
    assert.ok(s.dps >= 1 && s.dps <= 4, `${name}: ${s.dps} DPs`);
    await page.evaluate(() => window.diffpoints.viewer.setMode('reference'));
    await page.waitForFunction(() => window.diffpoints.stats.panes[0]?.unit === 'triangles' && window.diffpoints.stats.idle, null, { timeout: 30000 });
    const r = await page.evaluate(() => window.diffpoints.stats.panes[0]);
    assert.equal(r.primitives, 4, `${name}: the reference has the 4 triangles`);
    await page.evaluate(() => window.diffpoints.viewer.setMode('dp'));
  }
  await openFile(page, 'sphere.obj', nurbsSphereObj(2.5), 'text/plain');
  const s = await waitLoaded(page, ++loads);
  assert.equal(s.name, 'sphere.dp');
  assert.equal(await page.evaluate(() => window.diffpoints.viewer.scene.header.source), 'parametric');
  assert.ok(s.dps > 10);
  // the core tessellates the patch for the reference view: 48 × 48 cells, two triangles each
  await page.evaluate(() => window.diffpoints.viewer.setMode('reference'));
  await page.waitForFunction(() => window.diffpoints.stats.panes[0]?.unit === 'triangles' && window.diffpoints.stats.idle, null, { timeout: 30000 });
  assert.equal((await page.evaluate(() => window.diffpoints.stats.panes[0])).primitives, 2 * 48 * 48);
  assert.deepEqual(errors, []);
  await page.close();
});
