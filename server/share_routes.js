// The routes that make a shared link unfurl, given a scene store:
//   PUT /api/scenes/<id>/thumbnail, GET|HEAD /scenes/<id>.png   server/scene_thumbnail.js
//   GET|HEAD /?scene=<id>                                       server/share_page.js
// routeShare answers those and returns true, or returns false and leaves the request to
// the other routes (a malformed id included: the app page says what is wrong with it).
import { sendJson, sendText } from './respond.js';
import { downloadThumbnail, uploadThumbnail } from './scene_thumbnail.js';
import { sharePage } from './share_page.js';

const UPLOAD = /^\/api\/scenes\/([0-9a-f]{64})\/thumbnail$/;
const IMAGE = /^\/scenes\/([0-9a-f]{64})\.png$/;

export async function routeShare(req, res, store, uploads, pathname, search) {
  const read = req.method === 'GET' || req.method === 'HEAD';
  let m = UPLOAD.exec(pathname);
  if (m) {
    if (req.method !== 'PUT') sendJson(res, 405, { error: 'use PUT' }, { Allow: 'PUT' });
    else if (!store) sendJson(res, 503, { error: 'this server has no scene store' });
    else await uploadThumbnail(req, res, store, m[1], uploads);
    return true;
  }
  if ((m = IMAGE.exec(pathname))) {
    if (!read) sendText(res, 405, 'method not allowed\n', { Allow: 'GET, HEAD' });
    else if (!store) sendText(res, 404, 'no thumbnail for this scene\n');
    else await downloadThumbnail(req, res, store, m[1]);
    return true;
  }
  const id = new URLSearchParams(search).get('scene');
  if (read && store && (pathname === '/' || pathname === '/index.html') && /^[0-9a-f]{64}$/.test(id ?? '')) {
    await sharePage(req, res, store, id);
    return true;
  }
  return false;
}
