// glTF / GLB (Draco-compressed too, KHR_draco_mesh_compression), loaded with three's
// GLTFLoader and DRACOLoader, and bare Draco meshes (.drc), decoded by draco3d's decoder
// (the npm package, served from /node_modules/draco3d/) in a worker of their own; each
// flattened into one triangle mesh in world space (every mesh of the default scene with
// its node transforms): typed arrays {position, index} handed to the core as they are. The
// core welds the vertices that glTF and Draco split at UV and normal seams, and repairs.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
import { gltfBytesProblem } from './gltf_check.js';

export const DRACO_DECODER_PATH = '/node_modules/three/examples/jsm/libs/draco/';
// draco3d's decoder (the npm package): its Emscripten module runs in browsers and workers
// too, whatever its file name says.
export const DRACO3D_PATH = '/node_modules/draco3d/';
export const DRACO3D_FILES = { script: 'draco_decoder_nodejs.js', wasm: 'draco_decoder.wasm' };

let draco = null;
function dracoLoader() {
  if (!draco) {
    draco = new DRACOLoader();
    draco.setDecoderPath(DRACO_DECODER_PATH);
  }
  return draco;
}

function bufferOf(bytes) {
  return bytes.byteOffset === 0 && bytes.byteLength === bytes.buffer.byteLength ? bytes.buffer : bytes.slice().buffer;
}

/** Appends a geometry's triangles (transformed by `matrix`) to pos/idx arrays. */
function addGeometry(geometry, matrix, pos, idx) {
  const p = geometry.getAttribute('position');
  if (!p || p.count === 0) return;
  const base = pos.length / 3;
  const v = new THREE.Vector3();
  for (let i = 0; i < p.count; i++) {
    v.fromBufferAttribute(p, i);
    if (matrix) v.applyMatrix4(matrix);
    pos.push(v.x, v.y, v.z);
  }
  const index = geometry.getIndex();
  const range = geometry.drawRange;
  const n = index ? index.count : p.count;
  const start = Math.max(0, range.start), end = Math.min(n, range.start + (Number.isFinite(range.count) ? range.count : n));
  for (let t = start; t + 2 < end; t += 3) {
    for (let k = 0; k < 3; k++) idx.push(base + (index ? index.getX(t + k) : t + k));
  }
}

/** A three.js object tree → one triangle mesh { position, index } in world space (unwelded). */
export function flattenObject(root) {
  root.updateMatrixWorld(true);
  const pos = [], idx = [];
  root.traverse((o) => {
    if (!o.isMesh || !o.geometry) return; // points and lines are not surfaces
    if (o.isInstancedMesh) {
      const m = new THREE.Matrix4();
      for (let i = 0; i < o.count; i++) {
        o.getMatrixAt(i, m);
        addGeometry(o.geometry, m.premultiply(o.matrixWorld), pos, idx);
      }
    } else {
      addGeometry(o.geometry, o.matrixWorld, pos, idx);
    }
  });
  if (!idx.length) throw new Error('it holds no triangle meshes');
  return { position: new Float32Array(pos), index: new Uint32Array(idx) };
}

/**
 * Parses a .gltf (JSON; other files it names — .bin, textures — from `siblings`, a
 * Map name → Uint8Array) or .glb. Returns { position, index }.
 */
export async function loadGLTF(bytes, name, siblings = new Map()) {
  const manager = new THREE.LoadingManager();
  const urls = [];
  manager.setURLModifier((url) => {
    if (/^(data|blob):/.test(url)) return url;
    const file = decodeURIComponent(url.split(/[\\/]/).pop().split('?')[0]);
    const b = siblings.get(file);
    if (!b) return url;
    const u = URL.createObjectURL(new Blob([b]));
    urls.push(u);
    return u;
  });
  const loader = new GLTFLoader(manager);
  loader.setDRACOLoader(dracoLoader());
  try {
    const problem = gltfBytesProblem(bytes);
    if (problem) throw new Error(problem);
    const gltf = await loader.parseAsync(bufferOf(bytes), '');
    return flattenObject(gltf.scene ?? gltf.scenes?.[0]);
  } catch (e) {
    // the loader rejects with events and plain objects too: never print "[object Object]"
    const why = e instanceof Error ? e.message : typeof e === 'string' ? e : e?.type ? `the loader failed on a ${e.type} event` : 'the loader failed without saying why';
    throw new Error(`${name}: not a readable glTF file (${why})`);
  } finally {
    for (const u of urls) URL.revokeObjectURL(u);
  }
}

