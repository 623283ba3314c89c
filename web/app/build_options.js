// The build parameters the app starts with, what the core is given for them (also used
// by the tests, to know what a model builds into), and what a .dp file says it was built
// with.
import { FLAG_SIZED_RECORDS } from '../../format/dp_constants.js';

// fit: rectangles shrunk to what they cover (fit_extents.h), on in the app for the image.
// compress: the entropy-coded encoding (docs/FORMAT.md "Compressed chunk") instead of packed,
// on in the app: what it builds is what it shares (60% less than packed on the teapot).
export const DEFAULT_BUILD = { eps: 0.02, delta: 0, grid: 70, curvature: 'quadric', simplify: true, fit: true, compress: true };

/**
 * Panel values → the core's build options (delta 0: the core's own default). levels -1: a
 * simplified mesh of more than 2^18 vertices is built as a hierarchy in tiles and drawn by
 * level of detail, a smaller one flat (wasm/src/build_pipeline.h, kLevelsBySize).
 */
export function coreOptions(b = DEFAULT_BUILD) {
  const o = { eps: b.eps, grid: b.grid, curvature: b.curvature, simplify: !!b.simplify, fit: !!b.fit, levels: b.simplify ? -1 : 1 };
  if (b.compress) o.compress = true;
  if (b.delta > 0) o.delta = b.delta;
  return o;
}

/** The panel's build values a .dp file's header says it was built with (a file made elsewhere). */
export function buildValuesOf(header) {
  const b = { eps: Number(header.eps.toPrecision(6)), simplify: header.dpCount < header.sampleCount };
  if (header.source === 'parametric') {
    b.grid = header.grid;
    b.fit = (header.flags & FLAG_SIZED_RECORDS) !== 0; // only fitted parametric files store sizes
  }
  return b;
}
