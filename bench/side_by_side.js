// The side-by-side figure of bench/paper.js (the paper's Fig. 10 shows "selected areas"):
// panels of whole frames at half size over the same crop enlarged, each labelled.

// A 5×7 bitmap font for the label strips.
const GLYPHS = {
  A: '01110 10001 10001 11111 10001 10001 10001', B: '11110 10001 10001 11110 10001 10001 11110',
  C: '01111 10000 10000 10000 10000 10000 01111', D: '11110 10001 10001 10001 10001 10001 11110',
  E: '11111 10000 10000 11110 10000 10000 11111', F: '11111 10000 10000 11110 10000 10000 10000',
  I: '01110 00100 00100 00100 00100 00100 01110', K: '10001 10010 10100 11000 10100 10010 10001', M: '10001 11011 10101 10101 10001 10001 10001',
  N: '10001 11001 10101 10011 10001 10001 10001', O: '01110 10001 10001 10001 10001 10001 01110', P: '11110 10001 10001 11110 10000 10000 10000',
  R: '11110 10001 10001 11110 10100 10010 10001', S: '01111 10000 10000 01110 00001 00001 11110',
  T: '11111 00100 00100 00100 00100 00100 00100', G: '01111 10000 10000 10011 10001 10001 01111',
  L: '10000 10000 10000 10000 10000 10000 11111', U: '10001 10001 10001 10001 10001 10001 01110', X: '10001 10001 01010 00100 01010 10001 10001',
  0: '01110 10001 10011 10101 11001 10001 01110', 1: '00100 01100 00100 00100 00100 00100 01110',
  2: '01110 10001 00001 00010 00100 01000 11111', 3: '11110 00001 00001 01110 00001 00001 11110',
  4: '00010 00110 01010 10010 11111 00010 00010', 5: '11111 10000 11110 00001 00001 10001 01110',
  6: '00110 01000 10000 11110 10001 10001 01110', 7: '11111 00001 00010 00100 01000 01000 01000',
  8: '01110 10001 10001 01110 10001 10001 01110', 9: '01110 10001 10001 01111 00001 00010 01100',
  '.': '00000 00000 00000 00000 00000 01100 01100', '-': '00000 00000 00000 11111 00000 00000 00000',
  ' ': '00000 00000 00000 00000 00000 00000 00000',
};

/** Draws `text` (upper case, digits, . -) into img at (x, y), `scale` pixels a font pixel. */
export function drawText(img, text, x, y, scale = 2, color = [255, 255, 255]) {
  let cx = x;
  for (const ch of text.toUpperCase()) {
    const g = (GLYPHS[ch] ?? GLYPHS[' ']).split(' ');
    for (let r = 0; r < 7; r++) {
      for (let c = 0; c < 5; c++) {
        if (g[r][c] !== '1') continue;
        for (let dy = 0; dy < scale; dy++) {
          for (let dx = 0; dx < scale; dx++) {
            const px = cx + c * scale + dx, py = y + r * scale + dy;
            if (px < 0 || py < 0 || px >= img.width || py >= img.height) continue;
            const o = 4 * (py * img.width + px);
            img.data[o] = color[0]; img.data[o + 1] = color[1]; img.data[o + 2] = color[2]; img.data[o + 3] = 255;
          }
        }
      }
    }
    cx += 6 * scale;
  }
}

