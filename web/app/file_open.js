// What to do with an opened or dropped file: a .dp is decoded directly; OBJ (meshes and
// free-form NURBS), PLY (faces or tristrips), OFF, STL and .bpt go to the core in its
// worker; glTF / GLB (Draco-compressed too) are loaded with three's loaders, bare Draco
// meshes (.drc) with draco3d's decoder, and sent to the core as a binary PLY. Each kind also says how to get the reference mesh (the source surface)
// for the 'reference' mode, parsed only when that mode is asked for.
import { parseOBJ, parsePLY, parseBPT } from '../render/mesh_loader.js';
import { loadGLTF, loadDRC, toBinaryPLY } from './gltf_to_mesh.js';

export const CORE_EXTENSIONS = ['.obj', '.ply', '.off', '.stl', '.bpt'];
export const GLTF_EXTENSIONS = ['.gltf', '.glb'];
export const ACCEPT = [...CORE_EXTENSIONS, '.dp', ...GLTF_EXTENSIONS, '.drc'].join(',');

export function extensionOf(name) {
  const m = /\.[^./\\]+$/.exec(name.toLowerCase());
  return m ? m[0] : '';
}

export function kindOf(name) {
  const ext = extensionOf(name);
  if (ext === '.dp') return 'dp';
  if (CORE_EXTENSIONS.includes(ext)) return 'core';
  if (GLTF_EXTENSIONS.includes(ext)) return 'gltf';
  if (ext === '.drc') return 'drc';
  return null;
}

/** Of several files dropped together, the one to open (a .gltf's .bin rides along). */
export function pickMain(files) {
  const order = ['dp', 'gltf', 'drc', 'core'];
  const known = files.filter((f) => kindOf(f.name));
  known.sort((a, b) => order.indexOf(kindOf(a.name)) - order.indexOf(kindOf(b.name)));
  return known[0] ?? files[0] ?? null;
}

// --- reference meshes of the core's inputs --------------------------------------------

export function parseOFF(text) {
  const lines = text.split('\n').map((l) => l.replace(/#.*/, '').trim()).filter(Boolean).map((l) => l.split(/\s+/));
  let li = 0;
  let head = lines[0] ?? [];
  if (/OFF$/i.test(head[0] ?? '')) {
    head = head.slice(1);
    if (!head.length) head = lines[++li] ?? [];
  }
  li++;
  const nv = Number(head[0]), nf = Number(head[1]);
  if (!(Number.isInteger(nv) && nv >= 0 && Number.isInteger(nf) && nf >= 0)) throw new Error('not an OFF file');
  const position = new Float32Array(3 * nv);
  for (let i = 0; i < nv; i++, li++) {
    const l = lines[li] ?? [];
    for (let c = 0; c < 3; c++) position[3 * i + c] = Number(l[c]);
  }
  const idx = [];
  for (let f = 0; f < nf; f++, li++) {
    const l = (lines[li] ?? []).map(Number);
    const n = l[0]; // a colour may follow the indices
    for (let k = 1; k + 1 < n; k++) idx.push(l[1], l[1 + k], l[2 + k]);
  }
  return { position, index: new Uint32Array(idx) };
}

export function parseSTL(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const n = bytes.length >= 84 ? dv.getUint32(80, true) : -1;
  const pos = [];
  if (n >= 0 && 84 + 50 * n === bytes.length) {
    for (let t = 0; t < n; t++) {
      const o = 84 + 50 * t + 12;
      for (let k = 0; k < 9; k++) pos.push(dv.getFloat32(o + 4 * k, true));
    }
  } else {
    const text = new TextDecoder().decode(bytes);
    const re = /vertex\s+(\S+)\s+(\S+)\s+(\S+)/g;
    let m;
    while ((m = re.exec(text))) pos.push(Number(m[1]), Number(m[2]), Number(m[3]));
  }
  // weld so that the smooth normals are shared across triangles
  const map = new Map(), out = [], idx = [];
  for (let i = 0; i < pos.length / 3; i++) {
    const key = `${pos[3 * i]},${pos[3 * i + 1]},${pos[3 * i + 2]}`;
    let j = map.get(key);
    if (j === undefined) { j = out.length / 3; map.set(key, j); out.push(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]); }
    idx.push(j);
  }
  return { position: new Float32Array(out), index: new Uint32Array(idx) };
}

/** The reference mesh of a core input (null where there is none to draw). */
export function parseReference(name, bytes) {
  const ext = extensionOf(name);
  let mesh;
  if (ext === '.bpt') mesh = parseBPT(new TextDecoder().decode(bytes));
  else if (ext === '.obj') {
    mesh = parseOBJ(new TextDecoder().decode(bytes));
    if (!mesh.index.length) throw new Error(`${name} has no polygons (free-form surfaces are not tessellated for the reference view)`);
  } else if (ext === '.ply') mesh = parsePLY(bytes);
  else if (ext === '.off') mesh = parseOFF(new TextDecoder().decode(bytes));
  else if (ext === '.stl') mesh = parseSTL(bytes);
  else throw new Error(`no reference reader for ${ext} files`);
  if (mesh.index && !mesh.index.length) throw new Error(`${name} has no triangles`);
  return mesh;
}

const lazy = (fn) => {
  let p = null;
  return () => (p ??= Promise.resolve().then(fn));
};

/**
 * Reads the chosen file(s). Returns one of
 *   { kind: 'dp', name, bytes }
 *   { kind: 'core', name, bytes (for the core), coreName, reference: () => Promise<mesh> }
 */
export async function readInput(files) {
  const main = pickMain(files);
  if (!main) throw new Error('no file');
  const name = main.name;
  const kind = kindOf(name);
  if (!kind) {
    throw new Error(`${name}: not a model this app opens (${ACCEPT.split(',').join(' ')})`);
  }
  const bytes = new Uint8Array(await main.arrayBuffer());
  if (bytes.length === 0) throw new Error(`${name}: the file is empty`);
  if (kind === 'dp') return { kind, name, bytes };
  if (kind === 'core') {
    const keep = bytes.slice();
    return { kind, name, bytes, coreName: name, reference: lazy(() => parseReference(name, keep)) };
  }
  let mesh;
  if (kind === 'gltf') {
    const siblings = new Map();
    for (const f of files) if (f !== main) siblings.set(f.name, new Uint8Array(await f.arrayBuffer()));
    mesh = await loadGLTF(bytes, name, siblings);
  } else {
    mesh = await loadDRC(bytes, name);
  }
  if (!mesh.index.length) throw new Error(`${name}: no triangles`);
  const coreName = name.replace(/\.[^.]+$/, '') + '.ply';
  return { kind: 'core', name, bytes: toBinaryPLY(mesh), coreName, reference: lazy(() => mesh), converted: true };
}
