// web/app/glb_check.js: the container of a binary glTF, checked before three.js's loader
// sees it — every way of cutting or damaging one is said in words.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Document, NodeIO } from '@gltf-transform/core';
import { checkGLB, isGLB } from '../web/app/glb_check.js';

async function triangle() {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const prim = doc.createPrimitive().setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0])).setBuffer(buffer));
  doc.createScene().addChild(doc.createNode().setMesh(doc.createMesh().addPrimitive(prim)));
  return Buffer.from(await new NodeIO().writeBinary(doc));
}

test('a whole GLB passes; cut or damaged ones say what is wrong', async () => {
  const glb = await triangle();
  assert.ok(isGLB(glb) && !isGLB(Buffer.from('{"asset":{}}')));
  assert.equal(checkGLB(glb).json.asset.version, '2.0');
  const n = (x) => x.toLocaleString('en-US');
  const withLength = (b, length) => { const c = Buffer.from(b); c.writeUInt32LE(length, 8); return c; };
  const jsonLength = glb.readUInt32LE(12);
  const cases = [
    [glb.subarray(0, 10), /truncated: 10 bytes, shorter than its 12-byte header/],
    [glb.subarray(0, 40), new RegExp(`truncated: its header says ${n(glb.length)} bytes, the file has 40`)],
    [withLength(glb.subarray(0, 40), 40), /truncated: a chunk at byte 12 says/],
    [withLength(glb.subarray(0, 20 + jsonLength), 20 + jsonLength), /truncated: its binary chunk holds 0 bytes, its buffer needs 36/],
    [(() => { const c = Buffer.from(glb); c.writeUInt32LE(1, 4); return c; })(), /GLB version 1: only glTF 2.0/],
    [(() => { const c = Buffer.from(glb); c.write('}', 20); return c; })(), /JSON chunk is not valid JSON/],
  ];
  for (const [bytes, message] of cases) assert.throws(() => checkGLB(bytes), message);
});
