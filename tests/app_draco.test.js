// Draco in the app, with real files (tests/fixtures, made by scripts/make_draco_fixtures.js
// from spot.obj with draco3d's encoder and glTF Transform): a bare .drc is decoded by
// draco3d's decoder (served from /node_modules/draco3d/), a Draco-compressed GLB
// (KHR_draco_mesh_compression) by three's GLTFLoader + DRACOLoader; their triangle arrays
// go to the worker, where the core welds them back to spot's 2,930 positions, and are drawn. Corrupt Draco data gives a
// readable error and the app keeps working.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import draco3d from 'draco3d';
import { callCore } from '../cli/core_node.js';
import { coreOptions, DEFAULT_BUILD } from '../web/app/build_options.js';
import { encodeDRC, objToSplitMesh, SPOT_OBJ } from '../scripts/make_draco_fixtures.js';
import {
  startServer, launchBrowser, openPage, waitLoaded, snapshot, foreground, buildDP, dpHeader, dropFile, fmt, root, models, saveShot,
} from './app_helpers.js';

const fixture = (name) => readFileSync(path.join(root, 'tests', 'fixtures', name));
let srv, browser, drc, glb, spotPositions, expected, smallScene;

/** The .drc decoded in node by the same draco3d decoder: the arrays the app hands the core. */
async function decodeInNode(bytes) {
  const M = await draco3d.createDecoderModule({});
  const d = new M.Decoder(), mesh = new M.Mesh();
  try {
    const a = new Int8Array(bytes);
    const status = d.DecodeArrayToMesh(a, a.length, mesh);
    assert.ok(status.ok(), status.error_msg());
    const attr = d.GetAttribute(mesh, d.GetAttributeId(mesh, M.POSITION));
    const np = mesh.num_points(), nf = mesh.num_faces();
    const pp = M._malloc(12 * np), ip = M._malloc(12 * nf);
    d.GetAttributeDataArrayForAllPoints(mesh, attr, M.DT_FLOAT32, 12 * np, pp);
    d.GetTrianglesUInt32Array(mesh, 12 * nf, ip);
    const position = new Float32Array(M.HEAPF32.buffer, pp, 3 * np).slice();
    const index = new Uint32Array(M.HEAPF32.buffer, ip, 3 * nf).slice();
    M._free(pp);
    M._free(ip);
    return { points: np, faces: nf, position, index };
  } finally {
    M.destroy(mesh);
    M.destroy(d);
  }
}

before(async () => {
  srv = await startServer();
  browser = await launchBrowser();
  drc = fixture('spot.drc');
  glb = fixture('spot-draco.glb');
  spotPositions = objToSplitMesh(readFileSync(SPOT_OBJ, 'utf8')).positions;
  const decoded = await decodeInNode(drc);
  const built = await callCore('build', { position: decoded.position, index: decoded.index }, 'spot.drc', coreOptions(DEFAULT_BUILD), undefined);
  expected = { ...decoded, welded: JSON.parse(built.report).mesh.vertices, header: dpHeader(built.file) };
  // a simplified scene to start from (the panel takes the build parameters of a .dp it opens)
  smallScene = await buildDP(path.join(models, 'suzanne.obj'));
});

after(async () => {
  await browser?.close();
  await srv?.close();
});

const message = (page) => page.textContent('#message');

async function dropAndWait(page, name, bytes, loads) {
  await dropFile(page, name, bytes);
  return waitLoaded(page, loads);
}

test('the fixtures are real Draco files of spot', () => {
  assert.equal(drc.subarray(0, 5).toString(), 'DRACO');
  assert.ok(drc.length < 200000 && glb.length < 200000);
  // split at UV seams by the encoder's input, welded back to the OBJ's positions
  assert.equal(spotPositions, 2930);
  assert.ok(expected.points > spotPositions, `${expected.points} Draco points`);
  assert.equal(expected.faces, 5856);
  assert.equal(expected.welded, spotPositions);
  assert.equal(expected.header.sampleCount, spotPositions);
  const json = JSON.parse(glb.subarray(20, 20 + glb.readUInt32LE(12)).toString());
  assert.equal(glb.subarray(0, 4).toString(), 'glTF');
  assert.deepEqual(json.extensionsRequired, ['KHR_draco_mesh_compression']);
  assert.ok(json.meshes[0].primitives[0].extensions.KHR_draco_mesh_compression);
});

test('draco3d\'s decoder is served, the wasm as application/wasm', async () => {
  for (const [file, type] of [['draco_decoder_nodejs.js', /^text\/javascript/], ['draco_decoder.wasm', /^application\/wasm$/]]) {
    const res = await fetch(new URL(`node_modules/draco3d/${file}`, srv.base));
    assert.equal(res.status, 200, file);
    assert.match(res.headers.get('content-type'), type, file);
    assert.ok(Buffer.from(await res.arrayBuffer()).equals(readFileSync(path.join(root, 'node_modules', 'draco3d', file))), file);
  }
});

