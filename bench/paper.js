#!/usr/bin/env node
// The paper's Tables I and II and Fig. 10 (Kalaiah & Varshney 2003, §VI) by one command,
// printed beside the paper's own numbers, with PSNR against a reference render added.
//
//   node bench/paper.js [--tests 1,2,3] [--table1 teapot,bunny,igea|none] [--size WxH]
//                       [--frames N] [--rounds R] [--out DIR] [--json|--markdown]
//
// Table I (simplification): each model built with --no-simplify and with the default
// (simplified) build, each as the 13-byte encoding and as --raw (62 B a DP, the paper's
// "w/o encoding"); points, both storage sizes, pre-processing time (the build's stage
// times), frames per second and PSNR / holes against the model's reference render. The
// paper's camera and head (NURBS) are not among our models; Igea, a Cyberware scan of
// 134,345 vertices, stands in for its Cyberware Venus (134,359).
// Table II (DPs against splats), on the teapot: the paper's DPs (grid 70, 156,800, no
// simplification) and ours beside them (DP-fit: the same DPs with --fit, rectangles shrunk
// to what they must cover) against SP, RP and EP at the paper's counts for each test:
//   Test 1, the same number of primitives; Test 2, about the same image quality;
//   Test 3, about the same frame rate.
// The splats of a count P come from a --no-simplify build at grid sqrt(P / patches)
// (the paper raised "the sampling frequency of the uniformly sampled model"). Bytes as the
// paper counts them: DPs at 62 B (Table II's 9.19 MB), splats at 32 B (its 4.90 MB for
// 156,800); beside them ours compact: the packed .dp file, splats at 10 B (position
// 3 × u16, octahedral normal u16, radius u16). The paper's MB is 1,024,000 bytes
// (13 B × 156,800 = 1.99 "MB").
// Fig. 10: bench/out/paper_test<N>.png per test, reference | DP | DP-fit | SP | RP | EP, the top
// row whole frames at half size, the bottom row an enlarged crop where the DP and EP
// images differ most from the reference.
// Frame rates are medians of --rounds interleaved rounds of --frames frames within each
// table, so the rows of one table share the machine's load; here SwiftShader draws on the
// CPU, so compare ratios (the "× DP" columns) with the paper's GeForce2, not the fps.
import { execFileSync } from 'node:child_process';
import { mkdirSync, statSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { startStaticServer, openRenderPage, renderInPage, parseSize, writePNG } from '../cli/render.js';
import { compareImages } from '../cli/compare.js';
import { markdownTable } from './markdown_table.js';
import { SPLAT_BYTES_QUANTISED } from './compact_bytes.js';
import { sideBySide, pickCrop } from './side_by_side.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const MODELS = path.join(ROOT, 'tests/fixtures/models');
const PAPER_MB = 1024000;
const RAW_DP_BYTES = 62, SPLAT_BYTES_PAPER = 32;

// Table I of the paper: [without, with] simplification.
const PAPER_TABLE_I = {
  teapot: { points: [156800, 25713], raw: [9.19, 1.51], enc: [1.99, 0.32], pre: [22.5, 146.5], fps: [2.13, 12.51] },
  bunny: { points: [34834, 34350], raw: [1.77, 1.75], enc: [0.51, 0.50], pre: [1.2, 7.15], fps: [9.09, 9.11] },
  igea: { points: [134359, 92608], raw: [6.82, 4.64], enc: [1.99, 1.34], pre: [3.25, 76.92], fps: [2.44, 3.57], as: 'Venus' },
};
const TABLE_I_MODELS = {
  teapot: { file: 'teapot.bpt', up: 'z' },
  bunny: { file: 'stanford-bunny.obj', up: 'y' },
  igea: { file: 'igea.ply', up: 'y' },
};
// Table II of the paper: primitive → [points, MB, fps (diffuse)]; the DP row is the same in all three tests.
const PAPER_DP = [156800, 9.19, 2.13];
const PAPER_TABLE_II = {
  1: { sp: [156800, 4.90, 11.76], rp: [156800, 4.90, 10.52], ep: [156800, 4.90, 2.35] },
  2: { sp: [1411200, 44.10, 1.61], rp: [1155200, 36.10, 1.49], ep: [320000, 10.01, 1.16] },
  3: { sp: [1036800, 32.4, 2.05], rp: [819200, 25.6, 2.06], ep: [180000, 5.6, 2.02] },
};
const TEST_NAMES = { 1: 'same number of primitives', 2: 'similar rendering quality', 3: 'similar frame rates' };
const DP_GRID = 70;

const med = (a) => { const s = [...a].sort((x, y) => x - y); return s.length ? s[s.length >> 1] : null; };
const fmtInt = (n) => n.toLocaleString('en-US');
const orDash = (x, f) => (x === null ? '—' : f(x));
const mb = (bytes) => (bytes / PAPER_MB).toFixed(2);
const log = (s) => process.stderr.write(s + '\n');

/** Builds with the CLI (the WASM core); the report, the file's size and the wall time. */
function build(model, file, flags) {
  const t0 = Date.now();
  const out = execFileSync(process.execPath, [path.join(ROOT, 'bin/diffpoints.js'), 'build', model, '-o', file, '--levels', '1', ...flags, '--json'],
    { encoding: 'utf8', maxBuffer: 1 << 26 });
  const report = JSON.parse(out.trim().split('\n').pop());
  const stageMs = Object.values(report.timings_ms).reduce((a, b) => a + b, 0);
  log(`build ${path.basename(file)} (${flags.join(' ') || 'default'}): ${report.dps} DPs, ${statSync(file).size} bytes, ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  return { report, bytes: statSync(file).size, stageMs, file };
}

/**
 * Renders each row once (image, PSNR against ref), then times all rows in interleaved rounds.
 * rows: [{ label, params }], rows sharing a .dp adjacent (the page keeps one scene).
 */
async function measure(page, errors, rows, ref, { rounds, frames }) {
  for (const r of rows) {
    const res = await renderInPage(page, { ...r.params, frames: 0 }, errors);
    r.image = { width: res.width, height: res.height, data: res.rgba };
    r.primitives = res.stats.primitives;
    r.quality = compareImages(r.image, ref);
    log(`render ${r.label}: ${fmtInt(r.primitives)} primitives, PSNR ${r.quality.psnr.toFixed(2)} dB, holes ${r.quality.holes}`);
  }
  const prepared = await page.evaluate(async (list) => window.dpBenchPrepare(list), rows.map((r) => r.params));
  rows.forEach((r, i) => {
    if (prepared[i].primitives !== r.primitives) throw new Error(`${r.label}: primitive counts differ between the image and the timing`);
    r.wall = [];
  });
  for (let k = 0; k < rounds; k++) {
    for (let i = 0; i < rows.length; i++) rows[i].wall.push(...await page.evaluate(async ([j, n]) => window.dpBenchRun(j, n), [i, frames]));
    log(`timing round ${k + 1}/${rounds}`);
  }
  for (const r of rows) { r.frameMs = med(r.wall); r.fps = 1000 / r.frameMs; }
}

async function renderReference(page, errors, src, model, params) {
  const res = await renderInPage(page, {
    ...params, mode: 'reference', src, frames: 0,
    model: `/__input/model/${encodeURIComponent(path.basename(model))}`, modelName: path.basename(model),
  }, errors);
  return { width: res.width, height: res.height, data: res.rgba };
}

async function main() {
  const { values, positionals } = parseArgs({
    allowPositionals: true,
    options: {
      tests: { type: 'string', default: '1,2,3' },
      table1: { type: 'string', default: 'teapot,bunny,igea' },
      size: { type: 'string', default: '800x600' },
      frames: { type: 'string', default: '3' },
      rounds: { type: 'string', default: '3' },
      out: { type: 'string', default: path.join(ROOT, 'bench/out') },
      json: { type: 'boolean', default: false },
      markdown: { type: 'boolean', default: false },
      help: { type: 'boolean', short: 'h', default: false },
    },
  });
  const usage = 'usage: node bench/paper.js [--tests 1,2,3] [--table1 teapot,bunny,igea|none] [--size WxH] [--frames N] [--rounds R] [--out DIR] [--json|--markdown]\n';
  if (values.help) { process.stdout.write(usage); return; }
  const tests = values.tests === 'none' ? [] : values.tests.split(',').map(Number);
  const table1 = values.table1 === 'none' ? [] : values.table1.split(',');
  const frames = Number(values.frames), rounds = Number(values.rounds);
  const bad = positionals.length > 0 || tests.some((t) => !PAPER_TABLE_II[t]) || table1.some((m) => !TABLE_I_MODELS[m])
    || !(Number.isInteger(frames) && frames >= 1) || !(Number.isInteger(rounds) && rounds >= 1);
  if (bad) { process.stderr.write(usage); process.exit(2); }
  const [width, height] = parseSize(values.size);
  const outDir = path.resolve(values.out);
  mkdirSync(outDir, { recursive: true });
  const timing = { rounds, frames };

  // builds: Table I's, then the teapot at every grid Table II needs
  const extra = {};
  const serve = (key, b) => { extra[`/__input/${key}/scene.dp`] = b.file; return `/__input/${key}/scene.dp`; };
  const t1 = table1.map((name) => {
    const m = TABLE_I_MODELS[name];
    const model = path.join(MODELS, m.file);
    extra[`/__input/model/${m.file}`] = model;
    const b = (tag, flags) => build(model, path.join(outDir, `paper_${name}_${tag}.dp`), flags);
    const full = { packed: b('full', ['--no-simplify']), raw: b('full_raw', ['--no-simplify', '--raw']) };
    const simp = { packed: b('simp', []), raw: b('simp_raw', ['--raw']) };
    return { name, model, up: m.up, full, simp, fullSrc: serve(`${name}_full`, full.packed), simpSrc: serve(`${name}_simp`, simp.packed) };
  });
  const teapot = path.join(MODELS, 'teapot.bpt');
  extra['/__input/model/teapot.bpt'] = teapot;
  const teapotAt = new Map();
  const teapotGrid = (grid) => {
    if (!teapotAt.has(grid)) teapotAt.set(grid, build(teapot, path.join(outDir, `paper_teapot_grid${grid}.dp`), ['--no-simplify', '--grid', String(grid)]));
    return teapotAt.get(grid);
  };
  let patches = 0, dpFit = null;
  if (tests.length) {
    const dp = teapotGrid(DP_GRID);
    patches = Math.round(dp.report.samples / (DP_GRID * DP_GRID));
    dpFit = build(teapot, path.join(outDir, `paper_teapot_grid${DP_GRID}_fit.dp`), ['--no-simplify', '--fit', '--grid', String(DP_GRID)]);
    serve('teapot_fit', dpFit);
  }
  const gridFor = (points) => Math.round(Math.sqrt(points / patches));
  for (const t of tests) for (const [, [points]] of Object.entries(PAPER_TABLE_II[t])) teapotGrid(gridFor(points));
  for (const [grid, b] of teapotAt) serve(`teapot_grid${grid}`, b);

  const server = await startStaticServer(extra);
  let browser;
  const result = { width, height, rounds, frames, tableI: [], tableII: [] };
  try {
    const opened = await openRenderPage(server.url);
    browser = opened.browser;
    const { page, errors } = opened;

    // Table I: one model at a time (its reference, then its rows timed together)
    for (const m of t1) {
      const base = { width, height, up: m.up, doubleSided: true, mode: 'dp' };
      const { fullSrc, simpSrc } = m;
      const ref = await renderReference(page, errors, fullSrc, m.model, base);
      await writePNG(path.join(outDir, `paper_${m.name}_reference.png`), width, height, ref.data);
      const rows = [
        { label: `${m.name} without simplification`, params: { ...base, src: fullSrc }, b: m.full, k: 0 },
        { label: `${m.name} with simplification`, params: { ...base, src: simpSrc }, b: m.simp, k: 1 },
      ];
      await measure(page, errors, rows, ref, timing);
      const paper = PAPER_TABLE_I[m.name];
      for (const r of rows) {
        result.tableI.push({
          model: m.name, paperModel: paper.as ?? m.name, simplified: r.k === 1,
          points: r.b.packed.report.dps, paperPoints: paper.points[r.k],
          rawBytes: r.b.raw.bytes, paperRawMB: paper.raw[r.k], encodedBytes: r.b.packed.bytes, paperEncodedMB: paper.enc[r.k],
          preprocessingS: r.b.packed.stageMs / 1000, paperPreprocessingS: paper.pre[r.k],
          fps: r.fps, paperFps: paper.fps[r.k], psnr: r.quality.psnr, holes: r.quality.holes,
        });
      }
    }

    // Table II: the teapot, one test at a time, with Fig. 10's panels
    if (tests.length) {
      const base = { width, height, up: 'z', doubleSided: true };
      const dpSrc = `/__input/teapot_grid${DP_GRID}/scene.dp`;
      const ref = await renderReference(page, errors, dpSrc, teapot, base);
      await writePNG(path.join(outDir, 'paper_teapot_reference.png'), width, height, ref.data);
      for (const t of tests) {
        const rows = [
          { label: 'DP', key: 'dp', params: { ...base, mode: 'dp', src: dpSrc }, b: teapotGrid(DP_GRID), paper: PAPER_DP },
          { label: 'DP-fit (ours)', key: 'dpFit', params: { ...base, mode: 'dp', src: '/__input/teapot_fit/scene.dp' }, b: dpFit, paper: PAPER_DP },
        ];
        for (const [key, paper] of Object.entries(PAPER_TABLE_II[t])) {
          const grid = gridFor(paper[0]);
          rows.push({ label: key.toUpperCase(), key, params: { ...base, mode: key, src: `/__input/teapot_grid${grid}/scene.dp` }, b: teapotGrid(grid), paper });
        }
        rows.sort((a, b) => a.params.src.localeCompare(b.params.src)); // one scene at a time in the page
        await measure(page, errors, rows, ref, timing);
        const dp = rows.find((r) => r.key === 'dp');
        for (const r of ['dp', 'dpFit', 'sp', 'rp', 'ep'].map((k) => rows.find((x) => x.key === k))) {
          const isDP = r.key.startsWith('dp');
          result.tableII.push({
            test: t, primitive: r.label, points: r.primitives, paperPoints: r.key === 'dpFit' ? null : r.paper[0],
            paperBytes: (isDP ? RAW_DP_BYTES : SPLAT_BYTES_PAPER) * r.primitives, paperMB: r.key === 'dpFit' ? null : r.paper[1],
            compactBytes: isDP ? r.b.bytes : SPLAT_BYTES_QUANTISED * r.primitives,
            fps: r.fps, paperFps: r.key === 'dpFit' ? null : r.paper[2], fpsRatio: r.fps / dp.fps,
            paperFpsRatio: r.key === 'dpFit' ? null : r.paper[2] / PAPER_DP[2],
            psnr: r.quality.psnr, ssim: r.quality.ssim, holes: r.quality.holes,
          });
        }
        const panels = [{ label: 'REFERENCE', image: ref },
          ...['dp', 'dpFit', 'sp', 'rp', 'ep'].map((k) => rows.find((x) => x.key === k))
            .map((r) => ({ label: `${r.key === 'dpFit' ? 'DP-FIT' : r.label} ${Math.round(r.primitives / 1000)}K ${r.quality.psnr.toFixed(1)}DB`, image: r.image }))];
        const fig = sideBySide(panels, pickCrop(ref, [dp.image, rows.find((x) => x.key === 'ep').image]));
        const figFile = path.join(outDir, `paper_test${t}.png`);
        await writePNG(figFile, fig.width, fig.height, fig.data);
        log(`Fig. 10, test ${t}: ${figFile}`);
      }
    }
  } finally {
    if (browser) await browser.close();
    await server.close();
  }
  writeFileSync(path.join(outDir, 'paper.json'), JSON.stringify(result, null, 1) + '\n');
  if (values.json) { process.stdout.write(JSON.stringify(result) + '\n'); return; }

  const right = (title) => ({ title, right: true });
  const tableI = markdownTable(
    [{ title: 'model' }, { title: 'simplified' }, ...['points', 'paper', 'MB w/o encoding', 'paper', 'MB w/ encoding', 'paper',
      'pre-processing s', 'paper', 'fps', 'paper fps', 'PSNR dB', 'holes'].map(right)],
    result.tableI.map((r) => [r.model === r.paperModel ? r.model : `${r.model} (paper: ${r.paperModel})`, r.simplified ? 'yes' : 'no',
      fmtInt(r.points), fmtInt(r.paperPoints), mb(r.rawBytes), r.paperRawMB.toFixed(2), mb(r.encodedBytes), r.paperEncodedMB.toFixed(2),
      r.preprocessingS.toFixed(1), String(r.paperPreprocessingS), r.fps.toFixed(2), r.paperFps.toFixed(2), r.psnr.toFixed(2), String(r.holes)]));
  const tableII = markdownTable(
    [{ title: 'test' }, { title: 'primitive' }, ...['points', 'paper', 'MB (paper\'s count)', 'paper', 'MB, ours compact',
      'fps', 'paper fps', '× DP fps', 'paper × DP', 'PSNR dB', 'SSIM', 'holes'].map(right)],
    result.tableII.map((r) => [`${r.test}: ${TEST_NAMES[r.test]}`, r.primitive, fmtInt(r.points), orDash(r.paperPoints, fmtInt),
      mb(r.paperBytes), orDash(r.paperMB, (x) => x.toFixed(2)), mb(r.compactBytes), r.fps.toFixed(2), orDash(r.paperFps, (x) => x.toFixed(2)),
      r.fpsRatio.toFixed(2), orDash(r.paperFpsRatio, (x) => x.toFixed(2)), r.psnr.toFixed(2), r.ssim.toFixed(3), String(r.holes)]));
  const out = [];
  if (result.tableI.length) out.push(`Table I at ${width}x${height}, double-sided; fps = 1000 / median frame ms (${rounds} rounds x ${frames} frames)\n\n${tableI}`);
  if (result.tableII.length) out.push(`Table II, the teapot at ${width}x${height}, up z, double-sided; MB of 1,024,000 bytes\n\n${tableII}`);
  process.stdout.write(out.join('\n') + (values.markdown ? '' : `\nAll numbers: ${path.join(outDir, 'paper.json')}\n`));
}

await main();
