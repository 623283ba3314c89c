// The first view (web/app/up_axis.js): a mesh format that says nothing about up opens with
// the axis its flat base faces along — a short closed cylinder standing on z opens Z-up,
// the same standing on y opens Y-up, a sphere (no base) keeps y; glTF is Y-up whatever the
// shape; a link's up= wins, and the choice goes into the share link. And a truncated GLB
// is reported in words.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Document, NodeIO } from '@gltf-transform/core';
import { appFixture, openPage, waitLoaded, openFile, buildDP } from './app_helpers.js';

const app = appFixture();

/**
 * A closed cylinder (radius 1, height 1) standing on `up`, caps tessellated in rings so
 * their flat interior is sampled: { position: [x,y,z,…], index: […] }, outward winding.
 */
function cylinder(up, n = 48, rows = 6, rings = 6) {
  const position = [], index = [];
  // z-up coordinates → the up axis asked for (a rotation: winding stays outward)
  const put = (x, y, z) => (position.push(...(up === 'z' ? [x, y, z] : [x, z, -y])), position.length / 3 - 1);
  const ring = (r, h) => Array.from({ length: n }, (_, i) => put(r * Math.cos((2 * Math.PI * i) / n), r * Math.sin((2 * Math.PI * i) / n), h));
  const side = Array.from({ length: rows + 1 }, (_, j) => ring(1, j / rows));
  for (let j = 0; j < rows; j++) {
    for (let i = 0; i < n; i++) {
      const a = side[j][i], b = side[j][(i + 1) % n], c = side[j + 1][(i + 1) % n], d = side[j + 1][i];
      index.push(a, b, c, a, c, d);
    }
  }
  for (const [h, outward] of [[0, -1], [1, 1]]) {
    const centre = put(0, 0, h);
    const rs = Array.from({ length: rings }, (_, k) => ring((k + 1) / rings, h));
    for (let i = 0; i < n; i++) {
      const i1 = (i + 1) % n;
      index.push(...(outward > 0 ? [centre, rs[0][i], rs[0][i1]] : [centre, rs[0][i1], rs[0][i]]));
      for (let k = 0; k + 1 < rings; k++) {
        const a = rs[k][i], b = rs[k][i1], c = rs[k + 1][i1], d = rs[k + 1][i];
        index.push(...(outward > 0 ? [a, d, c, a, c, b] : [a, b, c, a, c, d]));
      }
    }
  }
  return { position, index };
}

/** A UV sphere of radius 1 (no flat part anywhere). */
function sphere(n = 48, m = 24) {
  const position = [], index = [];
  for (let j = 0; j <= m; j++) {
    for (let i = 0; i < n; i++) {
      const t = (Math.PI * j) / m, p = (2 * Math.PI * i) / n;
      position.push(Math.sin(t) * Math.cos(p), Math.sin(t) * Math.sin(p), Math.cos(t));
    }
  }
  for (let j = 0; j < m; j++) {
    for (let i = 0; i < n; i++) {
      const a = j * n + i, b = j * n + ((i + 1) % n), c = (j + 1) * n + ((i + 1) % n), d = (j + 1) * n + i;
      if (j > 0) index.push(a, d, b);
      if (j < m - 1) index.push(b, d, c);
    }
  }
  return { position, index };
}

function obj({ position, index }) {
  const lines = [];
  for (let i = 0; i < position.length; i += 3) lines.push(`v ${position[i].toFixed(6)} ${position[i + 1].toFixed(6)} ${position[i + 2].toFixed(6)}`);
  for (let i = 0; i < index.length; i += 3) lines.push(`f ${index[i] + 1} ${index[i + 1] + 1} ${index[i + 2] + 1}`);
  return Buffer.from(lines.join('\n') + '\n');
}

async function glb({ position, index }) {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const prim = doc.createPrimitive()
    .setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(new Float32Array(position)).setBuffer(buffer))
    .setIndices(doc.createAccessor().setType('SCALAR').setArray(new Uint32Array(index)).setBuffer(buffer));
  doc.createScene().addChild(doc.createNode().setMesh(doc.createMesh().addPrimitive(prim)));
  return Buffer.from(await new NodeIO().writeBinary(doc));
}

const state = (page) => page.evaluate(() => ({ up: window.diffpoints.viewState().up, choice: window.diffpoints.stats.upChoice, error: window.diffpoints.stats.error }));

test('a mesh opens with its flat base down; glTF is Y-up; a sphere keeps y', async () => {
  const { page, errors } = await openPage(app.browser, app.srv.base);
  await waitLoaded(page);
  let loads = 1;
  const open = async (name, bytes) => {
    await openFile(page, name, bytes);
    await waitLoaded(page, ++loads);
    return state(page);
  };
  assert.deepEqual(await open('standing-on-z.obj', obj(cylinder('z'))), { up: 'z', choice: 'shape', error: null });
  const cam = await page.evaluate(() => window.diffpoints.viewer.camera.up.toArray());
  assert.deepEqual(cam, [0, 0, 1]);
  assert.deepEqual(await open('standing-on-y.obj', obj(cylinder('y'))), { up: 'y', choice: 'shape', error: null });
  assert.deepEqual(await open('standing-on-z.glb', await glb(cylinder('z'))), { up: 'y', choice: 'file', error: null });
  assert.deepEqual(await open('sphere.obj', obj(sphere())), { up: 'y', choice: 'default', error: null });
  assert.deepEqual(errors, []);
  await page.close();
});

test('a link\'s up= wins over the shape; the shape\'s choice goes into the share link', async () => {
  const dp = await buildDP(obj(cylinder('z')), undefined, 'standing-on-z.obj');
  let { page } = await openPage(app.browser, `${app.srv.base}#up=y`, { defaultScene: dp });
  await waitLoaded(page);
  assert.deepEqual(await state(page), { up: 'y', choice: 'link', error: null });
  await page.close();
  ({ page } = await openPage(app.browser, app.srv.base, { defaultScene: dp }));
  await waitLoaded(page);
  assert.deepEqual(await state(page), { up: 'z', choice: 'shape', error: null });
  await page.click('#share');
  await page.waitForSelector('#share-box:not([hidden])', { timeout: 30000 });
  assert.match(await page.inputValue('#share-url'), /#.*\bup=z\b/);
  await page.close();
});

test('a truncated GLB says what is wrong in words', async () => {
  const { page } = await openPage(app.browser, app.srv.base);
  await waitLoaded(page);
  const whole = await glb(cylinder('y'));
  await openFile(page, 'cut.glb', whole.subarray(0, whole.length >> 1));
  await page.waitForFunction(() => window.diffpoints.stats.error, null, { timeout: 60000 });
  const message = await page.textContent('#message');
  assert.equal(message, `cut.glb: not a readable glTF file (the GLB is truncated: its header says ${whole.length.toLocaleString('en-US')} bytes, the file has ${(whole.length >> 1).toLocaleString('en-US')})`);
  await page.close();
});
