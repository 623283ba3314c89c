// Analytic test scenes: DPs of a sphere and a torus with exact frames and curvatures
// (SPEC §1; sign convention k = <d²S/ds², n>, so an outward sphere has ku = kv = -1/R),
// and finely tessellated reference meshes of the same surfaces with exact normals.
import { rectangleFromCurvature } from '../../format/dp_rectangle.js';

export const DEFAULT_DIFFUSE = [204, 140, 90];
export const DEFAULT_SPECULAR = [160, 160, 160];

function alloc(count) {
  return {
    count,
    position: new Float32Array(3 * count), u: new Float32Array(3 * count), v: new Float32Array(3 * count),
    n: new Float32Array(3 * count), ku: new Float32Array(count), kv: new Float32Array(count),
    a: new Float32Array(count), b: new Float32Array(count), sized: new Uint8Array(count),
    diffuse: new Uint8Array(3 * count), specular: new Uint8Array(3 * count),
    src: Uint32Array.from({ length: count }, (_, i) => i),
  };
}

function cross(a, b) {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}
function norm(a) {
  const l = Math.hypot(a[0], a[1], a[2]);
  return [a[0] / l, a[1] / l, a[2] / l];
}

/** SPEC §4 umbilic rule: u = the projection onto the tangent plane of the axis projecting longest. */
export function umbilicFrame(n) {
  let best = null, bestLen = -1;
  for (let ax = 0; ax < 3; ax++) {
    const e = [0, 0, 0];
    e[ax] = 1;
    const d = n[ax];
    const p = [e[0] - d * n[0], e[1] - d * n[1], e[2] - d * n[2]];
    const l = Math.hypot(p[0], p[1], p[2]);
    if (l > bestLen + 1e-12) { bestLen = l; best = p; }
  }
  const u = norm(best);
  const v = cross(n, u); // u × v = u × (n × u) = n
  return [u, v];
}

function setDP(d, k, x, u, v, n, ku, kv, eps, delta, diffuse, specular) {
  d.position.set(x, 3 * k);
  d.u.set(u, 3 * k);
  d.v.set(v, 3 * k);
  d.n.set(n, 3 * k);
  d.ku[k] = ku;
  d.kv[k] = kv;
  const [a, b] = rectangleFromCurvature(Math.fround(ku), Math.fround(kv), Math.fround(eps), Math.fround(delta));
  d.a[k] = a;
  d.b[k] = b;
  d.diffuse.set(diffuse, 3 * k);
  d.specular.set(specular, 3 * k);
}

/**
 * Sphere of radius R at the origin, `count` DPs on a Fibonacci lattice.
 * Returns { dps, meta: { eps, delta, bboxMin, bboxMax, source } }.
 */
export function sphereDPs({ count = 1000, radius = 1, eps = 0.02, delta, diffuse = DEFAULT_DIFFUSE, specular = DEFAULT_SPECULAR } = {}) {
  delta ??= 0.25 * radius; // a fraction of the bbox diagonal (2√3 R)
  const d = alloc(count);
  const ga = Math.PI * (3 - Math.sqrt(5));
  for (let k = 0; k < count; k++) {
    const y = 1 - (2 * (k + 0.5)) / count;
    const r = Math.sqrt(1 - y * y);
    const phi = k * ga;
    const n = [r * Math.cos(phi), y, r * Math.sin(phi)];
    const [u, v] = umbilicFrame(n);
    setDP(d, k, [radius * n[0], radius * n[1], radius * n[2]], u, v, n, -1 / radius, -1 / radius, eps, delta, diffuse, specular);
  }
  return { dps: d, meta: { eps, delta, source: 'mesh', bboxMin: [-radius, -radius, -radius], bboxMax: [radius, radius, radius] } };
}

/**
 * Torus around the y axis: major radius R, tube radius r, a grid of nu (around the tube)
 * × nv (around the axis) DPs, alternate rings shifted by half a step. u along the tube
 * circle (|ku| = 1/r is the larger), v around the axis, n outward; kv = -cosθ/(R + r cosθ),
 * so rho < 0 on the inner (saddle) side.
 */
