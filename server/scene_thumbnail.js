// A shared scene's thumbnail, the picture a pasted link unfurls with (server/share_page.js):
//   PUT /api/scenes/<id>/thumbnail   body: a 1200×630 PNG → 201 (stored), 200 (one was
//                                    there already: a thumbnail is written once, like the
//                                    scene), 400/413/415 (refused), 404 (no such scene)
//   GET|HEAD /scenes/<id>.png        the thumbnail, or 404
// The PNG is checked whole before it is stored: its chunks and their CRCs
// (format/png_chunks.js), IHDR's fields, and its image data inflated to exactly the bytes
// its size and pixel format need — so nothing but a readable image is ever served.
import { inflateSync } from 'node:zlib';
import { PNGFormatError, imageHeader, readChunks } from '../format/png_chunks.js';
import { sendJson, sendText } from './respond.js';
import { refuse } from './scene_upload.js';
import { UploadRefusal, uploadBody } from './upload_body.js';

export const THUMBNAIL_WIDTH = 1200;
export const THUMBNAIL_HEIGHT = 630;
export const MAX_THUMBNAIL_BYTES = 2 << 20;

// channels of each PNG colour type, and its allowed bit depths (PNG spec §11.2.2)
const COLOR_TYPES = { 0: [1, [1, 2, 4, 8, 16]], 2: [3, [8, 16]], 3: [1, [1, 2, 4, 8]], 4: [2, [8, 16]], 6: [4, [8, 16]] };
// Adam7 passes: [x0, y0, dx, dy]
const ADAM7 = [[0, 0, 8, 8], [4, 0, 8, 8], [0, 4, 4, 8], [2, 0, 4, 4], [0, 2, 2, 4], [1, 0, 2, 2], [0, 1, 1, 2]];

/** Bytes of filtered image data a w×h image of that format inflates to (§7.2, §8.2). */
function filteredBytes(w, h, bitsPerPixel, interlace) {
  const rows = (pw, ph) => (pw && ph ? ph * (1 + Math.ceil((pw * bitsPerPixel) / 8)) : 0);
  if (!interlace) return rows(w, h);
  return ADAM7.reduce((s, [x0, y0, dx, dy]) => s + rows(Math.ceil((w - x0) / dx), Math.ceil((h - y0) / dy)), 0);
}

/**
 * Checks that `bytes` is a complete, readable PNG of the thumbnail's size; throws
 * PNGFormatError saying what is wrong.
 */
export function checkThumbnail(bytes) {
  const chunks = readChunks(bytes);
  const h = imageHeader(chunks);
  if (h.width !== THUMBNAIL_WIDTH || h.height !== THUMBNAIL_HEIGHT) {
    throw new PNGFormatError(`a thumbnail is ${THUMBNAIL_WIDTH}×${THUMBNAIL_HEIGHT} pixels, this PNG is ${h.width}×${h.height}`);
  }
  const format = COLOR_TYPES[h.colorType];
  if (!format || !format[1].includes(h.bitDepth)) throw new PNGFormatError(`colour type ${h.colorType} with bit depth ${h.bitDepth} is not a PNG pixel format`);
  if (h.compression !== 0 || h.filter !== 0 || h.interlace > 1) throw new PNGFormatError('unknown compression, filter or interlace method in IHDR');
  if (h.colorType === 3 && !chunks.some((c) => c.type === 'PLTE')) throw new PNGFormatError('a palette PNG without its PLTE chunk');
  const idat = chunks.filter((c) => c.type === 'IDAT');
  if (!idat.length) throw new PNGFormatError('the PNG has no image data (IDAT)');
  const expected = filteredBytes(h.width, h.height, format[0] * h.bitDepth, h.interlace);
  let pixels;
  try {
    pixels = inflateSync(Buffer.concat(idat.map((c) => c.data)), { maxOutputLength: expected + 1 });
  } catch (e) {
    throw new PNGFormatError(e.code === 'ERR_BUFFER_TOO_LARGE' ? 'the image data holds more than its size needs' : `the image data does not inflate (${e.code === 'Z_BUF_ERROR' ? 'it is cut short' : e.message})`);
  }
  if (pixels.length !== expected) throw new PNGFormatError(`the image data holds ${pixels.length} bytes, a ${h.width}×${h.height} image needs ${expected}`);
}

/** limits: the server's upload limits (server/upload_body.js), with a thumbnail's own size cap. */
export async function uploadThumbnail(req, res, store, id, limits) {
  const no = (status, error, headers) => refuse(req, res, status, error, headers, MAX_THUMBNAIL_BYTES);
  const type = String(req.headers['content-type'] ?? '').split(';')[0].trim().toLowerCase();
  if (type !== 'image/png') return no(415, `a thumbnail is sent as image/png, not '${type || 'nothing'}'`);
  if (Number(req.headers['content-length']) > MAX_THUMBNAIL_BYTES) return no(413, `the thumbnail exceeds the limit of ${MAX_THUMBNAIL_BYTES} bytes`);
  const parts = [];
  const held = { bytes: 0 };
  try {
    for await (const chunk of uploadBody(req, { ...limits, maxBytes: MAX_THUMBNAIL_BYTES }, held)) parts.push(chunk);
  } catch (e) {
    if (req.destroyed && !req.complete) return; // the client went away: nobody to answer
    if (e instanceof UploadRefusal) return no(e.status, e.status === 413 ? `the thumbnail exceeds the limit of ${MAX_THUMBNAIL_BYTES} bytes` : e.message, e.headers);
    throw e;
  } finally {
    limits.budget.give(held.bytes);
  }
  const bytes = Buffer.concat(parts);
  if (!(await store.stat(id))) return sendJson(res, 404, { error: 'no such scene' });
  try {
    checkThumbnail(bytes);
  } catch (e) {
    if (e instanceof PNGFormatError) return no(400, e.message);
    throw e;
  }
  const { created } = await store.putThumbnail(id, bytes);
  const url = `/scenes/${id}.png`;
  sendJson(res, created ? 201 : 200, { id, thumbnail: url }, { Location: url });
}

export async function downloadThumbnail(req, res, store, id) {
  const bytes = await store.getThumbnail(id);
  if (!bytes) return sendText(res, 404, 'no thumbnail for this scene\n');
  res.writeHead(200, {
    'Content-Type': 'image/png',
    'Content-Length': bytes.length,
    // written once, never replaced: as immutable as the scene
    'Cache-Control': 'public, max-age=31536000, immutable',
    ETag: `"${id}-png"`,
  });
  res.end(req.method === 'HEAD' ? undefined : bytes);
}
