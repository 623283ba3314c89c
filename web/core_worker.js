// Module web worker that owns the WebAssembly core, so the page never freezes.
// in:  {id, type: 'build', input, name, options}   input: the file's bytes (Uint8Array), the
//        File itself (read a slice at a time: a big scan is never in memory whole), or a
//        triangle mesh {position, index} (typed arrays; glTF and Draco, unpacked by the page)
//    | {id, type: 'reference', bytes, name}        the model's reference geometry alone
//    | {id, type: 'kthNeighbourDistances', position, k}   the splat radii
//    | {id, type: 'inspect', bytes, name, points}
// out: {id, type: 'ready', version, threads} | {id, type: 'progress', stage, done, total}
//    | {id, type: 'done', ...result} | {id, type: 'error', message, fatal}
// Results' typed arrays (the .dp file, the reference geometry, the distances) are
// transferred, not copied: each crosses from the core to the page once.
// A cross-origin isolated page (the app's own server, server/app_server.js) has
// SharedArrayBuffer: there the core is the threaded flavour, whose pool of workers (one a
// logical core) builds a model's tiles in parallel; elsewhere, or where the threaded core
// cannot load (its shared memory reserves WebAssembly's 4 GB of address space up front, more
// than a 32-bit browser has), the plain core builds the tiles one after another. Either gives
// the same bytes.
const load = (url) => import(url).then(({ default: createDpCore }) => createDpCore({ print: () => {}, printErr: () => {} }));
const plain = () => load('/wasm/dpcore_web.mjs').then((core) => ({ core, threads: 1 }));
const corePromise = self.crossOriginIsolated === true
  ? load('/wasm/dpcore_web_mt.mjs').then((core) => ({ core, threads: Math.max(2, navigator.hardwareConcurrency || 2) }), plain)
  : plain();

corePromise.then(
  ({ core, threads }) => postMessage({ type: 'ready', version: core.version(), threads }),
  (e) => postMessage({ type: 'error', message: `the WebAssembly core failed to load: ${e}`, fatal: true }),
);

const referenceBuffers = (g) => (g ? [g.position.buffer, g.normal.buffer, g.index.buffer] : []);

// What a build may hold: half the device's memory (navigator.deviceMemory, in GB, rounded
// down by the browser), at most WebAssembly's 4 GB; 0 (the core's own limit) where unknown.
function deviceMemoryLimit() {
  const gb = self.navigator?.deviceMemory;
  return gb > 0 ? Math.min(4, gb / 2) * 2 ** 30 : 0;
}

// A File as the core's source (wasm_api.cpp's JsByteSource): slices read synchronously, as
// the core asks for them.
function fileSource(file) {
  const reader = new FileReaderSync();
  return { size: file.size, read: (offset, length) => new Uint8Array(reader.readAsArrayBuffer(file.slice(offset, offset + length))) };
}

onmessage = async ({ data }) => {
  const { id } = data;
  let core;
  try {
    ({ core } = await corePromise);
  } catch {
    return;
  }
  try {
    let r;
    if (data.type === 'build') {
      const progress = (stage, done, total) => postMessage({ id, type: 'progress', stage, done, total });
      const input = data.input instanceof Blob ? fileSource(data.input) : data.input;
      r = core.build(input, data.name, { memoryLimit: deviceMemoryLimit(), ...data.options }, progress);
      if (r.ok) {
        return postMessage({ id, type: 'done', report: JSON.parse(r.report), file: r.file, reference: r.reference },
          [r.file.buffer, ...referenceBuffers(r.reference)]);
      }
    } else if (data.type === 'reference') {
      r = core.referenceGeometry(data.bytes, data.name);
      if (r.ok) return postMessage({ id, type: 'done', reference: r.reference }, referenceBuffers(r.reference));
    } else if (data.type === 'kthNeighbourDistances') {
      r = core.kthNeighbourDistances(data.position, data.k);
      if (r.ok) return postMessage({ id, type: 'done', distances: r.distances }, [r.distances.buffer]);
    } else if (data.type === 'inspect') {
      r = core.inspect(data.bytes, data.name, !!data.points);
      if (r.ok) return postMessage({ id, type: 'done', header: JSON.parse(r.header), points: r.points });
    } else {
      r = { ok: false, error: `unknown request '${data.type}'` };
    }
    postMessage({ id, type: 'error', message: r.error, fatal: false });
  } catch (e) {
    // A trap (out of memory, abort) leaves the module unusable: the page restarts the worker.
    postMessage({ id, type: 'error', message: `the core stopped: ${e && e.message ? e.message : e}`, fatal: true });
  }
};
