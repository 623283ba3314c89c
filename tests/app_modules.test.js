// The app's modules that need no browser: the view state in a URL, the streaming decoder
// loop, glTF's triangle arrays into the real core, which files open how.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { encodeHash, decodeHash, sceneIdFrom, sceneUrl } from '../web/app/url_state.js';
import { streamDP, memoryReader } from '../web/app/scene_stream.js';
import { kindOf, pickMain } from '../web/app/file_open.js';
import { BASELINES } from '../web/app/mode_labels.js';
import { MODES } from '../web/render/render_modes.js';
import { buildDP, dpHeader, models } from './app_helpers.js';
import { callCore } from '../cli/core_node.js';
import { coreOptions } from '../web/app/build_options.js';

test('the view state survives the URL hash', () => {
  const state = {
    mode: 'dp-exact', split: true, baseline: 'ep', up: 'z', doubleSided: true,
    camera: { position: [1.2345678, -2, 3.5e-7], target: [0, 0.25, -1] },
    lights: [
      { type: 'directional', position: [0.1, 0.2, 0.97], diffuse: [0.75, 0.75, 0.75], specular: [0.75, 0.75, 0.75] },
      { type: 'point', position: [10, -3, 4], diffuse: [0, 1, 0], specular: [1, 0, 0.125] },
    ],
    shininess: 12, ambient: 0.06,
    material: { override: true, diffuse: [0.8, 0.5, 0.3], specular: [0.2, 0.2, 0.2] },
  };
  const hash = encodeHash(state);
  assert.match(hash, /^mode=dp-exact&split=ep&up=z&ds=1&cam=1\.234568,-2,3\.5e-7,0,0\.25,-1&lights=d,0\.1,0\.2,0\.97,0\.75,0\.75,0\.75;p,10,-3,4,0,1,0,1,0,0\.125&shin=12&amb=0\.06&kd=/);
  const { state: back, ignored } = decodeHash(`#${hash}`, { modes: MODES, baselines: BASELINES });
  assert.deepEqual(ignored, []);
  assert.equal(back.mode, 'dp-exact');
  assert.equal(back.split, true);
  assert.equal(back.baseline, 'ep');
  assert.equal(back.up, 'z');
  assert.equal(back.doubleSided, true);
  assert.deepEqual(back.camera.target, [0, 0.25, -1]);
  assert.ok(Math.abs(back.camera.position[0] - 1.2345678) < 1e-6);
  assert.deepEqual(back.lights, state.lights);
  assert.equal(back.shininess, 12);
  assert.deepEqual(back.material, state.material);
  // not split: no split parameter
  assert.doesNotMatch(encodeHash({ ...state, split: false }), /split=/);
});

test('lights in the hash: two colours each, and the one colour of older links', () => {
  // a link made before lights had two colours: its colour is both
  const old = decodeHash('#lights=d,0,1,1,0.5,0.25,1;p,3,4,5,0.2,0.2,0.2');
  assert.deepEqual(old.ignored, []);
  assert.deepEqual(old.state.lights, [
    { type: 'directional', position: [0, 1, 1], diffuse: [0.5, 0.25, 1], specular: [0.5, 0.25, 1] },
    { type: 'point', position: [3, 4, 5], diffuse: [0.2, 0.2, 0.2], specular: [0.2, 0.2, 0.2] },
  ]);
  // and a state that still has one colour a light (as before) is written in that form
  assert.equal(encodeHash({ lights: [{ type: 'point', position: [1, 2, 3], color: [0.1, 0.2, 0.3] }] }), 'lights=p,1,2,3,0.1,0.2,0.3');
  // two colours round-trip exactly (7 significant digits)
  const lights = [
    { type: 'directional', position: [0.6, 0.4, -0.7], diffuse: [0, 1, 0], specular: [1, 0, 0] },
    { type: 'point', position: [-1.5, 2.25, 8], diffuse: [0.1234567, 0.5, 0.75], specular: [0.9, 0.8, 0.7] },
    { type: 'directional', position: [0, -1, 0.2], diffuse: [0.2, 0.18, 0.15], specular: [0.2, 0.18, 0.15] },
  ];
  const hash = encodeHash({ lights });
  assert.equal(hash, 'lights=d,0.6,0.4,-0.7,0,1,0,1,0,0;p,-1.5,2.25,8,0.1234567,0.5,0.75,0.9,0.8,0.7;d,0,-1,0.2,0.2,0.18,0.15');
  assert.deepEqual(decodeHash(hash).state.lights, lights);
  // neither 6 nor 9 numbers after the type: refused
  for (const bad of ['lights=d,0,1,1,1,0,0,1,0', 'lights=d,0,1,1,1,0,0,1,0,0,1', 'lights=d,0,1,1,1,0,0,x,0,0']) {
    assert.deepEqual(decodeHash(bad), { state: {}, ignored: ['lights'] }, bad);
  }
});

test('malformed hash parameters are left out and named', () => {
  const { state, ignored } = decodeHash('#mode=bogus&split=nope&up=x&cam=1,2,3&lights=q,1,2,3,4,5,6&shin=-1&amb=7&kd=1,2', { modes: MODES, baselines: BASELINES });
  assert.deepEqual(state, {});
  assert.deepEqual(ignored, ['mode', 'split', 'up', 'cam', 'lights', 'shin', 'amb', 'kd/ks']);
  // a camera sitting on its target is no view
  assert.deepEqual(decodeHash('cam=1,1,1,1,1,1').ignored, ['cam']);
  assert.deepEqual(decodeHash('').state, {});
});

