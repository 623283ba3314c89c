#!/usr/bin/env node
// Writes the small seed files bench/fuzz_readers.sh mutates, one folder a reader, made from
// the committed models (tests/fixtures/models: a corner of suzanne, a run of Igea's strip,
// two teapot patches) or generated (free-form surfaces, glTF):
//   node bench/fuzz_seeds.js <out-dir>
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { nurbsSphereObj } from '../tests/nurbs_fixtures.js';

const MODELS = new URL('../tests/fixtures/models/', import.meta.url);
const out = process.argv[2];
if (!out) {
  console.error('usage: node bench/fuzz_seeds.js <out-dir>');
  process.exit(2);
}

// The first `faces` triangles of an OBJ, with the vertices they use, renumbered from 0.
function objCorner(text, faces) {
  const v = [], f = [];
  for (const line of text.split('\n')) {
    const t = line.trim().split(/\s+/);
    if (t[0] === 'v') v.push(t.slice(1, 4).map(Number));
    else if (t[0] === 'f' && f.length < faces) f.push(t.slice(1, 4).map((c) => parseInt(c, 10) - 1));
  }
  const map = new Map(), points = [];
  const index = f.map((tri) => tri.map((i) => {
    if (!map.has(i)) { map.set(i, points.length); points.push(v[i]); }
    return map.get(i);
  }));
  return { points, index };
}

// The first `n` indices of a binary PLY's tristrip (Igea's), with the vertices they use.
function plyStripRun(bytes, n) {
  const headerEnd = bytes.indexOf('end_header\n') + 'end_header\n'.length;
  const header = bytes.subarray(0, headerEnd).toString('latin1');
  const nv = Number(/element vertex (\d+)/.exec(header)[1]);
  const dv = new DataView(bytes.buffer, bytes.byteOffset + headerEnd);
  const stripAt = 12 * nv + 4; // after the vertices and the strip's length
  const map = new Map(), points = [], strip = [];
  for (let k = 0; k < n; k++) {
    const i = dv.getInt32(stripAt + 4 * k, true);
    if (i < 0) { strip.push(-1); continue; }
    if (!map.has(i)) { map.set(i, points.length); points.push([0, 1, 2].map((c) => dv.getFloat32(12 * i + 4 * c, true))); }
    strip.push(map.get(i));
  }
  return { points, strip };
}

const f32 = (points) => Float32Array.from(points.flat());

function plyBinary({ points, index, strip }, littleEndian) {
  const faces = strip ? 'element tristrips 1\nproperty list int int vertex_indices\n'
    : `element face ${index.length}\nproperty list uchar int vertex_indices\n`;
  const head = Buffer.from(`ply\nformat binary_${littleEndian ? 'little' : 'big'}_endian 1.0\ncomment fuzz seed\n` +
    `element vertex ${points.length}\nproperty float x\nproperty float y\nproperty float z\n${faces}end_header\n`);
  const body = strip ? 12 * points.length + 4 + 4 * strip.length : 12 * points.length + 13 * index.length;
  const b = Buffer.alloc(head.length + body);
  head.copy(b);
  const dv = new DataView(b.buffer, b.byteOffset + head.length);
  let o = 0;
  for (const x of points.flat()) { dv.setFloat32(o, x, littleEndian); o += 4; }
  if (strip) {
    dv.setInt32(o, strip.length, littleEndian); o += 4;
    for (const i of strip) { dv.setInt32(o, i, littleEndian); o += 4; }
  } else {
    for (const tri of index) {
      dv.setUint8(o++, 3);
      for (const i of tri) { dv.setInt32(o, i, littleEndian); o += 4; }
    }
  }
  return b;
}

function stlBinary({ points, index }) {
  const b = Buffer.alloc(84 + 50 * index.length);
  b.write('fuzz seed', 0);
  b.writeUInt32LE(index.length, 80);
  index.forEach((tri, t) => tri.forEach((i, k) => points[i].forEach((x, c) => b.writeFloatLE(x, 84 + 50 * t + 12 + 12 * k + 4 * c))));
  return b;
}

// A glTF 2.0 asset holding one indexed triangle mesh under a translated node; its buffer
// embedded as a data URI (.gltf), or as the GLB's binary chunk.
function gltf({ points, index }, glb) {
  const pos = f32(points), idx = Uint16Array.from(index.flat());
  const bin = Buffer.alloc(pos.byteLength + Math.ceil(idx.byteLength / 4) * 4);
  Buffer.from(pos.buffer).copy(bin);
  Buffer.from(idx.buffer).copy(bin, pos.byteLength);
  const lo = [0, 1, 2].map((c) => Math.min(...points.map((p) => Math.fround(p[c]))));
  const hi = [0, 1, 2].map((c) => Math.max(...points.map((p) => Math.fround(p[c]))));
  const json = {
    asset: { version: '2.0' }, scene: 0, scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0, translation: [0.5, 0, 0] }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }],
    buffers: [glb ? { byteLength: bin.length } : { byteLength: bin.length, uri: `data:application/octet-stream;base64,${bin.toString('base64')}` }],
    bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: pos.byteLength }, { buffer: 0, byteOffset: pos.byteLength, byteLength: idx.byteLength }],
    accessors: [
      { bufferView: 0, componentType: 5126, count: points.length, type: 'VEC3', min: lo, max: hi },
      { bufferView: 1, componentType: 5123, count: idx.length, type: 'SCALAR' },
    ],
  };
  const text = JSON.stringify(json);
  if (!glb) return Buffer.from(text);
  const jsonChunk = Buffer.from(text.padEnd(Math.ceil(text.length / 4) * 4, ' '));
  const total = 12 + 8 + jsonChunk.length + 8 + bin.length;
  const b = Buffer.alloc(total);
  b.writeUInt32LE(0x46546c67, 0); b.writeUInt32LE(2, 4); b.writeUInt32LE(total, 8);
  b.writeUInt32LE(jsonChunk.length, 12); b.writeUInt32LE(0x4e4f534a, 16); jsonChunk.copy(b, 20);
  const at = 20 + jsonChunk.length;
  b.writeUInt32LE(bin.length, at); b.writeUInt32LE(0x004e4942, at + 4); bin.copy(b, at + 8);
  return b;
}

