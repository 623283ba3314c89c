// Loads the node flavour of the WebAssembly core (the same sources as the browser's).
import { createRequire } from 'node:module';
import { existsSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const coreModulePath = path.join(root, 'build', 'wasm', 'dpcore_node.cjs');

let corePromise;

// A new instance of the core, with a memory of its own (benchmarks read its size: the
// memory only grows, so after a build it is that build's peak).
export function createCoreInstance() {
  if (!existsSync(coreModulePath)) {
    throw new Error(`the WebAssembly core is not built (${coreModulePath}): run bash scripts/setup.sh`);
  }
  const createDpCore = createRequire(import.meta.url)(coreModulePath);
  // Handing over the bytes keeps emscripten from trying fetch() on a file path (node 18+).
  const wasmBinary = readFileSync(coreModulePath.replace(/\.cjs$/, '.wasm'));
  // The core's pool of threads (node worker_threads, wasm/CMakeLists.txt) is made as it loads;
  // idle, it must not keep node running once the command is done.
  return createDpCore({ wasmBinary, printErr: () => {}, print: () => {} }).then((core) => {
    for (const worker of [...(core.PThread?.unusedWorkers ?? []), ...(core.PThread?.runningWorkers ?? [])]) worker.unref();
    return core;
  });
}

export function loadCore() {
  if (!corePromise) corePromise = createCoreInstance();
  return corePromise;
}

// Calls into the core; a WebAssembly trap becomes an ordinary one-line error.
export async function callCore(method, ...args) {
  const core = await loadCore();
  let result;
  try {
    result = core[method](...args);
  } catch (e) {
    throw new Error(`${args[1] ?? 'input'}: the core failed (${e && e.message ? e.message.split('\n')[0] : e})`);
  }
  if (!result.ok) throw new Error(result.error);
  return result;
}
