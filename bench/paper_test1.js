#!/usr/bin/env node
// The paper's Test 1 (Kalaiah & Varshney 2003, Table II and Fig. 10) on the teapot: DPs
// against the splat baselines SP, RP, EP at the same number of primitives (156,800).
//
//   node bench/paper_test1.js [model.bpt] [--size WxH] [--frames N] [--rounds R] [--out DIR] [--json|--markdown]
//
// 1. Builds the teapot (default public/models/teapot.bpt, grid 70 = 156,800 samples) with
//    the CLI (bin/diffpoints.js) into DIR (default bench/out, ignored by git):
//      test1_dp.dp          --no-simplify          the paper's rectangles, one DP a sample
//      test1_dp_fit.dp      --no-simplify --fit    each rectangle shrunk to what it must cover
//      test1_simp.dp        (default build)        simplified, fewer primitives
//      test1_simp_fit.dp    --fit                  simplified, then fitted
//    SP, RP and EP are drawn from the samples of test1_dp.dp (the same 156,800 points).
// 2. In one headless-Chromium run (cli/render.js: startStaticServer, openRenderPage,
//    renderInPage) renders, at --size (800x600) with up z and double-sided, the reference
//    from the patches and each row once (frames 0), and scores it against the reference
//    with cli/compare.js (PSNR, SSIM, holes, interior holes). Then it prepares every row
//    again through the page's bench API (as bench/render_bench.js does) and times them in
//    --rounds interleaved rounds of --frames frames each, so every row sees the same
//    machine load: the median wall time of a frame over all rounds × frames, and the median
//    over rounds of the GPU-process CPU time a frame (Linux; where SwiftShader runs).
// 3. Bytes: DP rows, the .dp file as written. Splat rows: 32 bytes a splat, the paper's own
//    figure (Table II, Test 1: 4.90 MB for 156,800 splats with its MB of 1,024,000 bytes —
//    its encoded DP size, 1.99 MB = 13 B × 156,800, uses the same unit); the paper does not
//    itemise it; it fits position, normal and radius at float32 (28 B) and 4 colour bytes. The table also gives a
//    quantised splat size for comparison with the packed .dp: 10 B (position 3 × u16 in the
//    bounding box, octahedral normal u16, radius u16; colours per group as in the .dp).
// 4. Prints a markdown table and which targets are met (DP PSNR >= EP + 3 dB; no holes;
//    DP frame time <= 1.5 × EP's), writes DIR/test1_<row>.png, DIR/test1_reference.png,
//    DIR/test1_side_by_side.png and DIR/test1.json. The side-by-side image has two rows of
//    six panels, left to right: reference | DP | DP-fit | EP | RP | SP; the top row the whole
//    frames at half size, the bottom row a 2× enlargement of the crop outlined in the
//    reference panel above (Fig. 10 shows such "selected areas"); a label strip over each
//    panel names it (5×7 pixel font) with its PSNR.
import { execFileSync } from 'node:child_process';
import { mkdirSync, statSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { parseArgs } from 'node:util';
import { startStaticServer, openRenderPage, renderInPage, parseSize, writePNG } from '../cli/render.js';
import { compareImages } from '../cli/compare.js';
import { gpuProcessCpuMs } from './gpu_process_time.js';
import { markdownTable } from './markdown_table.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

/** Bytes a splat as the paper's Table II counts them (see the header comment). */
export const SPLAT_BYTES_PAPER = 32;
/** Bytes a splat quantised like the packed .dp (position 6, normal 2, radius 2). */
export const SPLAT_BYTES_QUANTISED = 10;

// ---- a tiny 5×7 bitmap font for the label strip ----
const GLYPHS = {
  A: '01110 10001 10001 11111 10001 10001 10001', B: '11110 10001 10001 11110 10001 10001 11110',
  C: '01111 10000 10000 10000 10000 10000 01111', D: '11110 10001 10001 10001 10001 10001 11110',
  E: '11111 10000 10000 11110 10000 10000 11111', F: '11111 10000 10000 11110 10000 10000 10000',
  I: '01110 00100 00100 00100 00100 00100 01110', M: '10001 11011 10101 10101 10001 10001 10001',
  N: '10001 11001 10101 10011 10001 10001 10001', P: '11110 10001 10001 11110 10000 10000 10000',
  R: '11110 10001 10001 11110 10100 10010 10001', S: '01111 10000 10000 01110 00001 00001 11110',
  T: '11111 00100 00100 00100 00100 00100 00100', X: '10001 10001 01010 00100 01010 10001 10001',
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

function buildDP(model, file, flags) {
  const out = execFileSync(process.execPath, [path.join(ROOT, 'bin/diffpoints.js'), 'build', model, '-o', file, ...flags, '--json'],
    { encoding: 'utf8', maxBuffer: 1 << 24 });
  const report = JSON.parse(out.trim().split('\n').pop());
  return { ...report, fileBytes: statSync(file).size };
}

const med = (a) => { const s = [...a].sort((x, y) => x - y); return s.length ? s[s.length >> 1] : null; };

async function main() {
  const { values, positionals } = parseArgs({
    allowPositionals: true,
    options: {
      size: { type: 'string', default: '800x600' },
      frames: { type: 'string', default: '5' },
      rounds: { type: 'string', default: '3' },
      out: { type: 'string', default: path.join(ROOT, 'bench/out') },
      json: { type: 'boolean', default: false },
      markdown: { type: 'boolean', default: false },
    },
  });
  const usage = 'usage: node bench/paper_test1.js [model.bpt] [--size WxH] [--frames N] [--rounds R] [--out DIR] [--json|--markdown]\n';
  if (positionals.length > 1) { process.stderr.write(usage); process.exit(2); }
  const model = path.resolve(positionals[0] ?? path.join(ROOT, 'public/models/teapot.bpt'));
  const [width, height] = parseSize(values.size);
  const frames = Number(values.frames), rounds = Number(values.rounds);
  if (!(Number.isInteger(frames) && frames >= 1) || !(Number.isInteger(rounds) && rounds >= 1)) {
    process.stderr.write('--frames and --rounds need integers >= 1\n' + usage); process.exit(2);
  }
  const outDir = path.resolve(values.out);
  mkdirSync(outDir, { recursive: true });
  const log = (s) => process.stderr.write(s + '\n');

  // 1. builds
  const builds = {
    dp: { file: 'test1_dp.dp', flags: ['--no-simplify'] },
    dpFit: { file: 'test1_dp_fit.dp', flags: ['--no-simplify', '--fit'] },
    simp: { file: 'test1_simp.dp', flags: [] },
    simpFit: { file: 'test1_simp_fit.dp', flags: ['--fit'] },
  };
  for (const [k, b] of Object.entries(builds)) {
    b.path = path.join(outDir, b.file);
    const t0 = Date.now();
    b.report = buildDP(model, b.path, b.flags);
    log(`build ${b.file} (${b.flags.join(' ') || 'default'}): ${b.report.dps} DPs, ${b.report.fileBytes} bytes, ${((Date.now() - t0) / 1000).toFixed(1)} s`);
    if (k === 'dp' && b.report.dps !== b.report.samples) throw new Error('--no-simplify did not keep every sample');
  }

  // the rows, in the order they are prepared (same .dp adjacent: the page caches one scene)
  const rows = [
    { key: 'dp', label: 'DP', src: 'dp', mode: 'dp', what: '`--no-simplify`, the paper\'s rectangles' },
    { key: 'ep', label: 'EP', src: 'dp', mode: 'ep', what: 'elliptical splats, 3 passes, blended' },
    { key: 'rp', label: 'RP', src: 'dp', mode: 'rp', what: 'rectangle splats' },
    { key: 'sp', label: 'SP', src: 'dp', mode: 'sp', what: 'square splats' },
    { key: 'dpFit', label: 'DP-fit', src: 'dpFit', mode: 'dp', what: '`--no-simplify --fit`' },
    { key: 'simp', label: 'DP simplified', src: 'simp', mode: 'dp', what: 'default build' },
    { key: 'simpFit', label: 'DP-fit simplified', src: 'simpFit', mode: 'dp', what: '`--fit`' },
  ];
  const extra = {};
  for (const [k, b] of Object.entries(builds)) extra[`/__input/${k}/scene.dp`] = b.path;
  extra[`/__input/model/${path.basename(model)}`] = model;
  const base = { width, height, up: 'z', doubleSided: true };
  const paramsOf = (r) => ({ ...base, mode: r.mode, src: `/__input/${r.src}/scene.dp` });

  // 2. one browser: images, then interleaved timing
  const server = await startStaticServer(extra);
  let browser, ref;
  const rootPid = process.platform === 'linux' ? process.pid : undefined; // Chromium runs below this process
  try {
    const opened = await openRenderPage(server.url);
    browser = opened.browser;
    const { page, errors } = opened;
    const t0 = Date.now();
    const refRes = await renderInPage(page, {
      ...base, mode: 'reference', src: '/__input/dp/scene.dp', frames: 0,
      model: `/__input/model/${encodeURIComponent(path.basename(model))}`, modelName: path.basename(model),
    }, errors);
    ref = { width, height, data: refRes.rgba };
    await writePNG(path.join(outDir, 'test1_reference.png'), width, height, ref.data);
    for (const r of rows) {
      const res = await renderInPage(page, { ...paramsOf(r), frames: 0 }, errors);
      r.image = { width, height, data: res.rgba };
      r.primitives = res.stats.primitives;
      r.quality = compareImages(r.image, ref);
      r.png = path.join(outDir, `test1_${r.key}.png`);
      await writePNG(r.png, width, height, res.rgba);
      log(`render ${r.label}: ${r.primitives} primitives, PSNR ${r.quality.psnr.toFixed(2)} dB, holes ${r.quality.holes} (${r.quality.interiorHoles})`);
    }
    log(`images: ${((Date.now() - t0) / 1000).toFixed(0)} s; preparing ${rows.length} configurations for timing`);
    const stats = await page.evaluate(async (list) => window.dpBenchPrepare(list), rows.map(paramsOf));
    const bad = errors.filter((e) => /Shader Error|INVALID_/.test(e));
    if (bad.length) throw new Error(bad[0].slice(0, 500));
    rows.forEach((r, i) => { if (stats[i].primitives !== r.primitives) throw new Error(`${r.label}: primitive counts differ`); r.wall = []; r.cpu = []; });
    for (let k = 0; k < rounds; k++) {
      for (let i = 0; i < rows.length; i++) {
        const c0 = rootPid ? gpuProcessCpuMs(rootPid) : null;
        const ts = await page.evaluate(async ([i, n]) => window.dpBenchRun(i, n), [i, frames]);
        const c1 = rootPid ? gpuProcessCpuMs(rootPid) : null;
        rows[i].wall.push(...ts);
        if (c0 !== null && c1 !== null) rows[i].cpu.push((c1 - c0) / frames);
      }
      log(`timing round ${k + 1}/${rounds}: ${rows.map((r) => `${r.label} ${r.wall.slice(-frames).map((t) => t.toFixed(0)).join('/')}`).join(', ')}`);
    }
  } finally {
    if (browser) await browser.close();
    await server.close();
  }

  // 3. bytes, 4. table, targets, figure
  for (const r of rows) {
    r.medianMs = med(r.wall);
    r.gpuCpuMs = r.cpu.length ? med(r.cpu) : null;
    if (r.mode === 'dp') { r.bytes = builds[r.src].report.fileBytes; r.bytesQuantised = r.bytes; } else {
      r.bytes = SPLAT_BYTES_PAPER * r.primitives; r.bytesQuantised = SPLAT_BYTES_QUANTISED * r.primitives;
    }
  }
  const by = Object.fromEntries(rows.map((r) => [r.key, r]));
  const order = ['dp', 'dpFit', 'sp', 'rp', 'ep', 'simp', 'simpFit'].map((k) => by[k]);
  const targets = [];
  for (const d of [by.dp, by.dpFit]) {
    const ep = by.ep;
    const dPsnr = d.quality.psnr - ep.quality.psnr;
    const ratio = d.medianMs / ep.medianMs;
    const ratioCpu = d.gpuCpuMs !== null && ep.gpuCpuMs ? d.gpuCpuMs / ep.gpuCpuMs : null;
    targets.push(
      { row: d.label, target: 'PSNR >= EP + 3 dB', value: `${d.quality.psnr.toFixed(2)} vs ${ep.quality.psnr.toFixed(2)} (${dPsnr >= 0 ? '+' : ''}${dPsnr.toFixed(2)} dB)`, met: dPsnr >= 3 },
      { row: d.label, target: 'no holes', value: `${d.quality.holes} holes, ${d.quality.interiorHoles} interior`, met: d.quality.holes === 0 },
      { row: d.label, target: 'frame time <= 1.5 x EP', value: `${ratio.toFixed(2)}x wall${ratioCpu === null ? '' : `, ${ratioCpu.toFixed(2)}x GPU-process CPU`}`, met: ratio <= 1.5 },
    );
  }
  const fmtInt = (n) => n.toLocaleString('en-US');
  const header = `Test 1 at ${width}x${height}, up z, double-sided, reference = the patches (${path.basename(model)}); `
    + `frame ms = median of ${rounds} interleaved rounds x ${frames} frames (wall; GPU-process CPU a frame, median over rounds)`;
  const table = markdownTable(
    [{ title: 'row' }, ...['primitives', 'bytes (DP: file; splats: 32 B each, paper)', 'B/prim', 'bytes, splats quantised (10 B)',
      'PSNR dB', 'SSIM', 'holes (interior)', 'frame ms, wall', 'GPU-process CPU ms'].map((title) => ({ title, right: true }))],
    order.map((r) => [r.label, fmtInt(r.primitives), fmtInt(r.bytes), (r.bytes / r.primitives).toFixed(2), fmtInt(r.bytesQuantised),
      r.quality.psnr.toFixed(2), r.quality.ssim.toFixed(3), `${r.quality.holes} (${r.quality.interiorHoles})`,
      r.medianMs.toFixed(0), r.gpuCpuMs === null ? '' : r.gpuCpuMs.toFixed(0)]));
  const targetLines = targets.map((t) => `- ${t.row}: ${t.target}: ${t.value} — ${t.met ? 'met' : 'NOT met'}`);

  const figOrder = [{ label: 'REFERENCE', image: ref },
    ...['dp', 'dpFit', 'ep', 'rp', 'sp'].map((k) => ({ label: `${by[k].label} ${by[k].quality.psnr.toFixed(1)}DB`, image: by[k].image }))];
  const crop = pickCrop(figOrder[0].image, [by.dp.image, by.dpFit.image, by.ep.image]);
  const fig = sideBySide(figOrder, crop);
  const figFile = path.join(outDir, 'test1_side_by_side.png');
  await writePNG(figFile, fig.width, fig.height, fig.data);

  const result = {
    model, width, height, frames, rounds, crop,
    figure: { file: figFile, order: ['reference', 'DP', 'DP-fit', 'EP', 'RP', 'SP'], rows: 'top: whole frames at half size; bottom: the outlined crop enlarged' },
    bytesNote: `DP rows: .dp file as written; splats: ${SPLAT_BYTES_PAPER} B each as in the paper's Table II (fits position + normal + radius at float32 + 4 colour bytes); quantised: ${SPLAT_BYTES_QUANTISED} B (position 3 x u16, octahedral normal u16, radius u16)`,
    builds: Object.fromEntries(Object.entries(builds).map(([k, b]) => [k, { file: b.path, flags: b.flags, dps: b.report.dps, bytes: b.report.fileBytes, fitted_dps: b.report.fitted_dps, fit_dropped: b.report.fit_dropped }])),
    rows: order.map((r) => ({
      row: r.label, what: r.what, mode: r.mode, primitives: r.primitives, bytes: r.bytes, bytesQuantised: r.bytesQuantised,
      psnr: r.quality.psnr, ssim: r.quality.ssim, holes: r.quality.holes, interiorHoles: r.quality.interiorHoles, extra: r.quality.extra,
      medianFrameMs: r.medianMs, frameMs: r.wall, gpuCpuMs: r.gpuCpuMs, gpuCpuMsRounds: r.cpu, png: r.png,
    })),
    targets,
  };
  writeFileSync(path.join(outDir, 'test1.json'), JSON.stringify(result, null, 1) + '\n');
  if (values.json) { process.stdout.write(JSON.stringify(result) + '\n'); return; }
  if (values.markdown) { process.stdout.write(table); return; }
  process.stdout.write(`${header}\n\n${table}\nTargets (DP and DP-fit against EP, same 156,800 samples):\n${targetLines.join('\n')}\n\n`
    + `Bytes: ${result.bytesNote}.\n`
    + `Figure: ${figFile} — left to right reference | DP | DP-fit | EP | RP | SP; top whole frames (half size), bottom the crop `
    + `${crop.join(',')} (x,y,w,h; where DP, DP-fit and EP differ most from the reference) enlarged.\n`
    + `Images: ${path.join(outDir, 'test1_reference.png')}, ${order.map((r) => path.basename(r.png)).join(', ')}; all numbers in ${path.join(outDir, 'test1.json')}\n`);
}

if (process.argv[1] && import.meta.url === pathToFileURL(path.resolve(process.argv[1])).href) {
  await main();
}