const mesh = objCorner(readFileSync(new URL('suzanne.obj', MODELS), 'utf8'), 24);
const strip = plyStripRun(readFileSync(new URL('igea.ply', MODELS)), 40);
const { points, index } = mesh;
const xyz = (p) => p.join(' ');
const rgb = (i) => `${(37 * i) % 256} ${(91 * i) % 256} ${(13 * i) % 256}`;
const seeds = {
  obj: {
    'corner.obj': `# suzanne, a corner\n${points.map((p) => `v ${xyz(p)}`).join('\n')}\nvn 0 0 1\n` +
      `${index.map((t, k) => (k % 2 ? `f ${t.map((i) => i + 1).join(' ')}` : `f ${t.map((i) => `${i + 1}//1`).join(' ')}`)).join('\n')}\n`,
    'colored.obj': `${points.map((p, i) => `v ${xyz(p)} ${rgb(i)}`).join('\n')}\n` +
      `${index.map((t) => `f ${t.map((i) => i - points.length).join(' ')}`).join('\n')}\n`,
  },
  off: {
    'corner.off': `OFF\n${points.length} ${index.length} 0\n${points.map(xyz).join('\n')}\n${index.map((t) => `3 ${t.join(' ')}`).join('\n')}\n`,
    'corner-colored.off': `COFF\n# comment\n${points.length} ${index.length} 0\n${points.map((p, i) => `${xyz(p)} ${rgb(i)} 255`).join('\n')}\n` +
      `${index.map((t) => `3 ${t.join(' ')}`).join('\n')}\n`,
  },
  ply: {
    'ascii.ply': `ply\nformat ascii 1.0\nelement vertex ${points.length}\nproperty float x\nproperty float y\nproperty float z\n` +
      `property uchar red\nproperty uchar green\nproperty uchar blue\nelement face ${index.length}\n` +
      `property list uchar int vertex_indices\nend_header\n${points.map((p, i) => `${xyz(p)} ${rgb(i)}`).join('\n')}\n` +
      `${index.map((t) => `3 ${t.join(' ')}`).join('\n')}\n`,
    'binary-le.ply': plyBinary(mesh, true),
    'binary-be.ply': plyBinary(mesh, false),
    'tristrips.ply': plyBinary(strip, true),
    'tristrips-ascii.ply': `ply\nformat ascii 1.0\nelement vertex ${strip.points.length}\nproperty float x\nproperty float y\n` +
      `property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n` +
      `${strip.points.map(xyz).join('\n')}\n${strip.strip.length} ${strip.strip.join(' ')}\n`,
  },
  stl: {
    'ascii.stl': `solid corner\n${index.map((t) => `facet normal 0 0 1\n outer loop\n${t.map((i) => `  vertex ${xyz(points[i])}`).join('\n')}\n endloop\nendfacet`).join('\n')}\nendsolid corner\n`,
    'binary.stl': stlBinary(mesh),
  },
  bpt: {
    'teapot-2.bpt': (() => {
      const lines = readFileSync(new URL('teapot.bpt', MODELS), 'utf8').split('\n');
      return ['2', ...lines.slice(1, 1 + 2 * 17)].join('\n') + '\n'; // two bicubic patches
    })(),
  },
  'obj-freeform': {
    'sphere.obj': nurbsSphereObj(1),
    'bezier.obj': `cstype bezier\ndeg 2 2\n${[0, 1, 2, 3, 4].flatMap((j) => [0, 1, 2].map((i) => `v ${i} ${j} ${(i - 1) * (j - 2) * 0.3}`)).join('\n')}\n` +
      `surf 0 1 0 2 ${Array.from({ length: 15 }, (_, k) => k + 1).join(' ')}\nparm u 0 1\nparm v 0 1 2\nend\n`,
    'bspline.obj': `cstype bspline\ndeg 3 2\n${[0, 1, 2, 3].flatMap((j) => [0, 1, 2, 3, 4].map((i) => `v ${i} ${j} ${Math.sin(i + j)}`)).join('\n')}\n` +
      `curv 0 1 1 2\nparm u 0 0 1 1\nend\nsurf 0.1 1.9 0 1 ${Array.from({ length: 20 }, (_, k) => -(k + 1)).reverse().join(' ')}\n` +
      `parm u 0 0 0 0 1 2 2 2 2\nparm v 0 0 0 0.5 1 1 1\ntrim 0 1 1\nend\n`,
  },
  gltf: { 'corner.gltf': gltf(mesh, false), 'corner.glb': gltf(mesh, true) },
};
for (const [reader, files] of Object.entries(seeds)) {
  mkdirSync(join(out, reader), { recursive: true });
  for (const [name, bytes] of Object.entries(files)) writeFileSync(join(out, reader, name), bytes);
}
