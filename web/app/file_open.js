// What to do with an opened or dropped file: a .dp is decoded directly; OBJ (meshes and
// free-form NURBS), PLY (faces or tristrips), OFF, STL and .bpt go to the core in its
// worker as they are; glTF / GLB (Draco-compressed too) are unpacked with three's loaders,
// bare Draco meshes (.drc) with draco3d's decoder, and their triangle arrays go to the core,
// which welds and repairs them. The core alone reads models: the reference view draws the
// geometry its build returns.
import { loadGLTF, loadDRC } from './gltf_to_mesh.js';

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

/**
 * Reads the chosen file(s). Returns one of
 *   { kind: 'dp', name, bytes }
 *   { kind: 'core', name, file, coreName }         a File the core reads in slices (never whole here)
 *   { kind: 'core', name, mesh: { position, index }, coreName, converted: true }   glTF, Draco
 */
export async function readInput(files) {
  const main = pickMain(files);
  if (!main) throw new Error('no file');
  const name = main.name;
  const kind = kindOf(name);
  if (!kind) {
    throw new Error(`${name}: not a model this app opens (${ACCEPT.split(',').join(' ')})`);
  }
  if (main.size === 0) throw new Error(`${name}: the file is empty`);
  if (kind === 'core') return { kind, name, file: main, coreName: name };
  const bytes = new Uint8Array(await main.arrayBuffer());
  if (kind === 'dp') return { kind, name, bytes };
  let mesh;
  if (kind === 'gltf') {
    const siblings = new Map();
    for (const f of files) if (f !== main) siblings.set(f.name, new Uint8Array(await f.arrayBuffer()));
    mesh = await loadGLTF(bytes, name, siblings);
  } else {
    mesh = await loadDRC(bytes, name);
  }
  if (!mesh.index.length) throw new Error(`${name}: no triangles`);
  return { kind: 'core', name, mesh: { position: mesh.position, index: mesh.index }, coreName: name, converted: true };
}
