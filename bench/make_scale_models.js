#!/usr/bin/env node
// Irregular meshes of closed surfaces for the scale benchmark (bench/scale.js), written as
// binary little-endian PLY. Never commit the outputs: a 1M-vertex model is 38 MB.
//   node bench/make_scale_models.js <torus|bumpy-sphere> <vertices> <out.ply> [--seed S]
// torus: (ρ − 1)² + z² = 0.4², ρ = sqrt(x² + y²); a periodic grid with cells about square on
//   the outer equator, every vertex moved by up to 0.3 of a cell in parameter space and each
//   quad split along a random diagonal (valences 4..8, like a scan), every vertex on the
//   surface. Principal curvatures −1/0.4 (across the tube) and −cos φ/(1 + 0.4·cos φ).
// bumpy-sphere: a cube's faces pushed onto the unit sphere (jittered the same way, random
//   diagonals), then displaced radially by 1 + Σ_k A_k · sin(f_k·x + …)·sin(f_k·y + …)·sin(f_k·z + …)
//   at frequencies 3, 12 and 48 with amplitudes 0.06, 0.015 and 0.003: detail at three scales.
import { writeFileSync } from 'node:fs';
import { parseArgs } from 'node:util';

// mulberry32: a small seeded generator, so a size always gives the same mesh.
function random(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

// A uniform offset in the disc of radius 0.3 (analytic_meshes.h's jitter).
function jitter(rand) {
  for (;;) {
    const x = 2 * rand() - 1, y = 2 * rand() - 1;
    if (x * x + y * y <= 1) return [0.3 * x, 0.3 * y];
  }
}

function torus(target, rand) {
  const R = 1, r = 0.4;
  const nt = Math.max(3, Math.round(Math.sqrt((target * r) / R)));
  const ns = Math.max(3, Math.round(target / nt));
  const points = new Float32Array(ns * nt * 3);
  for (let j = 0; j < nt; j++) {
    for (let i = 0; i < ns; i++) {
      const [ds, dt] = jitter(rand);
      const th = (2 * Math.PI * (i + ds)) / ns, ph = (2 * Math.PI * (j + dt)) / nt;
      const k = 3 * (j * ns + i);
      points[k] = (R + r * Math.cos(ph)) * Math.cos(th);
      points[k + 1] = (R + r * Math.cos(ph)) * Math.sin(th);
      points[k + 2] = r * Math.sin(ph);
    }
  }
  const faces = new Int32Array(ns * nt * 6);
  let f = 0;
  const id = (i, j) => (j % nt) * ns + (i % ns);
  for (let j = 0; j < nt; j++) {
    for (let i = 0; i < ns; i++) {
      // a-b-c-d counter-clockwise seen from outside (θ, then φ, is outward for this torus).
      const a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const tris = rand() < 0.5 ? [a, b, c, a, c, d] : [a, b, d, b, c, d];
      faces.set(tris, f);
      f += 6;
    }
  }
  return { points, faces };
}

function bumpySphere(target, rand) {
  const n = Math.max(2, Math.round(Math.sqrt((target - 2) / 6)));
  const side = n + 1;
  const index = new Int32Array(side * side * side).fill(-1);
  const points = new Float32Array((6 * n * n + 2) * 3);
  let count = 0;
  const waves = [
    { f: 3, a: 0.06, phase: [0.3, 1.1, 2.0] },
    { f: 12, a: 0.015, phase: [1.7, 0.4, 2.9] },
    { f: 48, a: 0.003, phase: [2.2, 0.9, 0.1] },
  ];
  const vertex = (i, j, k) => {
    const slot = (k * side + j) * side + i;
    if (index[slot] >= 0) return index[slot];
    const c = [i, j, k];
    // Jitter the lattice coordinates off the cube's edges (along an edge, only along it).
    const [d0, d1] = jitter(rand);
    const d = [d0, d1];
    let used = 0;
    for (let a = 0; a < 3; a++) if (c[a] !== 0 && c[a] !== n) c[a] += d[used++];
    const t = c.map((v) => Math.tan((Math.PI / 4) * ((2 * v) / n - 1)));
    const len = Math.hypot(t[0], t[1], t[2]);
    const [x, y, z] = t.map((v) => v / len);
    let radius = 1;
    for (const w of waves) {
      radius += w.a * Math.sin(w.f * x + w.phase[0]) * Math.sin(w.f * y + w.phase[1]) * Math.sin(w.f * z + w.phase[2]);
    }
    points.set([radius * x, radius * y, radius * z], 3 * count);
    index[slot] = count;
    return count++;
  };
  const faces = new Int32Array(6 * n * n * 6);
  let f = 0;
  for (let axis = 0; axis < 3; axis++) {
    for (const s of [0, n]) {
      for (let q = 0; q < n; q++) {
        for (let p = 0; p < n; p++) {
          const at = (a, b) => {
            const ijk = [0, 0, 0];
            ijk[axis] = s;
            ijk[(axis + 1) % 3] = a;
            ijk[(axis + 2) % 3] = b;
            return vertex(ijk[0], ijk[1], ijk[2]);
          };
          let a = at(p, q), b = at(p + 1, q), c = at(p + 1, q + 1), d = at(p, q + 1);
          // Counter-clockwise from outside: the face at s = 0 is seen from its back.
          if (s === 0) [b, d] = [d, b];
          const tris = rand() < 0.5 ? [a, b, c, a, c, d] : [a, b, d, b, c, d];
          faces.set(tris, f);
          f += 6;
        }
      }
    }
  }
  return { points: points.subarray(0, 3 * count), faces };
}

export function binaryPly({ points, faces }) {
  const vertices = points.length / 3, triangles = faces.length / 3;
  const header = Buffer.from(
    `ply\nformat binary_little_endian 1.0\nelement vertex ${vertices}\nproperty float x\nproperty float y\nproperty float z\n` +
      `element face ${triangles}\nproperty list uchar int vertex_indices\nend_header\n`,
  );
  const body = Buffer.alloc(vertices * 12 + triangles * 13);
  Buffer.from(points.buffer, points.byteOffset, points.byteLength).copy(body, 0);
  let at = vertices * 12;
  for (let t = 0; t < triangles; t++) {
    body.writeUInt8(3, at);
    body.writeInt32LE(faces[3 * t], at + 1);
    body.writeInt32LE(faces[3 * t + 1], at + 5);
    body.writeInt32LE(faces[3 * t + 2], at + 9);
    at += 13;
  }
  return Buffer.concat([header, body]);
}

export const shapes = { torus, 'bumpy-sphere': bumpySphere };

export function makeModel(shape, vertices, seed = 1) {
  if (!shapes[shape]) throw new Error(`unknown shape '${shape}' (torus or bumpy-sphere)`);
  return binaryPly(shapes[shape](vertices, random(seed)));
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const { values, positionals } = parseArgs({ allowPositionals: true, options: { seed: { type: 'string', default: '1' } } });
  if (positionals.length !== 3 || !(Number(positionals[1]) >= 8)) {
    process.stderr.write('usage: node bench/make_scale_models.js <torus|bumpy-sphere> <vertices> <out.ply> [--seed S]\n');
    process.exit(2);
  }
  writeFileSync(positionals[2], makeModel(positionals[0], Number(positionals[1]), Number(values.seed)));
}
