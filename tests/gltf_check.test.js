// glTF inputs that three's GLTFLoader mishandles (found by bench/fuzz_gltf.js, issue 13):
// the app's loadGLTF must refuse each with a reason, promptly, and leave no rejection
// unhandled; before web/app/gltf_check.js these never settled, or allocated count × size
// zeros whatever the file's size.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { gltfBytesProblem } from '../web/app/gltf_check.js';
import { root } from './cli_helpers.js';

// node lacks the browser's ProgressEvent, which three's FileLoader raises.
globalThis.ProgressEvent ??= class extends Event {
  constructor(type, init = {}) { super(type); Object.assign(this, init); }
};
const { loadGLTF } = await import('../web/app/gltf_to_mesh.js');

// One triangle, its buffer a data URI; `edit(json)` changes it first.
function triangle(edit = () => {}) {
  const bin = Buffer.alloc(36 + 8);
  Float32Array.from([0, 0, 0, 1, 0, 0, 0, 1, 0]).forEach((x, i) => bin.writeFloatLE(x, 4 * i));
  [0, 1, 2].forEach((x, i) => bin.writeUInt16LE(x, 36 + 2 * i));
  const json = {
    asset: { version: '2.0' }, scene: 0, scenes: [{ nodes: [0] }], nodes: [{ mesh: 0 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }],
    buffers: [{ byteLength: bin.length, uri: `data:application/octet-stream;base64,${bin.toString('base64')}` }],
    bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: 36 }, { buffer: 0, byteOffset: 36, byteLength: 6 }],
    accessors: [
      { bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] },
      { bufferView: 1, componentType: 5123, count: 3, type: 'SCALAR' },
    ],
  };
  edit(json);
  return new Uint8Array(Buffer.from(JSON.stringify(json)));
}

// Settles within 5 s, or says it did not.
function settle(promise) {
  let timer;
  const late = new Promise((resolve) => { timer = setTimeout(() => resolve({ late: true }), 5000); });
  return Promise.race([promise.then((value) => ({ value }), (error) => ({ error })), late]).finally(() => clearTimeout(timer));
}

test('a valid triangle and the Draco fixture pass the check', async () => {
  assert.equal(gltfBytesProblem(triangle()), null);
  assert.equal(gltfBytesProblem(new Uint8Array(readFileSync(path.join(root, 'tests', 'fixtures', 'spot-draco.glb')))), null);
  const { value } = await settle(loadGLTF(triangle(), 'tri.gltf'));
  assert.equal(value.index.length, 3);
});

const BAD = [
  ['componentType 2147483648', (j) => { j.accessors[0].componentType = 2147483648; }, /accessor 0 has a bad componentType/],
  ['a uri that is a number', (j) => { j.buffers[0].uri = 1; }, /buffer 0's uri is neither a data URI nor a file name/],
  ['a count past the view', (j) => { j.accessors[0].count = 4294967295; }, /accessor 0 runs past its bufferView/],
  ['a count of NaN', (j) => { j.accessors[1].count = null; }, /accessor 1 has a bad componentType, type or count/],
  ['a view past its buffer', (j) => { j.bufferViews[1].byteLength = 1e9; }, /bufferView 1 lies outside its buffer/],
  ['1e9 zeros asked by an accessor without a view', (j) => { delete j.accessors[0].bufferView; j.accessors[0].count = 1e9; },
    /accessor 0 asks for more data than the file could describe/],
  ['a data URI shorter than its buffer', (j) => { j.buffers[0].uri = j.buffers[0].uri.slice(0, -12); }, /buffer 0's data URI holds less than its byteLength/],
  ['a data URI that is not base64', (j) => { j.buffers[0].uri = j.buffers[0].uri.replace(/A/, '\u00e9'); }, /buffer 0's data URI holds less/],
  ['a corrupted data: scheme', (j) => { j.buffers[0].uri = j.buffers[0].uri.replace('data:', 'da\u00e9a:'); }, /buffer 0's uri is neither/],
  ['a primitive naming no accessor', (j) => { j.meshes[0].primitives[0].indices = 7; }, /mesh 0 names an accessor that does not exist/],
];

for (const [what, edit, reason] of BAD) {
  test(`${what}: refused with the reason, promptly, nothing left unhandled`, async () => {
    const unhandled = [];
    const onUnhandled = (e) => unhandled.push(String(e));
    process.on('unhandledRejection', onUnhandled);
    try {
      const r = await settle(loadGLTF(triangle(edit), 'bad.gltf'));
      assert.ok(!r.late, 'loadGLTF never settled');
      assert.ok(r.error, 'accepted');
      assert.match(r.error.message, /^bad\.gltf: not a readable glTF file \(/);
      assert.match(r.error.message, reason);
      await new Promise((resolve) => setTimeout(resolve, 50));
      assert.deepEqual(unhandled, []);
    } finally {
      process.off('unhandledRejection', onUnhandled);
    }
  });
}
