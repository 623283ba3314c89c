// The error of an image against a reference render of the same view, as `diffpoints
// compare` measures it (cli/compare.js): over the union of the two silhouettes (pixels
// not the background colour), RGB mean squared error and PSNR with peak 255; and per
// pixel, the RMS error over R, G, B, shown as a heat map. Browser and node.

/**
 * img, ref: { width, height, data (RGBA) } of one size; background [r, g, b].
 * Returns { psnr (Infinity when equal), mse, union (pixels), error: Float32Array (per
 * pixel RMS error 0..255, NaN outside the union) }.
 */
export function pixelError(img, ref, background) {
  if (img.width !== ref.width || img.height !== ref.height) throw new Error(`sizes differ: ${img.width}x${img.height} vs ${ref.width}x${ref.height}`);
  const n = img.width * img.height, a = img.data, b = ref.data;
  const error = new Float32Array(n);
  const isBg = (d, i) => d[i] === background[0] && d[i + 1] === background[1] && d[i + 2] === background[2];
  let sse = 0, union = 0;
  for (let p = 0; p < n; p++) {
    const i = 4 * p;
    if (isBg(a, i) && isBg(b, i)) { error[p] = NaN; continue; }
    union++;
    let s = 0;
    for (let c = 0; c < 3; c++) s += (a[i + c] - b[i + c]) ** 2;
    sse += s;
    error[p] = Math.sqrt(s / 3);
  }
  const mse = union ? sse / (3 * union) : 0;
  return { psnr: mse === 0 ? Infinity : 10 * Math.log10((255 * 255) / mse), mse, union, error };
}

// black → purple → red → orange → pale yellow (perceptually ordered, like matplotlib's inferno)
const STOPS = [[0, 0, 0], [87, 16, 110], [188, 55, 84], [249, 142, 9], [252, 255, 164]];

/** The heat colour of an error e (0..255) on a scale whose top is `top` (and beyond). */
export function heatColor(e, top = 32) {
  const t = Math.min(1, Math.max(0, e / top)) * (STOPS.length - 1);
  const k = Math.min(STOPS.length - 2, Math.floor(t)), f = t - k;
  return STOPS[k].map((c, i) => Math.round(c + f * (STOPS[k + 1][i] - c)));
}
