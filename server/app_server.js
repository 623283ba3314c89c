// The diffpoints HTTP server: the app's files (web/, shaders/, public/, the WASM build and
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
import { DEFAULT_MAX_UPLOAD_BYTES, uploadScene } from './scene_upload.js';
import { serveStatic } from './static_files.js';
import { routeShare } from './share_routes.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

export const APP_MOUNTS = [
  ['/node_modules/three/', path.join(root, 'node_modules', 'three')],
  ['/node_modules/lil-gui/', path.join(root, 'node_modules', 'lil-gui')],
  ['/node_modules/draco3d/', path.join(root, 'node_modules', 'draco3d')], // the .drc decoder (web/app/gltf_to_mesh.js)
  ['/shaders/', path.join(root, 'shaders')],
  ['/public/', path.join(root, 'public')],
  ['/wasm/', path.join(root, 'build', 'wasm')],
  ['/', path.join(root, 'web')],
];

// The whole path is matched, undecoded: nothing but 64 hex digits reaches the store.
const SCENE_PATH = /^\/scenes\/([0-9a-f]{64})\.dp$/;

/**
 * @param {object} [options]
 * @param {object} [options.store] a scene store (server/scene_store.js); without one the
 *   scene routes answer 503 / 404 and only the app is served
 * @param {number} [options.maxUploadBytes]
 */
export function createAppServer({ store = null, maxUploadBytes = DEFAULT_MAX_UPLOAD_BYTES } = {}) {
  const cache = new CompressionCache();

  async function route(req, res) {
    // Origin-form only (RFC 9112 §3.2.1): an absolute URL or `*` names nothing here.
    if (!req.url.startsWith('/')) return sendText(res, 400, 'bad request target\n');
    const pathname = req.url.split('?', 1)[0];
    if (await routeShare(req, res, store, pathname, req.url.slice(pathname.length))) return;
    const read = req.method === 'GET' || req.method === 'HEAD';
    if (pathname === '/api/scenes') {
      if (req.method !== 'POST') return sendJson(res, 405, { error: 'use POST' }, { Allow: 'POST' });
      if (!store) return sendJson(res, 503, { error: 'this server has no scene store' });
      return uploadScene(req, res, store, maxUploadBytes);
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
    route(req, res).catch((e) => {
      process.stderr.write(`diffpoints serve: ${req.method} ${req.url}: ${e && e.stack ? e.stack : e}\n`);
      if (res.headersSent) res.destroy();
      else sendJson(res, 500, { error: 'internal error' }, { Connection: 'close' });
    });
  }

  const server = http.createServer(handle);
  // Expect: 100-continue: a client declaring an oversized upload hears 413 before it
  // sends a byte (node would otherwise say 100 Continue first).
  server.on('checkContinue', (req, res) => {
    if (!(Number(req.headers['content-length']) > maxUploadBytes)) res.writeContinue();
    handle(req, res);
  });
  return server;
}