export function torusDPs({ nu = 32, nv = 64, R = 1, r = 0.4, eps = 0.02, delta, diffuse = DEFAULT_DIFFUSE, specular = DEFAULT_SPECULAR } = {}) {
  delta ??= 0.1 * 2 * (R + r); // 0.1 × the bbox diagonal's order
  const d = alloc(nu * nv);
  let k = 0;
  for (let j = 0; j < nv; j++) {
    const phi = (2 * Math.PI * (j + 0.5)) / nv;
    for (let i = 0; i < nu; i++) {
      const th = (2 * Math.PI * (i + 0.5 * (j & 1))) / nu;
      const { x, n, eth, ephi, kth, kphi } = torusPoint(th, phi, R, r);
      // u = e_theta, v = e_phi: u × v = n (outward)
      setDP(d, k++, x, eth, ephi, n, kth, kphi, eps, delta, diffuse, specular);
    }
  }
  const ext = R + r;
  return { dps: d, meta: { eps, delta, source: 'mesh', bboxMin: [-ext, -r, -ext], bboxMax: [ext, r, ext] } };
}

// Torus around the y axis: X(θ, φ) = ((R + r cosθ) cosφ, r sinθ, (R + r cosθ) sinφ).
function torusPoint(th, phi, R, r) {
  const ct = Math.cos(th), st = Math.sin(th), cp = Math.cos(phi), sp = Math.sin(phi);
  const rr = R + r * ct;
  const x = [rr * cp, r * st, rr * sp];
  const n = [ct * cp, st, ct * sp];
  const eth = [-st * cp, ct, -st * sp];
  const ephi = [-sp, 0, cp];
  return { x, n, eth, ephi, kth: -1 / r, kphi: -ct / rr };
}

/** A UV-sphere triangle mesh with exact per-vertex normals. */
export function sphereMesh({ radius = 1, seg = 256, rings = 128 } = {}) {
  const pos = [], nor = [], idx = [];
  for (let j = 0; j <= rings; j++) {
    const th = (Math.PI * j) / rings;
    for (let i = 0; i <= seg; i++) {
      const ph = (2 * Math.PI * i) / seg;
      const n = [Math.sin(th) * Math.cos(ph), Math.cos(th), Math.sin(th) * Math.sin(ph)];
      pos.push(radius * n[0], radius * n[1], radius * n[2]);
      nor.push(...n);
    }
  }
  const W = seg + 1;
  for (let j = 0; j < rings; j++) {
    for (let i = 0; i < seg; i++) {
      const a = j * W + i, b = a + 1, c = a + W, e = c + 1;
      idx.push(a, b, c, b, e, c);
    }
  }
  return { position: new Float32Array(pos), normal: new Float32Array(nor), index: new Uint32Array(idx) };
}

/** The torus of torusDPs as a triangle mesh with exact normals. */
export function torusMesh({ R = 1, r = 0.4, nu = 128, nv = 256 } = {}) {
  const pos = [], nor = [], idx = [];
  for (let j = 0; j <= nv; j++) {
    const phi = (2 * Math.PI * j) / nv;
    for (let i = 0; i <= nu; i++) {
      const th = (2 * Math.PI * i) / nu;
      const p = torusPoint(th, phi, R, r);
      pos.push(...p.x);
      nor.push(...p.n);
    }
  }
  const W = nu + 1;
  for (let j = 0; j < nv; j++) {
    for (let i = 0; i < nu; i++) {
      const a = j * W + i, b = a + 1, c = a + W, e = c + 1;
      // counter-clockwise seen from outside (n = e_theta × e_phi)
      idx.push(a, b, c, b, e, c);
    }
  }
  return { position: new Float32Array(pos), normal: new Float32Array(nor), index: new Uint32Array(idx) };
}

/**
 * Parses a scene name: 'sphere', 'sphere:2000', 'torus', 'torus:32x64' with optional
 * ',eps=0.05' (e.g. 'sphere:500,eps=0.05'). Returns { dps, meta, mesh } or null.
 */
export function analyticScene(spec) {
  const m = /^(sphere|torus)(?::([0-9x]+))?((?:,[a-z]+=[0-9.eE+-]+)*)$/.exec(spec);
  if (!m) return null;
  const opts = {};
  for (const kv of (m[3] || '').split(',').filter(Boolean)) {
    const [key, val] = kv.split('=');
    opts[key] = Number(val);
  }
  if (m[1] === 'sphere') {
    const count = m[2] ? Number(m[2]) : 1000;
    const { dps, meta } = sphereDPs({ count, ...opts });
    return { dps, meta, mesh: () => sphereMesh({ radius: opts.radius ?? 1 }) };
  }
  const [nu, nv] = m[2] ? m[2].split('x').map(Number) : [32, 64];
  const { dps, meta } = torusDPs({ nu, nv: nv ?? 2 * nu, ...opts });
  return { dps, meta, mesh: () => torusMesh({ R: opts.R ?? 1, r: opts.r ?? 0.4 }) };
}
