// The app's words for the render modes (web/render/render_modes.js lists them), and the
// modes a split screen may show beside the main pane.
export const BASELINES = ['ep', 'rp', 'sp', 'reference', 'dp-exact'];
export const MODE_LABELS = {
  dp: 'DP (normal maps)', 'dp-exact': 'DP exact (eq. 11)', sp: 'SP (squares)', rp: 'RP (rectangles)',
  ep: 'EP (elliptical splats)', reference: 'reference mesh', wireframe: 'debug: rectangles', ku: 'debug: ku',
  kv: 'debug: kv', mean: 'debug: mean curvature', gauss: 'debug: Gauss curvature', rho: 'debug: rho',
};

/** The label of a mode, or the mode itself where it has none. */
export const modeLabel = (mode) => MODE_LABELS[mode] ?? mode;
