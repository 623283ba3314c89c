// Minimal readers of the reference meshes for mode=reference: Wavefront OBJ (v, f;
// polygons fan-triangulated), PLY (ascii or binary little-endian; faces or tristrips) with
// area-weighted vertex normals, and Bézier patches (.bpt) with exact normals.
function smoothNormals(position, index) {
  const nrm = new Float32Array(position.length);
  for (let t = 0; t < index.length; t += 3) {
    const a = 3 * index[t], b = 3 * index[t + 1], c = 3 * index[t + 2];
    const e1 = [position[b] - position[a], position[b + 1] - position[a + 1], position[b + 2] - position[a + 2]];
    const e2 = [position[c] - position[a], position[c + 1] - position[a + 1], position[c + 2] - position[a + 2]];
    const n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
    for (const v of [a, b, c]) { nrm[v] += n[0]; nrm[v + 1] += n[1]; nrm[v + 2] += n[2]; }
  }
  for (let i = 0; i < nrm.length; i += 3) {
    const l = Math.hypot(nrm[i], nrm[i + 1], nrm[i + 2]) || 1;
    nrm[i] /= l; nrm[i + 1] /= l; nrm[i + 2] /= l;
  }
  return nrm;
}

export function parseOBJ(text) {
  const pos = [], idx = [];
  for (const raw of text.split('\n')) {
    const line = raw.trim();
    if (line.startsWith('v ')) {
      const p = line.split(/\s+/);
      pos.push(Number(p[1]), Number(p[2]), Number(p[3]));
    } else if (line.startsWith('f ')) {
      const nv = pos.length / 3;
      const f = line.split(/\s+/).slice(1).map((t) => {
        const i = parseInt(t.split('/')[0], 10);
        return i < 0 ? nv + i : i - 1;
      });
      for (let k = 1; k + 1 < f.length; k++) idx.push(f[0], f[k], f[k + 1]);
    }
  }
  const position = new Float32Array(pos), index = new Uint32Array(idx);
  return { position, index, normal: smoothNormals(position, index) };
}

const PLY_TYPES = {
  char: ['getInt8', 1], uchar: ['getUint8', 1], int8: ['getInt8', 1], uint8: ['getUint8', 1],
  short: ['getInt16', 2], ushort: ['getUint16', 2], int16: ['getInt16', 2], uint16: ['getUint16', 2],
  int: ['getInt32', 4], uint: ['getUint32', 4], int32: ['getInt32', 4], uint32: ['getUint32', 4],
  float: ['getFloat32', 4], float32: ['getFloat32', 4], double: ['getFloat64', 8], float64: ['getFloat64', 8],
};

export function parsePLY(bytes) {
  const head = new TextDecoder().decode(bytes.subarray(0, Math.min(bytes.length, 4096)));
  const end = head.indexOf('end_header');
  if (!head.startsWith('ply') || end < 0) throw new Error('not a PLY file');
  const bodyStart = head.indexOf('\n', end) + 1;
  const lines = head.slice(0, end).split('\n').map((l) => l.trim());
  const format = lines.find((l) => l.startsWith('format')).split(/\s+/)[1];
  const elements = [];
  for (const l of lines) {
    const p = l.split(/\s+/);
    if (p[0] === 'element') elements.push({ name: p[1], count: Number(p[2]), props: [] });
    else if (p[0] === 'property') {
      const el = elements[elements.length - 1];
      if (p[1] === 'list') el.props.push({ name: p[4], list: true, countType: p[2], type: p[3] });
      else el.props.push({ name: p[2], type: p[1] });
    }
  }
  const pos = [], idx = [];
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let off = bodyStart;
  let tokens = null, ti = 0;
  if (format === 'ascii') { tokens = new TextDecoder().decode(bytes.subarray(bodyStart)).split(/\s+/).filter(Boolean); }
  else if (format !== 'binary_little_endian') throw new Error(`PLY format ${format} not supported`);
  const read = (type) => {
    if (tokens) return Number(tokens[ti++]);
    const [fn, size] = PLY_TYPES[type];
    const v = dv[fn](off, true);
    off += size;
    return v;
  };
  for (const el of elements) {
    for (let i = 0; i < el.count; i++) {
      const rec = {};
      for (const pr of el.props) {
        if (pr.list) {
          const n = read(pr.countType);
          const arr = new Array(n);
          for (let k = 0; k < n; k++) arr[k] = read(pr.type);
          rec[pr.name] = arr;
        } else rec[pr.name] = read(pr.type);
      }
      if (el.name === 'vertex') pos.push(rec.x, rec.y, rec.z);
      else if (el.name === 'face') {
        const f = rec.vertex_indices ?? rec.vertex_index;
        for (let k = 1; k + 1 < f.length; k++) idx.push(f[0], f[k], f[k + 1]);
      } else if (el.name === 'tristrips') {
        const s = rec.vertex_indices ?? rec.vertex_index;
        let parity = 0;
        for (let k = 0; k + 2 < s.length; k++) {
          if (s[k] < 0 || s[k + 1] < 0 || s[k + 2] < 0) { parity = 0; continue; }
          if (s[k + 2] < 0) continue;
          if (parity++ & 1) idx.push(s[k + 1], s[k], s[k + 2]); else idx.push(s[k], s[k + 1], s[k + 2]);
          if (s[k] === s[k + 1] || s[k + 1] === s[k + 2] || s[k] === s[k + 2]) idx.length -= 3;
        }
      }
    }
  }
  const position = new Float32Array(pos), index = new Uint32Array(idx);
  return { position, index, normal: smoothNormals(position, index) };
}