test('the DP budget in the hash: a positive integer, absent for no budget', () => {
  assert.equal(encodeHash({ budget: 250000 }), 'budget=250000');
  assert.equal(encodeHash({ budget: Infinity }), '');
  assert.equal(encodeHash({ budget: undefined }), '');
  assert.deepEqual(decodeHash('#budget=250000').state, { budget: 250000 });
  for (const bad of ['budget=0', 'budget=-5', 'budget=1.5', 'budget=many']) assert.deepEqual(decodeHash(bad), { state: {}, ignored: ['budget'] }, bad);
});

test('scene ids from ?scene=', () => {
  const id = 'a'.repeat(64);
  assert.equal(sceneIdFrom(`?scene=${id}`), id);
  assert.equal(sceneIdFrom('?other=1'), null);
  assert.equal(sceneIdFrom('?scene=../../etc/passwd'), '');
  assert.equal(sceneUrl(id), `/scenes/${id}.dp`);
});

test('streamDP hands on the header and every chunk, in order, from any slicing', async () => {
  const file = await buildDP(path.join(models, 'spot.obj'), { ...coreOptions(), simplify: false });
  const header = dpHeader(file);
  for (const slice of [1 << 20, 4096, 777]) {
    const seen = { header: 0, dps: 0, calls: 0 };
    const out = await streamDP(memoryReader(new Uint8Array(file), slice), {
      onHeader: (h) => { seen.header++; assert.equal(h.dpCount, header.dpCount); },
      onChunks: (chunks, p) => {
        assert.equal(seen.header, 1);
        for (const c of chunks) { assert.equal(c.first, seen.dps); seen.dps += c.count; }
        assert.equal(p.dps, seen.dps);
        seen.calls++;
      },
    });
    assert.equal(seen.dps, header.dpCount);
    assert.ok(seen.calls >= Math.min(header.chunkCount, Math.floor(file.length / slice)), `${seen.calls} deliveries at slice ${slice}`);
    assert.ok(Buffer.from(out.bytes).equals(file));
  }
  // a truncated or corrupted file is refused with the decoder's message
  await assert.rejects(streamDP(memoryReader(new Uint8Array(file.subarray(0, file.length - 5)))), /overruns the end of the file|truncated/);
  const bad = Buffer.from(file);
  bad[200] ^= 1;
  await assert.rejects(streamDP(memoryReader(new Uint8Array(bad))), /checksum mismatch/);
  // cancelled: stops
  await assert.rejects(streamDP(memoryReader(new Uint8Array(file), 4096), { isCancelled: () => true }), /cancelled/);
});

test('triangle arrays split at every corner build in the core like their OBJ', async () => {
  // an octahedron with every triangle's corners duplicated, as glTF seams would leave it
  const v = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]];
  const faces = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
  const position = new Float32Array(faces.flat().flatMap((i) => v[i]));
  const index = new Uint32Array(faces.flat().map((_, k) => k));
  const fromArrays = await callCore('build', { position, index }, 'octa.glb', { ...coreOptions(), reference: true }, undefined);
  const report = JSON.parse(fromArrays.report);
  assert.equal(report.mesh.vertices, 6, 'welded');
  assert.match(report.mesh.notes.join('\n'), /welded 24 vertices at 6 positions/);
  assert.deepEqual([fromArrays.reference.position.length, fromArrays.reference.index.length], [18, 24]);
  const obj = v.map((p) => `v ${p.join(' ')}`).join('\n') + '\n' + faces.map((f) => `f ${f.map((i) => i + 1).join(' ')}`).join('\n') + '\n';
  const fromObj = dpHeader((await callCore('build', Buffer.from(obj), 'octa.obj', coreOptions(), undefined)).file);
  assert.equal(dpHeader(fromArrays.file).sampleCount, 6);
  assert.equal(dpHeader(fromArrays.file).dpCount, fromObj.dpCount);
  // a Uint16Array index is taken as it is; a bad index or a plain array is refused by name
  const small = dpHeader((await callCore('build', { position, index: Uint16Array.from(index) }, 'octa.glb', coreOptions(), undefined)).file);
  assert.equal(small.dpCount, fromObj.dpCount);
  const bad = index.slice();
  bad[7] = 99;
  await assert.rejects(callCore('build', { position, index: bad }, 'octa.glb', coreOptions(), undefined), /^Error: octa\.glb: triangle 2 names vertex 99 of 24$/);
  await assert.rejects(callCore('build', { position: [...position], index }, 'octa.glb', coreOptions(), undefined), /octa\.glb: position must be a typed array/);
});

test('which files open how', () => {
  assert.equal(kindOf('a.DP'), 'dp');
  for (const n of ['a.obj', 'b.PLY', 'c.off', 'd.stl', 'e.bpt']) assert.equal(kindOf(n), 'core');
  assert.equal(kindOf('f.glb'), 'gltf');
  assert.equal(kindOf('g.drc'), 'drc');
  assert.equal(kindOf('h.txt'), null);
  const files = [{ name: 'scene.bin' }, { name: 'scene.gltf' }];
  assert.equal(pickMain(files).name, 'scene.gltf');
});