/** Copies src's rectangle (sx, sy, sw, sh) into dst at (dx, dy), scaled by `f` (box filter below 1, nearest above). */
function blit(dst, src, [sx, sy, sw, sh], dx, dy, f) {
  const ow = Math.round(sw * f), oh = Math.round(sh * f);
  for (let y = 0; y < oh; y++) {
    for (let x = 0; x < ow; x++) {
      const acc = [0, 0, 0];
      let n = 0;
      const x0 = sx + Math.floor(x / f), y0 = sy + Math.floor(y / f);
      const k = f < 1 ? Math.round(1 / f) : 1;
      for (let j = 0; j < k; j++) {
        for (let i = 0; i < k; i++) {
          const xx = Math.min(src.width - 1, x0 + i), yy = Math.min(src.height - 1, y0 + j);
          const o = 4 * (yy * src.width + xx);
          acc[0] += src.data[o]; acc[1] += src.data[o + 1]; acc[2] += src.data[o + 2]; n++;
        }
      }
      const o = 4 * ((dy + y) * dst.width + dx + x);
      dst.data[o] = acc[0] / n; dst.data[o + 1] = acc[1] / n; dst.data[o + 2] = acc[2] / n; dst.data[o + 3] = 255;
    }
  }
}

function outline(img, x, y, w, h, color = [255, 200, 0]) {
  const put = (px, py) => {
    if (px < 0 || py < 0 || px >= img.width || py >= img.height) return;
    const o = 4 * (py * img.width + px);
    img.data[o] = color[0]; img.data[o + 1] = color[1]; img.data[o + 2] = color[2]; img.data[o + 3] = 255;
  };
  for (let i = 0; i < w; i++) { put(x + i, y); put(x + i, y + h - 1); }
  for (let j = 0; j < h; j++) { put(x, y + j); put(x + w - 1, y + j); }
}

/**
 * The side-by-side figure: panels = [{ label, image {width, height, data} }], all the same
 * size; crop = [x, y, w, h] in frame pixels. Returns { width, height, data }.
 */
export function sideBySide(panels, crop) {
  const { width: W, height: H } = panels[0].image;
  const pw = W >> 1, ph = H >> 1, strip = 20, gap = 4;
  const zoom = Math.min(pw / crop[2], ph / crop[3]);
  const font = pw >= 300 ? 2 : 1;
  const out = { width: panels.length * (pw + gap) - gap, height: 2 * (strip + ph) + gap };
  out.data = Buffer.alloc(out.width * out.height * 4);
  for (let i = 3; i < out.data.length; i += 4) out.data[i] = 255;
  panels.forEach((p, k) => {
    const x = k * (pw + gap);
    drawText(out, p.label, x + 4, 3, font);
    blit(out, p.image, [0, 0, W, H], x, strip, 0.5);
    if (k === 0) outline(out, x + (crop[0] >> 1), strip + (crop[1] >> 1), crop[2] >> 1, crop[3] >> 1);
    drawText(out, `${p.label} ${Math.round(zoom)}X`, x + 4, strip + ph + gap + 3, font, [255, 200, 0]);
    blit(out, p.image, crop, x, 2 * strip + ph + gap, zoom);
  });
  return out;
}

/** The crop shown enlarged: the (W/4 × H/4) window, inside the reference's silhouette box, */
/** where DP, DP-fit and EP together differ most from the reference (squared RGB error). */
export function pickCrop(ref, images) {
  const { width: W, height: H } = ref;
  const cw = W >> 2, ch = H >> 2;
  const err = new Float64Array((W + 1) * (H + 1)); // summed-area table
  for (let y = 0; y < H; y++) {
    let row = 0;
    for (let x = 0; x < W; x++) {
      const o = 4 * (y * W + x);
      for (const im of images) for (let c = 0; c < 3; c++) { const e = im.data[o + c] - ref.data[o + c]; row += e * e; }
      err[(y + 1) * (W + 1) + x + 1] = err[y * (W + 1) + x + 1] + row;
    }
  }
  let best = [0, 0], bestSum = -1;
  for (let y = 0; y + ch <= H; y += 4) {
    for (let x = 0; x + cw <= W; x += 4) {
      const s = err[(y + ch) * (W + 1) + x + cw] - err[y * (W + 1) + x + cw] - err[(y + ch) * (W + 1) + x] + err[y * (W + 1) + x];
      if (s > bestSum) { bestSum = s; best = [x, y]; }
    }
  }
  return [best[0], best[1], cw, ch];
}

