// Share: uploads the current .dp file (POST /api/scenes → 201 {id, url, scene}) and its
// thumbnail (PUT /api/scenes/<id>/thumbnail, a 1200×630 PNG the link unfurls with), and
// makes the link: the server's URL (/?scene=<id>) with the camera, lights and mode in its
// hash.
import { encodeHash } from './url_state.js';

export async function uploadScene(bytes, { endpoint = '/api/scenes' } = {}) {
  let res;
  try {
    res = await fetch(endpoint, { method: 'POST', headers: { 'Content-Type': 'application/octet-stream' }, body: bytes });
  } catch (e) {
    throw new Error(`the upload failed: ${e.message || e} (is the server running?)`);
  }
  if (res.status === 404 || res.status === 405 || res.status === 501) {
    throw new Error(`this server does not take shared scenes (POST ${endpoint}: HTTP ${res.status})`);
  }
  if (!res.ok) {
    const text = (await res.text().catch(() => '')).trim().slice(0, 200);
    throw new Error(`the server refused the scene: HTTP ${res.status}${text ? ` (${text})` : ''}`);
  }
  let json;
  try {
    json = await res.json();
  } catch {
    throw new Error('the server answered the upload with something other than JSON');
  }
  if (!json || typeof json.url !== 'string' || !json.id) throw new Error('the server answered the upload without a scene id and URL');
  return json;
}

/** Stores the scene's thumbnail (PNG bytes); resolves the server's { id, thumbnail }. */
export async function uploadThumbnail(id, png, { endpoint = '/api/scenes' } = {}) {
  let res;
  try {
    res = await fetch(`${endpoint}/${encodeURIComponent(id)}/thumbnail`, { method: 'PUT', headers: { 'Content-Type': 'image/png' }, body: png });
  } catch (e) {
    throw new Error(`the upload failed: ${e.message || e}`);
  }
  const json = await res.json().catch(() => null);
  if (!res.ok) throw new Error(`the server refused the thumbnail: HTTP ${res.status}${json?.error ? ` (${json.error})` : ''}`);
  return json;
}

/** The link to open: the server's scene URL, the view state in the hash. */
export function shareLink(uploaded, state, base = location.href) {
  const u = new URL(uploaded.url, base);
  u.hash = encodeHash(state);
  return u.href;
}