// The .drc worker: loads draco3d's decoder once (the wasm fetched here and handed over,
// so no file name is guessed), then decodes one file a message into positions and
// triangles. Kept as a function so that it can be shipped as a Blob.
function dracoWorkerMain() {
  let module = null;
  const fail = (id, error) => self.postMessage({ id, error });
  self.onmessage = async (e) => {
    const { id, script, wasm, bytes } = e.data;
    let M, decoder, mesh;
    try {
      if (!module) {
        module = (async () => {
          importScripts(script);
          const res = await fetch(wasm);
          if (!res.ok) throw new Error(`the Draco decoder (${wasm}) did not load: HTTP ${res.status}`);
          const wasmBinary = await res.arrayBuffer();
          // eslint-disable-next-line no-undef
          return new Promise((resolve) => { DracoDecoderModule({ wasmBinary, onModuleLoaded: resolve }); });
        })();
      }
      M = await module;
      const array = new Int8Array(bytes);
      decoder = new M.Decoder();
      const magic = String.fromCharCode(...new Uint8Array(bytes, 0, Math.min(5, bytes.byteLength)));
      const type = magic === 'DRACO' ? decoder.GetEncodedGeometryType(array) : M.INVALID_GEOMETRY_TYPE;
      if (type === M.POINT_CLOUD) return fail(id, { pointCloud: true });
      if (type !== M.TRIANGULAR_MESH) return fail(id, { message: 'no Draco header' });
      mesh = new M.Mesh();
      const status = decoder.DecodeArrayToMesh(array, array.byteLength, mesh);
      if (!status.ok() || mesh.ptr === 0) return fail(id, { message: status.error_msg() || 'the decoder refused it' });
      const attrId = decoder.GetAttributeId(mesh, M.POSITION);
      if (attrId < 0) return fail(id, { message: 'it has no positions' });
      const attr = decoder.GetAttribute(mesh, attrId);
      const nc = attr.num_components();
      if (nc < 3) return fail(id, { message: `its positions have ${nc} components` });
      const np = mesh.num_points(), nf = mesh.num_faces();
      const all = np * nc, posBytes = 4 * all, idxBytes = 12 * nf;
      const pp = M._malloc(posBytes), ip = M._malloc(idxBytes);
      let raw, index;
      try {
        decoder.GetAttributeDataArrayForAllPoints(mesh, attr, M.DT_FLOAT32, posBytes, pp);
        decoder.GetTrianglesUInt32Array(mesh, idxBytes, ip);
        raw = new Float32Array(M.HEAPF32.buffer, pp, all).slice();
        index = new Uint32Array(M.HEAPF32.buffer, ip, 3 * nf).slice();
      } finally {
        M._free(pp);
        M._free(ip);
      }
      for (let k = 0; k < index.length; k++) {
        if (index[k] >= np) return fail(id, { message: `a triangle names vertex ${index[k]} of ${np}` });
      }
      let position = raw;
      if (nc !== 3) {
        position = new Float32Array(3 * np);
        for (let i = 0; i < np; i++) position.set(raw.subarray(i * nc, i * nc + 3), 3 * i);
      }
      self.postMessage({ id, position, index, points: np }, [position.buffer, index.buffer]);
    } catch (err) {
      fail(id, { message: String(err?.message ?? err), fatal: true });
    } finally {
      if (M && mesh) M.destroy(mesh);
      if (M && decoder) M.destroy(decoder);
    }
  };
}

let dracoWorker = null;
let dracoJobs = 0;
function dracoDecode(bytes) {
  if (!dracoWorker) {
    const url = URL.createObjectURL(new Blob([`(${dracoWorkerMain.toString()})();`], { type: 'text/javascript' }));
    dracoWorker = new Worker(url);
    URL.revokeObjectURL(url);
  }
  const worker = dracoWorker;
  const id = ++dracoJobs;
  const base = new URL(DRACO3D_PATH, location.href);
  const copy = bytes.slice().buffer; // the caller keeps its bytes
  return new Promise((resolve, reject) => {
    const done = () => {
      worker.removeEventListener('message', onMessage);
      worker.removeEventListener('error', onError);
    };
    const drop = () => {
      // after a failure inside the decoder its memory is not to be trusted: start afresh
      if (dracoWorker === worker) dracoWorker = null;
      worker.terminate();
    };
    const onMessage = (e) => {
      if (e.data.id !== id) return;
      done();
      if (e.data.error) {
        if (e.data.error.fatal) drop();
        reject(e.data.error);
      } else resolve(e.data);
    };
    const onError = (e) => {
      done();
      drop();
      e.preventDefault?.();
      reject({ message: e.message || 'the Draco worker failed' });
    };
    worker.addEventListener('message', onMessage);
    worker.addEventListener('error', onError);
    worker.postMessage({
      id, bytes: copy,
      script: new URL(DRACO3D_FILES.script, base).href, wasm: new URL(DRACO3D_FILES.wasm, base).href,
    }, [copy]);
  });
}

/**
 * A bare Draco mesh (.drc), decoded by draco3d. Returns { position, index, points }
 * (points: the decoder's vertex count).
 */
export async function loadDRC(bytes, name) {
  let out;
  try {
    out = await dracoDecode(bytes);
  } catch (e) {
    if (e?.pointCloud) throw new Error(`${name}: a Draco point cloud (no triangles): DPs need a surface`);
    throw new Error(`${name}: not a readable Draco file (${e?.message ?? e})`);
  }
  if (!out.index.length) throw new Error(`${name}: a Draco mesh without triangles: DPs need a surface`);
  return { position: out.position, index: out.index, points: out.points };
}
