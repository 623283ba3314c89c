// The core reads a file a slice at a time (wasm/src/byte_source.h): the CLI hands it a file
// descriptor and the app's worker a File, so a big scan is never in memory whole. A binary
// PLY bigger than the reader's 4 MB window builds into the same bytes from slices as from
// the whole file, no slice is bigger than the window, and a file that shrinks while it is
// read is refused with a clear message.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { callCore, loadCore } from '../cli/core_node.js';

// An 80 × 80 grid on a bumpy sheet, binary little-endian; every vertex carries a list of 250
// unused floats, so the file is 6.5 MB while the mesh stays small.
function bulkyPly(n = 80, junk = 250) {
  const header = `ply\nformat binary_little_endian 1.0\nelement vertex ${n * n}\nproperty float x\nproperty float y\n` +
    `property list uchar float junk\nproperty float z\nelement face ${2 * (n - 1) * (n - 1)}\n` +
    'property list uchar int vertex_indices\nend_header\n';
  const vertex = 12 + 1 + 4 * junk, face = 1 + 12;
  const body = Buffer.alloc(n * n * vertex + 2 * (n - 1) * (n - 1) * face);
  let o = 0;
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      body.writeFloatLE(i / n, o); body.writeFloatLE(j / n, o + 4);
      body.writeUInt8(junk, o + 8);
      for (let k = 0; k < junk; k++) body.writeFloatLE(k, o + 9 + 4 * k);
      body.writeFloatLE(0.05 * Math.sin(6 * i / n) * Math.cos(5 * j / n), o + 9 + 4 * junk);
      o += vertex;
    }
  }
  for (let j = 0; j + 1 < n; j++) {
    for (let i = 0; i + 1 < n; i++) {
      const a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      for (const t of [[a, b, d], [a, d, c]]) {
        body.writeUInt8(3, o);
        t.forEach((v, k) => body.writeInt32LE(v, o + 1 + 4 * k));
        o += face;
      }
    }
  }
  return Buffer.concat([Buffer.from(header, 'latin1'), body]);
}

function sourceOf(bytes, { shrinkAt = Infinity } = {}) {
  const reads = [];
  return {
    reads,
    size: bytes.length,
    read(offset, length) {
      reads.push(length);
      return bytes.subarray(offset, Math.min(offset + length, shrinkAt));
    },
  };
}

const OPTIONS = { levels: 1, simplify: true };

test('a binary PLY over the window builds the same from slices as from its bytes', async () => {
  const bytes = bulkyPly();
  assert.ok(bytes.length > 5 << 20, `${bytes.length} bytes`);
  const whole = await callCore('build', bytes, 'bulky.ply', OPTIONS, undefined);
  const src = sourceOf(bytes);
  const sliced = await callCore('build', src, 'bulky.ply', OPTIONS, undefined);
  assert.ok(src.reads.length >= 3, `${src.reads.length} reads`);
  assert.ok(Math.max(...src.reads) <= 4 << 20, `largest read ${Math.max(...src.reads)}`);
  assert.equal(src.reads.reduce((a, b) => a + b, 0), bytes.length, 'every byte read once');
  assert.equal(JSON.parse(sliced.report).samples, 80 * 80);
  assert.ok(Buffer.from(sliced.file).equals(Buffer.from(whole.file)), 'the same .dp');
});

test('formats read at once take the source whole; a file that shrinks is refused', async () => {
  const obj = Buffer.from('v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0.2\nf 1 2 3\nf 2 4 3\n');
  const r = await callCore('build', sourceOf(obj), 'quad.obj', { ...OPTIONS, simplify: false }, undefined);
  assert.equal(JSON.parse(r.report).samples, 4);
  const bytes = bulkyPly();
  await assert.rejects(callCore('build', sourceOf(bytes, { shrinkAt: 6 << 20 }), 'bulky.ply', OPTIONS, undefined),
    /bulky\.ply: could not read bytes .* \(did it change while it was read\?\)/);
  const core = await loadCore();
  assert.equal(core.version().length > 0, true, 'the core is still usable');
});
