// Snapshots as PNG files: the view at 1×, 2× or 4× its size on screen (CSS pixels), or at
// a chosen width up to 8192 px, rendered off-screen in tiles where the GPU's limits are
// lower (Viewer.renderImage); with or without the overlay (each pane's mode, a caption);
// with the scene, the view and the build parameters as PNG text chunks (png_chunks.js).
// Also the 1200×630 thumbnail a shared link unfurls with.
import { addTextChunks } from '../../format/png_chunks.js';

export const SNAPSHOT_SCALES = [1, 2, 4];
export const MAX_SNAPSHOT_PX = 8192;
export const THUMBNAIL_SIZE = [1200, 630]; // the Open Graph picture (server/scene_thumbnail.js)

/**
 * The size of each pane's image: `scale` times the CSS size of the view, or `width` for
 * the whole image (panes side by side); no side over 8192 px (limited: true then).
 */
export function snapshotSize(viewer, { scale = 1, width = null } = {}) {
  const panes = viewer.stats().split ? 2 : 1;
  const p = viewer.panes[0];
  const cssW = Math.max(1, Math.round(p.width / viewer.pixelRatio)), cssH = Math.max(1, Math.round(p.height / viewer.pixelRatio));
  if (width !== null && !(Number.isInteger(width) && width >= 16 && width <= MAX_SNAPSHOT_PX)) {
    throw new Error(`a snapshot's width is a whole number of pixels from 16 to ${MAX_SNAPSHOT_PX}, not ${width}`);
  }
  let s = width !== null ? width / (panes * cssW) : scale;
  if (!(s > 0)) throw new Error(`a snapshot's scale is a positive number, not ${scale}`);
  const fit = Math.min(MAX_SNAPSHOT_PX / (panes * cssW), MAX_SNAPSHOT_PX / cssH);
  const limited = s > fit;
  if (limited) s = fit;
  return { width: Math.max(1, Math.floor(cssW * s)), height: Math.max(1, Math.floor(cssH * s)), panes, scale: s, limited };
}

async function encode(canvas, text) {
  const blob = await new Promise((resolve, reject) => canvas.toBlob((b) => (b ? resolve(b) : reject(new Error(`the browser could not encode a ${canvas.width}×${canvas.height} PNG`))), 'image/png'));
  return addTextChunks(new Uint8Array(await blob.arrayBuffer()), text);
}

// The overlay: each pane's mode in its corner, a caption above; sized with the image.
function drawOverlay(canvas, { labels, caption, scale }) {
  const ctx = canvas.getContext('2d');
  const px = (n) => Math.round(n * scale);
  ctx.font = `${px(13)}px system-ui, sans-serif`;
  ctx.textBaseline = 'top';
  const box = (text, x, y) => {
    const w = ctx.measureText(text).width;
    ctx.fillStyle = 'rgba(20, 22, 27, 0.75)';
    ctx.fillRect(x, y, w + px(12), px(21));
    ctx.fillStyle = '#e6e6e6';
    ctx.fillText(text, x + px(6), y + px(4));
  };
  const paneWidth = canvas.width / labels.length;
  if (labels.length > 1) labels.forEach((l, k) => box(l, k * paneWidth + px(10), canvas.height - px(31)));
  if (caption) box(caption, px(10), px(10));
}

/**
 * opts: { scale, width, overlay: false | { labels: [per pane], caption }, text: { keyword:
 * string } (the chunks), maxTile }. Resolves { bytes, width, height, tiles, limited }.
 */
export async function snapshotPNG(viewer, { scale = 1, width = null, overlay = false, text = {}, maxTile } = {}) {
  const size = snapshotSize(viewer, { scale, width });
  const image = await viewer.renderImage({ width: size.width, height: size.height, maxTile });
  if (overlay) drawOverlay(image.canvas, { ...overlay, scale: size.scale });
  const info = { width: image.canvas.width, height: image.canvas.height, scale: Number(size.scale.toFixed(4)), panes: size.panes, tiles: image.tiles, tile: image.tile, overlay: !!overlay };
  const bytes = await encode(image.canvas, { ...text, 'diffpoints:image': JSON.stringify(info) });
  return { bytes, ...info, limited: size.limited };
}

/** The share thumbnail: the main pane, 1200×630, no overlay. */
export async function thumbnailPNG(viewer, text = {}) {
  const [width, height] = THUMBNAIL_SIZE;
  const image = await viewer.renderImage({ width, height, panes: 'main' });
  return encode(image.canvas, text);
}
