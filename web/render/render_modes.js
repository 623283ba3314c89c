// The render modes, one list for the viewer, the render page and the CLI (no DOM, no
// three.js: node reads it too). DP modes draw the DPs with their normal maps (eq. 11 per
// pixel for dp-exact); the splat baselines draw the same samples as squares, rectangles or
// ellipses; reference draws the source surface; the debug views false-colour the DPs.
// The peers are other renderers drawing the same samples (bench/peers.js, the render page
// only): Spark's Gaussian splats and three.js Points.
export const DP_MODES = ['dp', 'dp-exact'];
export const SPLAT_MODES = ['sp', 'rp', 'ep'];
export const DEBUG_MODES = ['wireframe', 'ku', 'kv', 'mean', 'gauss', 'rho'];
export const MODES = [...DP_MODES, ...SPLAT_MODES, 'reference', ...DEBUG_MODES];
export const PEER_MODES = ['spark', 'points'];
