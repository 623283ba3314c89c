// The build parameters the app starts with and what the core is given for them (also
// used by the tests, to know what a model builds into).
// fit: rectangles shrunk to what they cover (fit_extents.h), on in the app for the image.
// compress: the entropy-coded encoding (docs/FORMAT.md "Compressed chunk") instead of packed.
export const DEFAULT_BUILD = { eps: 0.02, delta: 0, grid: 70, curvature: 'quadric', simplify: true, fit: true, compress: false };

/** Panel values → the core's build options (delta 0: the core's own default). */
export function coreOptions(b = DEFAULT_BUILD) {
  const o = { eps: b.eps, grid: b.grid, curvature: b.curvature, simplify: !!b.simplify, fit: !!b.fit };
  if (b.compress) o.compress = true;
  if (b.delta > 0) o.delta = b.delta;
  return o;
}
