// How many device pixels a pane's canvas gets per CSS pixel. The canvases follow the
// device pixel ratio up to 2, and to at most ~2.1 Mpx in all (1920×1080): a phone at DPR 3
// or a large high-DPI screen would otherwise ask 4–9× the fragments of its CSS size, which
// software GL (SwiftShader) and phone GPUs cannot keep interactive.
export const MAX_PIXEL_RATIO = 2;
export const MAX_CANVAS_PIXELS = 1920 * 1080;

/** The pixel ratio for panes of w×h CSS pixels (n of them) at device ratio dpr. */
export function canvasPixelRatio(dpr, w, h, n = 1) {
  const budget = Math.sqrt(MAX_CANVAS_PIXELS / Math.max(1, n * w * h));
  return Math.max(Math.min(1, dpr || 1), Math.min(dpr || 1, MAX_PIXEL_RATIO, budget));
}
