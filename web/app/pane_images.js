// Pictures of the panes: what they show now, side by side, and the view rendered
// off-screen at any size, in tiles.
import { clipPlanes } from './orbit_camera.js';
import { modeLabel } from './mode_labels.js';

/** A canvas holding what the panes show, side by side. */
export function panesSideBySide(panes) {
  const out = document.createElement('canvas');
  out.width = panes.reduce((s, p) => s + p.canvas.width, 0);
  out.height = Math.max(...panes.map((p) => p.canvas.height));
  const ctx = out.getContext('2d');
  let x = 0;
  for (const p of panes) {
    ctx.drawImage(p.canvas, x, 0);
    x += p.canvas.width;
  }
  return out;
}

/**
 * Renders jobs [{ pane, mode }] side by side, each at width×height pixels (the camera's
 * aspect follows), in tiles of at most `maxTile` pixels a side and never more than the
 * GPU's render-buffer, texture and viewport limits, each tile a view offset of the full
 * frustum (so the tiles join exactly). The panes' canvases serve as the tiles' drawing
 * buffers and are given back, redrawn with their own drawables from `camera`, before
 * anything is shown, and redraw() asks for a frame. build(pane, target, mode) → drawable
 * (drawables.js), target { width, height, renderer }; sphere: the scene's bounding sphere,
 * for the clip planes. Resolves { canvas (2D), tiles, tile }.
 */
export async function renderTiles(jobs, { width, height, maxTile = 4096, camera, sphere, background, build, redraw }) {
  const panes = [...new Set(jobs.map((j) => j.pane))];
  const gl = jobs[0].pane.gl;
  const limit = Math.min(gl.getParameter(gl.MAX_RENDERBUFFER_SIZE), gl.getParameter(gl.MAX_TEXTURE_SIZE), ...gl.getParameter(gl.MAX_VIEWPORT_DIMS));
  const tile = Math.max(16, Math.min(maxTile, limit));
  const tw = Math.min(tile, width), th = Math.min(tile, height);
  // every tile is tw×th (the last ones reach past the image's edge), so one drawable a pane serves them all
  const drawables = [];
  for (const { pane: p, mode } of jobs) {
    const d = await build(p, { width: tw, height: th, renderer: p.renderer }, mode);
    if (!d.draw) {
      for (const x of drawables) x.dispose?.();
      throw new Error(d.note || `${modeLabel(mode)}: nothing to draw yet`);
    }
    drawables.push(d);
  }
  const out = document.createElement('canvas');
  out.width = width * jobs.length;
  out.height = height;
  const ctx = out.getContext('2d');
  const view = camera.clone();
  view.aspect = width / height;
  clipPlanes(view, sphere);
  let tiles = 0;
  try {
    jobs.forEach(({ pane: p }, k) => {
      const r = p.renderer;
      r.setSize(tw, th, false);
      if (p.gl.drawingBufferWidth !== tw || p.gl.drawingBufferHeight !== th) {
        throw new Error(`the browser gave a ${p.gl.drawingBufferWidth}×${p.gl.drawingBufferHeight} drawing buffer for a ${tw}×${th} tile`);
      }
      r.setRenderTarget(null);
      r.setClearColor(background, 1);
      for (let y = 0; y < height; y += th) {
        for (let x = 0; x < width; x += tw) {
          view.setViewOffset(width, height, x, y, tw, th);
          drawables[k].draw(r, view);
          ctx.drawImage(p.canvas, 0, 0, Math.min(tw, width - x), Math.min(th, height - y), k * width + x, y, Math.min(tw, width - x), Math.min(th, height - y));
          tiles++;
        }
      }
    });
  } finally {
    for (const d of drawables) d.dispose?.();
    for (const p of panes) {
      p.renderer.setSize(p.width, p.height, false);
      if (p.drawable?.draw) p.drawable.draw(p.renderer, camera);
      else p.renderer.clear(true, true, false);
    }
    redraw();
  }
  return { canvas: out, tiles, tile: [tw, th] };
}