function bernstein(n, i, t) {
  let c = 1;
  for (let k = 0; k < i; k++) c = (c * (n - k)) / (k + 1);
  return c * t ** i * (1 - t) ** (n - i);
}
function bernsteinD(n, i, t) {
  if (n === 0) return 0;
  return n * ((i > 0 ? bernstein(n - 1, i - 1, t) : 0) - (i < n ? bernstein(n - 1, i, t) : 0));
}

/**
 * Bézier patches in the .bpt text form (count; per patch 'du dv' then (du+1)(dv+1) control
 * points), tessellated `res`×`res` per patch with exact normals; where they vanish (the
 * teapot's lid tip and bottom centre) the normal is taken a little inside the domain. u runs
 * along a row of control points and v across rows, as in the core's reader (bpt_reader.cpp),
 * so that n = Su × Sv and the winding face out of the teapot: drawn single-sided like the DPs.
 */
export function parseBPT(text, res = 48) {
  const tok = text.split(/\s+/).filter(Boolean).map(Number);
  let t = 0;
  const count = tok[t++];
  const pos = [], nor = [], idx = [];
  for (let p = 0; p < count; p++) {
    const du = tok[t++], dv = tok[t++];
    const cp = [];
    for (let k = 0; k < (du + 1) * (dv + 1); k++) { cp.push([tok[t], tok[t + 1], tok[t + 2]]); t += 3; }
    const at = (i, j) => cp[i * (dv + 1) + j];
    const evalAt = (u, v) => {
      const S = [0, 0, 0], Su = [0, 0, 0], Sv = [0, 0, 0];
      for (let i = 0; i <= du; i++) {
        const bu = bernstein(du, i, u), dbu = bernsteinD(du, i, u);
        for (let j = 0; j <= dv; j++) {
          const bv = bernstein(dv, j, v), dbv = bernsteinD(dv, j, v);
          const c = at(i, j);
          for (let k = 0; k < 3; k++) { S[k] += bu * bv * c[k]; Su[k] += dbu * bv * c[k]; Sv[k] += bu * dbv * c[k]; }
        }
      }
      // Su, Sv here are the derivatives along rows (i) and within a row (j): n = Sv × Su
      return { S, n: [Sv[1] * Su[2] - Sv[2] * Su[1], Sv[2] * Su[0] - Sv[0] * Su[2], Sv[0] * Su[1] - Sv[1] * Su[0]] };
    };
    const base = pos.length / 3;
    for (let a = 0; a <= res; a++) {
      for (let b = 0; b <= res; b++) {
        const u = a / res, v = b / res;
        const { S, n } = evalAt(u, v);
        let nn = n;
        let l = Math.hypot(...nn);
        const scale = Math.hypot(...S) + 1;
        if (l < 1e-9 * scale * scale) {
          const e = 1e-4;
          nn = evalAt(Math.min(1 - e, Math.max(e, u)), Math.min(1 - e, Math.max(e, v))).n;
          l = Math.hypot(...nn) || 1;
        }
        pos.push(...S);
        nor.push(nn[0] / l, nn[1] / l, nn[2] / l);
      }
    }
    const W = res + 1;
    for (let a = 0; a < res; a++) {
      for (let b = 0; b < res; b++) {
        const i0 = base + a * W + b, i1 = i0 + W, i2 = i0 + 1, i3 = i1 + 1;
        idx.push(i0, i2, i1, i2, i3, i1); // the n side front
      }
    }
  }
  return { position: new Float32Array(pos), normal: new Float32Array(nor), index: new Uint32Array(idx) };
}

/** Chooses the reader from the file name. */
export function parseMeshFile(name, bytes) {
  const lower = name.toLowerCase();
  if (lower.endsWith('.bpt')) return parseBPT(new TextDecoder().decode(bytes));
  if (lower.endsWith('.obj')) return parseOBJ(new TextDecoder().decode(bytes));
  if (lower.endsWith('.ply')) return parsePLY(bytes);
  throw new Error(`${name}: reference models are .obj, .ply or .bpt`);
}
