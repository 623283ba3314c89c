// The diffpoints HTTP server: the app's files (web/, format/, shaders/, public/, the WASM build and
// the front-end libraries from node_modules) and, given a scene store, shared scenes:
//   POST /api/scenes          upload a .dp file → { id, url, scene }
//   GET|HEAD /scenes/<id>.dp  a stored scene
//   and the share routes of server/share_routes.js (thumbnails, the page of a shared link)
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { CompressionCache } from './compression.js';
import { sendJson, sendText } from './respond.js';
import { downloadScene } from './scene_download.js';
import { DEFAULT_MAX_UPLOAD_BYTES, refuse, uploadScene } from './scene_upload.js';
import { serveStatic } from './static_files.js';
import { UploadBudget } from './upload_budget.js';
import { routeShare } from './share_routes.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

// What each folder may serve (static_files.js): web/, format/, shaders/ and public/ are the app's own;
// of the rest only what the page loads, never build-system files or package sources.
const under = (...dirs) => (rel) => dirs.some((dir) => rel.startsWith(dir));
const only = (...files) => (rel) => files.includes(rel);
// The core as the browser loads it (web/core_worker.js): not CMake's files, nor libdpcore.a.
const CORE_FILE = /^dpcore_\w+\.(?:mjs|wasm|worker\.js)$/;

export const APP_MOUNTS = [
  // The import map of web/index.html: `three` (build/three.module.js and the chunk it
  // imports) and `three/addons/` (examples/jsm/, which holds the Draco decoder too).
  ['/node_modules/three/', path.join(root, 'node_modules', 'three'), (rel) => /^build\/[\w.]+\.js$/.test(rel) || rel.startsWith('examples/jsm/')],
  ['/node_modules/lil-gui/', path.join(root, 'node_modules', 'lil-gui'), under('dist/')],
  // The .drc decoder: DRACO3D_FILES of web/app/gltf_to_mesh.js.
  ['/node_modules/draco3d/', path.join(root, 'node_modules', 'draco3d'), only('draco_decoder_nodejs.js', 'draco_decoder.wasm')],
  // Spark, the Gaussian-splat peer of the render page (web/render/spark_splats.js, bench/peers.js):
  // one self-contained module (its workers are inlined); a dev dependency, absent in production.
  ['/node_modules/@sparkjsdev/spark/', path.join(root, 'node_modules', '@sparkjsdev', 'spark'), only('dist/spark.module.js')],
  ['/shaders/', path.join(root, 'shaders')],
  ['/format/', path.join(root, 'format')],
  ['/public/', path.join(root, 'public')],
  ['/wasm/', path.join(root, 'build', 'wasm'), (rel) => CORE_FILE.test(rel)],
  ['/', path.join(root, 'web')],
];

// The whole path is matched, undecoded: nothing but 64 hex digits reaches the store.
const SCENE_PATH = /^\/scenes\/([0-9a-f]{64})\.dp$/;

export const UPLOAD_DEFAULTS = {
  uploadBudgetBytes: 256 << 20,
  uploadTimeoutMs: 300_000,
  minUploadBytesPerSecond: 4 << 10,
  uploadRateWindowMs: 10_000,
};

/**
 * @param {object} [options]
 * @param {object} [options.store] a scene store (server/scene_store.js); without one the
 *   scene routes answer 503 / 404 and only the app is served
 * @param {number} [options.maxUploadBytes] the largest scene accepted (413 past it)
 * @param {number} [options.uploadBudgetBytes] what all uploads in progress may hold
 *   together (503 with Retry-After past it); at least maxUploadBytes
 * @param {number} [options.uploadTimeoutMs] the longest an upload's body may take (408)
 * @param {number} [options.minUploadBytesPerSecond] the slowest an upload may be, over
 *   each uploadRateWindowMs (408)
 * @param {number} [options.uploadRateWindowMs]
 */
export function createAppServer({ store = null, maxUploadBytes = DEFAULT_MAX_UPLOAD_BYTES, ...options } = {}) {
  const o = { ...UPLOAD_DEFAULTS, ...options };
  const uploads = {
    maxBytes: maxUploadBytes,
    budget: new UploadBudget(Math.max(o.uploadBudgetBytes, maxUploadBytes)),
    timeoutMs: o.uploadTimeoutMs,
    minBytesPerSecond: o.minUploadBytesPerSecond,
    windowMs: o.uploadRateWindowMs,
  };
  const cache = new CompressionCache();

  async function route(req, res) {
    // Origin-form only (RFC 9112 §3.2.1): an absolute URL or `*` names nothing here.
    if (!req.url.startsWith('/')) return sendText(res, 400, 'bad request target\n');
    const pathname = req.url.split('?', 1)[0];
    if (await routeShare(req, res, store, uploads, pathname, req.url.slice(pathname.length))) return;
    const read = req.method === 'GET' || req.method === 'HEAD';
    if (pathname === '/api/scenes') {
      if (req.method !== 'POST') return sendJson(res, 405, { error: 'use POST' }, { Allow: 'POST' });
      if (!store) return sendJson(res, 503, { error: 'this server has no scene store' });
      return uploadScene(req, res, store, uploads);
    }
    if (pathname.startsWith('/api/')) return sendJson(res, 404, { error: 'no such endpoint' });
    if (pathname.startsWith('/scenes/')) {
      const m = SCENE_PATH.exec(pathname);
      if (!m || !store) return sendText(res, 404, 'no such scene\n');
      if (!read) return sendText(res, 405, 'method not allowed\n', { Allow: 'GET, HEAD' });
      return downloadScene(req, res, store, m[1]);
    }
    if (!read) return sendText(res, 405, 'method not allowed\n', { Allow: 'GET, HEAD' });
    if (!(await serveStatic(APP_MOUNTS, pathname, req, res, cache))) sendText(res, 404, 'not found\n');
  }

  function handle(req, res) {
    // Cross-origin isolation (COOP and COEP): it gives the app SharedArrayBuffer, hence the
    // core's threaded flavour, whose pool of workers builds a model's tiles in parallel
    // (web/core_worker.js). Everything the app loads is served from here.
    res.setHeader('Cross-Origin-Opener-Policy', 'same-origin');
    res.setHeader('Cross-Origin-Embedder-Policy', 'require-corp');
    route(req, res).catch((e) => {
      process.stderr.write(`diffpoints serve: ${req.method} ${req.url}: ${e && e.stack ? e.stack : e}\n`);
      if (res.headersSent) res.destroy();
      else refuse(req, res, 500, 'internal error', {}, maxUploadBytes);
    });
  }

  // Timeouts are checked every 5 s rather than node's 30, so slow headers get their 408
  // close to headersTimeout.
  const server = http.createServer({ connectionsCheckingInterval: 5_000 }, handle);
  // node's own limit on a whole request, a backstop behind the upload's (which answers
  // first, and says why).
  server.requestTimeout = o.uploadTimeoutMs + 10_000;
  server.headersTimeout = Math.min(server.headersTimeout, server.requestTimeout);
  // Expect: 100-continue: a client declaring an oversized upload, or one the budget has no
  // room for, hears 413 or 503 before it sends a byte (node would say 100 Continue first).
  server.on('checkContinue', (req, res) => {
    const declared = Number(req.headers['content-length']);
    if (!(declared > maxUploadBytes) && uploads.budget.fits(declared || 0)) res.writeContinue();
    handle(req, res);
  });
  return server;
}
