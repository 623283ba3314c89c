// GET /?scene=<id>: the app's page with Open Graph and Twitter card tags naming the shared
// scene (its DP count from the stored file's header, the thumbnail as og:image where one
// was uploaded), so a link pasted into a chat app unfurls with a title and a picture. The
// page itself is web/index.html unchanged otherwise: the app then streams the scene.
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { DPFileDecoder } from '../format/dp_file_decoder.js';
import { THUMBNAIL_HEIGHT, THUMBNAIL_WIDTH } from './scene_thumbnail.js';

const INDEX = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', 'web', 'index.html');

const escape = (s) => String(s).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
const fmt = (n) => Number(n).toLocaleString('en-US');

/** The scene's .dp header, read from the store's first bytes of it. */
async function sceneHeader(store, id, size) {
  const decoder = new DPFileDecoder({ totalBytes: size });
  const body = await store.open(id, { start: 0, end: size - 1 });
  try {
    for await (const chunk of body) {
      decoder.feed(chunk);
      if (decoder.header) return decoder.header;
    }
  } finally {
    body.destroy?.();
  }
  return null;
}

// The absolute origin links in the tags need (chat apps fetch og:image by absolute URL):
// from the Host header where it is a plain host[:port], https behind a proxy that says so.
function originOf(req) {
  const host = req.headers.host ?? '';
  if (!/^([A-Za-z0-9.-]+|\[[0-9A-Fa-f:.]+\])(:\d{1,5})?$/.test(host)) return '';
  return `${req.headers['x-forwarded-proto'] === 'https' ? 'https' : 'http'}://${host}`;
}

/** The meta tags for a stored scene: [[attribute, name, content], …]. */
export function shareTags({ id, header, size, hasThumbnail, origin }) {
  const title = `diffpoints: a shared scene of ${fmt(header.dpCount)} differential points`;
  const from = header.source === 'parametric' ? `${header.grid}×${header.grid} samples a patch` : `${fmt(header.sampleCount)} mesh samples`;
  const description = `${fmt(header.dpCount)} DPs from ${from}, ${(size / 1024).toFixed(1)} KB. Open it to orbit it and compare the render modes.`;
  const tags = [
    ['property', 'og:type', 'website'],
    ['property', 'og:site_name', 'diffpoints'],
    ['property', 'og:title', title],
    ['property', 'og:description', description],
    ['property', 'og:url', `${origin}/?scene=${id}`],
    ['name', 'twitter:title', title],
    ['name', 'twitter:description', description],
    ['name', 'diffpoints:dp-count', String(header.dpCount)],
  ];
  if (hasThumbnail) {
    const image = `${origin}/scenes/${id}.png`;
    tags.push(
      ['property', 'og:image', image], ['property', 'og:image:type', 'image/png'],
      ['property', 'og:image:width', String(THUMBNAIL_WIDTH)], ['property', 'og:image:height', String(THUMBNAIL_HEIGHT)],
      ['property', 'og:image:alt', title],
      ['name', 'twitter:card', 'summary_large_image'], ['name', 'twitter:image', image],
    );
  } else tags.push(['name', 'twitter:card', 'summary']);
  return { title, tags };
}

/** Answers the page for a shared scene; the plain page (404) where the store has no such scene. */
export async function sharePage(req, res, store, id) {
  let html = await readFile(INDEX, 'utf8');
  const info = await store.stat(id);
  const header = info && (await sceneHeader(store, id, info.size));
  if (header) {
    const hasThumbnail = !!(await store.getThumbnail(id));
    const { title, tags } = shareTags({ id, header, size: info.size, hasThumbnail, origin: originOf(req) });
    const meta = tags.map(([attr, name, content]) => `\n  <meta ${attr}="${escape(name)}" content="${escape(content)}">`).join('');
    html = html.replace(/<title>[^<]*<\/title>/, `<title>${escape(title)}</title>${meta}`);
  }
  const body = Buffer.from(html);
  res.writeHead(header ? 200 : 404, { 'Content-Type': 'text/html; charset=utf-8', 'Content-Length': body.length, 'Cache-Control': 'no-cache' });
  res.end(req.method === 'HEAD' ? undefined : body);
}
