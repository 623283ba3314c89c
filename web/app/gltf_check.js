// Checks a glTF asset's buffers, views and accessors before three's GLTFLoader sees it.
// The loader trusts them: a bad componentType, a count past its view or a non-string uri
// throw inside callbacks it does not chain, so its promise never settles (the app would
// wait forever), and an accessor without a view allocates count × size zeros whatever
// the file's size. Found by bench/fuzz_gltf.js (issue 13).

import { checkGLB, isGLB } from './glb_check.js';

const COMPONENT_BYTES = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const TYPE_SIZE = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
// Zeros an accessor without a view may ask for, per byte of the file.
const ZEROS_PER_FILE_BYTE = 64;

// The bytes a base64 data URI holds (-1 where it is not valid base64); Infinity for other
// URIs, which the loader fetches and checks itself.
function base64Length(uri) {
  if (!/^data:[^,]*;base64,/.test(uri)) return Infinity;
  const data = uri.slice(uri.indexOf(',') + 1);
  if (!/^[A-Za-z0-9+/]*={0,2}$/.test(data) || data.length % 4 === 1) return -1;
  return Math.floor((data.length * 3) / 4) - (data.endsWith('==') ? 2 : data.endsWith('=') ? 1 : 0);
}

// A dropped file's resources are data URIs or sibling files; any other scheme (a corrupted
// 'data:' included) would be fetched from elsewhere, and three's loader can leave such a
// request pending for every later load of the same URL.
const localUri = (uri) => typeof uri === 'string' && (uri.startsWith('data:') || !/^[^/]*:/.test(uri));

const count = (x) => Number.isSafeInteger(x) && x >= 0;
const index = (x, list) => Number.isInteger(x) && x >= 0 && x < (list?.length ?? 0);

/** Why three's loader must not be given these .gltf or .glb bytes, or null. */
export function gltfBytesProblem(bytes) {
  try {
    const { json, binLength } = gltfJson(bytes);
    return gltfProblem(json, bytes.length, binLength);
  } catch (e) {
    return e.message;
  }
}

/** The JSON of a .gltf or .glb, with the GLB's binary chunk length; throws, saying why, where
 *  the container is damaged (web/app/glb_check.js). */
export function gltfJson(bytes) {
  if (isGLB(bytes)) {
    const { json, bin } = checkGLB(bytes);
    return { json, binLength: bin ? bin.length : 0 };
  }
  return { json: JSON.parse(new TextDecoder().decode(bytes)), binLength: 0 };
}

/** Why three's loader must not be given this asset, or null. */
export function gltfProblem(json, fileBytes, binLength = 0) {
  if (!json || typeof json !== 'object') return 'the JSON is not an object';
  const { buffers = [], bufferViews = [], accessors = [], meshes = [] } = json;
  if (![buffers, bufferViews, accessors, meshes].every(Array.isArray)) return 'buffers, bufferViews, accessors and meshes must be arrays';
  for (const [what, list] of [['buffer', buffers], ['image', Array.isArray(json.images) ? json.images : []]]) {
    for (const [i, x] of list.entries()) {
      if (x?.uri !== undefined && !localUri(x.uri)) return `${what} ${i}'s uri is neither a data URI nor a file name`;
    }
  }
  for (const [i, b] of buffers.entries()) {
    if (!count(b?.byteLength)) return `buffer ${i} has no byteLength`;
    if (b.uri === undefined && b.byteLength > binLength) return `buffer ${i} is longer than the GLB's binary chunk`;
    if (typeof b.uri === 'string' && base64Length(b.uri) < b.byteLength) return `buffer ${i}'s data URI holds less than its byteLength`;
  }
  for (const [i, v] of bufferViews.entries()) {
    const offset = v?.byteOffset ?? 0;
    if (!index(v?.buffer, buffers) || !count(offset) || !count(v.byteLength) || offset + v.byteLength > buffers[v.buffer].byteLength) {
      return `bufferView ${i} lies outside its buffer`;
    }
    if (v.byteStride !== undefined && !(Number.isInteger(v.byteStride) && v.byteStride >= 4 && v.byteStride <= 252)) {
      return `bufferView ${i} has a bad byteStride`;
    }
  }
  for (const [i, a] of accessors.entries()) {
    const component = COMPONENT_BYTES[a?.componentType], size = TYPE_SIZE[a?.type];
    if (!component || !size || !count(a.count) || a.count === 0) return `accessor ${i} has a bad componentType, type or count`;
    const element = component * size, offset = a.byteOffset ?? 0;
    if (a.bufferView === undefined) {
      if (a.count * element > ZEROS_PER_FILE_BYTE * fileBytes) return `accessor ${i} asks for more data than the file could describe`;
    } else {
      const view = bufferViews[a.bufferView];
      if (!index(a.bufferView, bufferViews) || !count(offset)) return `accessor ${i} names no bufferView`;
      const stride = view.byteStride ?? element;
      if (offset + (a.count - 1) * stride + element > view.byteLength) return `accessor ${i} runs past its bufferView`;
    }
    const sparse = a.sparse;
    if (sparse !== undefined) {
      const within = (part, bytes) => index(part?.bufferView, bufferViews) && count(part.byteOffset ?? 0) &&
        (part.byteOffset ?? 0) + sparse.count * bytes <= bufferViews[part.bufferView].byteLength;
      const indexBytes = COMPONENT_BYTES[sparse.indices?.componentType];
      if (!count(sparse.count) || sparse.count > a.count || !indexBytes || !within(sparse.indices, indexBytes) ||
          !within(sparse.values, element)) {
        return `accessor ${i}'s sparse part lies outside its bufferViews`;
      }
    }
  }
  for (const [m, mesh] of meshes.entries()) {
    for (const p of Array.isArray(mesh?.primitives) ? mesh.primitives : []) {
      const used = [...Object.values(p?.attributes ?? {}), ...(p?.indices === undefined ? [] : [p.indices])];
      if (!p?.extensions?.KHR_draco_mesh_compression && !used.every((x) => index(x, accessors))) {
        return `mesh ${m} names an accessor that does not exist`;
      }
    }
  }
  return null;
}