test('a dropped .drc and a dropped Draco GLB build and draw spot', async () => {
  const { page, errors } = await openPage(browser, srv.base, { defaultScene: smallScene });
  const fetched = [];
  page.on('request', (r) => fetched.push(new URL(r.url()).pathname));
  await waitLoaded(page, 1);
  const h = expected.header;
  let n = 1;
  for (const [name, bytes] of [['spot.drc', drc], ['spot-draco.glb', glb]]) {
    const s = await dropAndWait(page, name, bytes, ++n);
    assert.equal(s.error, null, name);
    // .drc: draco3d's decoder; GLB: three's DRACOLoader with its decoder
    const decoder = name.endsWith('.drc') ? '/node_modules/draco3d/draco_decoder.wasm' : '/node_modules/three/examples/jsm/libs/draco/draco_decoder.wasm';
    assert.ok(fetched.includes(decoder), `${name}: ${decoder} fetched (${fetched.filter((u) => /draco/.test(u))})`);
    assert.equal(s.dps, h.dpCount, `${name}: ${s.dps} DPs`);
    assert.equal(s.dpCount, h.dpCount, name);
    assert.match(await message(page), new RegExp(`^${name.replace('.', '\\.')}: ${fmt(h.dpCount)} differential points from ${fmt(spotPositions)} samples`));
    const header = await page.evaluate(() => window.diffpoints.viewer.scene.header);
    assert.equal(header.sampleCount, spotPositions, `${name}: welded to spot's positions`);
    for (let k = 0; k < 3; k++) {
      assert.ok(Math.abs(header.bboxMin[k] - h.bboxMin[k]) < 1e-6 && Math.abs(header.bboxMax[k] - h.bboxMax[k]) < 1e-6, `${name}: bbox ${header.bboxMin} ${header.bboxMax}`);
    }
    const img = await snapshot(page);
    saveShot(`draco-${name}`, img);
    assert.ok(foreground(img) > 0.05 * img.width * img.height, `${name}: drawn (${foreground(img)} px)`);
    // the reference mode draws the decoded mesh
    await page.evaluate(() => window.diffpoints.viewer.setMode('reference'));
    await page.waitForTimeout(150);
    await page.waitForFunction(() => window.diffpoints.stats.idle, null, { timeout: 60000, polling: 100 });
    const ref = await page.evaluate(() => window.diffpoints.stats.panes[0]);
    assert.deepEqual([ref.primitives, ref.unit], [5856, 'triangles'], name);
    await page.evaluate(() => window.diffpoints.viewer.setMode('dp'));
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('corrupt Draco data gives a readable error, and the app keeps working', async () => {
  const { page, errors } = await openPage(browser, srv.base, { defaultScene: smallScene });
  await waitLoaded(page, 1);
  const name0 = (await page.evaluate(() => window.diffpoints.stats)).name;
  const flipped = Buffer.from(drc);
  for (let i = 100; i < flipped.length; i += 97) flipped[i] ^= 0x5a;
  const cases = [
    ['truncated.drc', drc.subarray(0, drc.length >> 1), /^truncated\.drc: not a readable Draco file \(Failed to decode/],
    ['flipped.drc', flipped, /^flipped\.drc: not a readable Draco file \(Failed to decode/],
    ['text.drc', Buffer.from('DRACO but not really'), /^text\.drc: not a readable Draco file/],
    ['notdraco.drc', Buffer.from('hello world, this is not Draco at all'), /^notdraco\.drc: not a readable Draco file \(no Draco header\)/],
    ['points.drc', await encodeDRC({ position: expected.position }), /^points\.drc: a Draco point cloud \(no triangles\)/],
  ];
  // a Draco GLB whose compressed stream is cut short
  const badGlb = Buffer.from(glb);
  const binStart = 20 + glb.readUInt32LE(12) + 8;
  badGlb.fill(0, binStart + 2000, binStart + 18000);
  cases.push(['broken-draco.glb', badGlb, /^broken-draco\.glb: not a readable glTF file/]);
  for (const [name, bytes, re] of cases) {
    await dropFile(page, name, bytes);
    await page.waitForFunction((n) => document.getElementById('message').textContent.startsWith(n), name, { timeout: 30000 });
    const text = await message(page);
    assert.match(text, re, text);
    assert.equal(await page.isVisible('#message.error'), true, name);
    const s = await page.evaluate(() => window.diffpoints.stats);
    assert.equal(s.name, name0, `${name}: the scene before it stays`);
  }
  // and a good file after them opens
  const s = await dropAndWait(page, 'spot.drc', drc, 2);
  assert.equal(s.error, null);
  assert.equal(s.dps, expected.header.dpCount);
  assert.equal(await page.isVisible('#message.error'), false);
  assert.ok(foreground(await snapshot(page)) > 10000);
  assert.deepEqual(errors.filter((e) => !/Draco|DRACO|glTF/i.test(e)), []);
  await page.close();
});
