// `diffpoints compare <image.png> <reference.png> [--background r,g,b] [--json]`
// Image quality against a reference render of the same size and view:
//   psnr   over the union of the two silhouettes (pixels not the background colour),
//          RGB mean squared error, peak 255
//   ssim   mean SSIM (luma, 11×11 Gaussian window, σ 1.5, K1 0.01, K2 0.03) over the same union
//   holes  pixels inside the reference silhouette left as background in the image;
//          interiorHoles: those more than 2 pixels from the reference silhouette's border
//   extra  pixels drawn in the image outside the reference silhouette
import { readFile } from 'node:fs/promises';
import { parseArgs } from 'node:util';
import { UsageError } from './args.js';
import { pixelError } from '../web/render/image_error.js';

export const compareUsage = 'diffpoints compare <image.png> <reference.png> [--background r,g,b] [--json]';

async function readPNG(file) {
  const { PNG } = await import('pngjs');
  let bytes;
  try { bytes = await readFile(file); } catch { throw new Error(`${file}: cannot read (no such file)`); }
  try { return PNG.sync.read(bytes); } catch (e) { throw new Error(`${file}: not a PNG (${e.message})`); }
}

function foreground(img, bg) {
  const n = img.width * img.height;
  const m = new Uint8Array(n);
  const d = img.data;
  for (let i = 0; i < n; i++) {
    m[i] = d[4 * i] !== bg[0] || d[4 * i + 1] !== bg[1] || d[4 * i + 2] !== bg[2] ? 1 : 0;
  }
  return m;
}

function luma(img) {
  const n = img.width * img.height, y = new Float64Array(n), d = img.data;
  for (let i = 0; i < n; i++) y[i] = 0.299 * d[4 * i] + 0.587 * d[4 * i + 1] + 0.114 * d[4 * i + 2];
  return y;
}

// Separable Gaussian blur (window 11, sigma 1.5), edges clamped.
function blur(src, w, h) {
  const R = 5, k = [];
  let s = 0;
  for (let i = -R; i <= R; i++) { const v = Math.exp(-(i * i) / (2 * 1.5 * 1.5)); k.push(v); s += v; }
  for (let i = 0; i < k.length; i++) k[i] /= s;
  const tmp = new Float64Array(w * h), out = new Float64Array(w * h);
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      let acc = 0;
      for (let i = -R; i <= R; i++) acc += k[i + R] * src[y * w + Math.min(w - 1, Math.max(0, x + i))];
      tmp[y * w + x] = acc;
    }
  }
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      let acc = 0;
      for (let i = -R; i <= R; i++) acc += k[i + R] * tmp[Math.min(h - 1, Math.max(0, y + i)) * w + x];
      out[y * w + x] = acc;
    }
  }
  return out;
}

/** Compares two decoded images ({width, height, data RGBA}); see the header comment. */
export function compareImages(img, ref, { background = [0, 0, 0] } = {}) {
  if (img.width !== ref.width || img.height !== ref.height) {
    throw new Error(`sizes differ: ${img.width}x${img.height} vs ${ref.width}x${ref.height}`);
  }
  const w = img.width, h = img.height, n = w * h;
  const fa = foreground(img, background), fb = foreground(ref, background);
  let union = 0, holes = 0, interiorHoles = 0, extra = 0, refPixels = 0, imgPixels = 0;
  for (let i = 0; i < n; i++) {
    refPixels += fb[i];
    imgPixels += fa[i];
    if (!(fa[i] || fb[i])) continue;
    union++;
    if (fb[i] && !fa[i]) {
      holes++;
      const x = i % w, y = (i - x) / w;
      let inside = true;
      for (let dy = -2; dy <= 2 && inside; dy++) {
        for (let dx = -2; dx <= 2; dx++) {
          const xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h || !fb[yy * w + xx]) { inside = false; break; }
        }
      }
      if (inside) interiorHoles++;
    }
    if (fa[i] && !fb[i]) extra++;
  }
  const { psnr, mse } = pixelError(img, ref, background); // the app's difference view measures the same
  // SSIM
  const x = luma(img), y = luma(ref);
  const xx = new Float64Array(n), yy = new Float64Array(n), xy = new Float64Array(n);
  for (let i = 0; i < n; i++) { xx[i] = x[i] * x[i]; yy[i] = y[i] * y[i]; xy[i] = x[i] * y[i]; }
  const mx = blur(x, w, h), my = blur(y, w, h), sxx = blur(xx, w, h), syy = blur(yy, w, h), sxy = blur(xy, w, h);
  const C1 = (0.01 * 255) ** 2, C2 = (0.03 * 255) ** 2;
  let ssimSum = 0;
  for (let i = 0; i < n; i++) {
    if (!(fa[i] || fb[i])) continue;
    const vx = sxx[i] - mx[i] * mx[i], vy = syy[i] - my[i] * my[i], cxy = sxy[i] - mx[i] * my[i];
    ssimSum += ((2 * mx[i] * my[i] + C1) * (2 * cxy + C2)) / ((mx[i] * mx[i] + my[i] * my[i] + C1) * (vx + vy + C2));
  }
  return {
    psnr, ssim: union ? ssimSum / union : 1, mse, holes, interiorHoles, extra,
    unionPixels: union, imagePixels: imgPixels, referencePixels: refPixels, width: w, height: h,
  };
}

export function parseBackground(text) {
  if (text === undefined) return [0, 0, 0];
  const p = text.split(',').map(Number);
  if (p.length !== 3 || p.some((v) => !Number.isInteger(v) || v < 0 || v > 255)) {
    throw new UsageError(`--background needs r,g,b in 0..255, got '${text}'`);
  }
  return p;
}

export async function compareCommand(argv) {
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: { background: { type: 'string' }, json: { type: 'boolean', default: false } },
  });
  if (positionals.length !== 2) throw new UsageError(compareUsage);
  const background = parseBackground(values.background);
  const [a, b] = await Promise.all(positionals.map(readPNG));
  const r = compareImages(a, b, { background });
  const report = { image: positionals[0], reference: positionals[1], ...r, psnr: Number.isFinite(r.psnr) ? r.psnr : 'inf' };
  if (values.json) process.stdout.write(JSON.stringify(report) + '\n');
  else {
    const ps = Number.isFinite(r.psnr) ? r.psnr.toFixed(2) : 'inf';
    process.stdout.write(`PSNR ${ps} dB, SSIM ${r.ssim.toFixed(4)}, holes ${r.holes} (interior ${r.interiorHoles}), extra ${r.extra}, union ${r.unionPixels} px\n`);
  }
}
