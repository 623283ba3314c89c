#!/usr/bin/env node
// DPs against real peers, side by side in one headless Chromium session:
//
//   node bench/peers.js [--scenes teapot,bunny,igea] [--sizes N] [--size WxH] [--frames F]
//                       [--rounds R] [--orbit DEG] [--out DIR] [--keep-builds] [--json|--markdown]
//
// Each scene is built at a ladder of sizes (`diffpoints build --fit --compress`, the app's
// encoding); at each size every method draws the samples of that build, with the same view,
// reference (`--mode reference` of the model) and lights (lights.js, placed for the view):
//   DP, DP-exact   the DPs (our renderer)
//   SP, RP, EP     our splats at the DPs' positions (web/render/splats.js, radius = distance
//                  to the 8th nearest sample)
//   Spark          @sparkjsdev/spark: flat (2D) Gaussians on the tangent planes of the same
//                  samples, sigma from the same radii, colours baked per sample with the
//                  splats' flat shading for the view (web/render/spark_splats.js)
//   Points         three.js Points, one size, the same baked colours (sample_points.js)
// Bytes, each in its own compact form: the .dp file; SP/RP/EP at 10 B a splat and Points at
// 9 B (bench/compact_bytes.js); Spark as the SPZ file Spark itself writes (its 16 B packed
// splats beside it). Baked colours hold one view's shading: a peer that re-lights or has
// view-dependent colour needs more (normals, or Spark's spherical harmonics).
// Frame times: medians of --rounds interleaved rounds of --frames frames of all the methods
// of one size, the camera turning --orbit degrees about the up axis before every frame, so
// that each frame is a new view; Spark's frame includes its sort for that view (its depth
// readback, the worker's sort and the order's upload, awaited). DPs and our splats draw in
// the order sorted once for the first view (their z-buffer needs no order; the app does the
// same). SwiftShader draws on the CPU: compare ratios within a run, not with a GPU's times.
// Prints per scene the methods at the default build's size (primitives, bytes, PSNR, SSIM,
// holes, median frame ms), PSNR against bytes over the sizes, and the cost of each peer at
// the DP's PSNR (bench/equal_quality.js) against the targets (DP bytes <= 0.1x and frame time
// <= 0.2x the best peer's). Writes bench/out/peers_<scene>.png (reference and the methods,
// whole frames over an enlarged crop) and bench/out/peers.json.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { startStaticServer, openRenderPage, renderInPage, parseSize, writePNG } from '../cli/render.js';
import { compareImages } from '../cli/compare.js';
import { DPDecoder } from '../format/dp_decoder.js';
import { fmtNumber, markdownTable } from './markdown_table.js';
import { sideBySide, pickCrop } from './side_by_side.js';
import { SPLAT_BYTES_QUANTISED, POINT_BYTES_QUANTISED } from './compact_bytes.js';
import { qualityCurve, costAtPsnr } from './equal_quality.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const MODELS = path.join(ROOT, 'tests/fixtures/models');
const BYTES_TARGET = 0.1, TIME_TARGET = 0.2;

// Sizes, smallest first; 'default' (the default build) is the size of the first table.
// Meshes have one sample a vertex: their sizes are the simplification's (smaller eps keeps
// more); patches are sampled on a grid a patch.
const MESH_LADDER = [
  { tag: 'default', flags: [] },
  { tag: 'eps0.005', flags: ['--eps', '0.005'] },
  { tag: 'eps0.002', flags: ['--eps', '0.002'] },
  { tag: 'all', flags: ['--no-simplify'] },
];
const SCENES = {
  teapot: {
    file: 'teapot.bpt', up: 'z', ladder: [
      { tag: 'grid12', flags: ['--no-simplify', '--grid', '12'] },
      { tag: 'default', flags: [] },
      { tag: 'grid25', flags: ['--no-simplify', '--grid', '25'] },
      { tag: 'grid40', flags: ['--no-simplify', '--grid', '40'] },
      { tag: 'grid70', flags: ['--no-simplify', '--grid', '70'] },
    ],
  },
  bunny: { file: 'stanford-bunny.obj', up: 'y', ladder: MESH_LADDER },
  igea: { file: 'igea.ply', up: 'y', ladder: MESH_LADDER },
};
const METHODS = [
  { key: 'dp', label: 'DP', params: { mode: 'dp' }, bytes: (b) => b.bytes, format: '.dp (--fit --compress)' },
  { key: 'dp-exact', label: 'DP-exact', params: { mode: 'dp-exact' }, bytes: (b) => b.bytes, format: '.dp (--fit --compress)' },
  { key: 'sp', label: 'SP', params: { mode: 'sp' }, bytes: (b, s) => SPLAT_BYTES_QUANTISED * s.primitives, format: `${SPLAT_BYTES_QUANTISED} B/splat` },
  { key: 'rp', label: 'RP', params: { mode: 'rp' }, bytes: (b, s) => SPLAT_BYTES_QUANTISED * s.primitives, format: `${SPLAT_BYTES_QUANTISED} B/splat` },
  { key: 'ep', label: 'EP', params: { mode: 'ep' }, bytes: (b, s) => SPLAT_BYTES_QUANTISED * s.primitives, format: `${SPLAT_BYTES_QUANTISED} B/splat` },
  { key: 'spark', label: 'Spark', params: { mode: 'spark' }, bytes: (b, s) => s.spzBytes, format: 'SPZ (Spark\'s writeSpz)', peer: true },
  { key: 'points', label: 'three.js Points', params: { mode: 'points' }, bytes: (b, s) => POINT_BYTES_QUANTISED * s.primitives, format: `${POINT_BYTES_QUANTISED} B/point`, peer: true },
];
// the figure's panels, after the reference
const FIGURE = [['dp', 'DP'], ['dp-exact', 'DP-EXACT'], ['ep', 'EP'], ['spark', 'SPARK'], ['points', 'POINTS']];
// our splats are peers of the DPs too (the paper's), the targets are against every peer
const PEERS = ['sp', 'rp', 'ep', 'spark', 'points'];

const med = (a) => { const s = [...a].sort((x, y) => x - y); return s.length ? s[s.length >> 1] : null; };
const log = (s) => process.stderr.write(s + '\n');
const kb = (bytes) => `${fmtNumber(bytes / 1000, bytes < 10000 ? 1 : 0)} KB`;
const labelOf = (key) => METHODS.find((m) => m.key === key).label;

/** A build with the CLI (the WASM core) into `file`, or the one left there with --keep-builds. */
function build(model, file, flags, keep) {
  const reportFile = file.replace(/\.dp$/, '.json');
  if (keep && existsSync(file) && existsSync(reportFile)) return { report: JSON.parse(readFileSync(reportFile, 'utf8')), bytes: statSync(file).size, file };
  const t0 = Date.now();
  const out = execFileSync(process.execPath, [path.join(ROOT, 'bin/diffpoints.js'), 'build', model, '-o', file, ...flags, '--fit', '--compress', '--json'],
    { encoding: 'utf8', maxBuffer: 1 << 26 });
  const report = JSON.parse(out.trim().split('\n').pop());
  writeFileSync(reportFile, JSON.stringify(report) + '\n');
  log(`build ${path.basename(file)} (${flags.join(' ') || 'default'}): ${report.dps} DPs, ${statSync(file).size} bytes, ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  return { report, bytes: statSync(file).size, file };
}

/** The box every size of a scene is seen in: the union of the files' (samples on a finer grid reach a little further). */
function unionBox(files) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (const file of files) {
    const dec = new DPDecoder();
    dec.feed(new Uint8Array(readFileSync(file)));
    dec.end();
    for (let i = 0; i < 3; i++) { lo[i] = Math.min(lo[i], dec.header.bboxMin[i]); hi[i] = Math.max(hi[i], dec.header.bboxMax[i]); }
  }
  return [lo, hi];
}

/** Renders and times every method at one size; returns rows { key, size, primitives, bytes, quality, frameMs, image, stats }. */
async function measureSize(page, errors, base, size, ref, { frames, rounds, orbit }) {
  const rows = [];
  for (const m of METHODS) {
    const params = { ...base, ...m.params, src: size.src, frames: 0 };
    const res = await renderInPage(page, params, errors);
    const image = { width: res.width, height: res.height, data: res.rgba };
    const quality = compareImages(image, ref);
    rows.push({ key: m.key, size: size.tag, params, image, quality, stats: res.stats, primitives: res.stats.primitives, bytes: m.bytes(size.build, res.stats) });
    log(`  ${size.tag} ${m.label}: ${fmtNumber(res.stats.primitives)} primitives, ${kb(rows.at(-1).bytes)}, PSNR ${quality.psnr.toFixed(2)} dB, holes ${quality.holes}`);
  }
  await page.evaluate(async (list) => window.dpBenchPrepare(list), rows.map((r) => r.params));
  const wall = rows.map(() => []);
  for (let k = 0; k < rounds; k++) {
    for (let i = 0; i < rows.length; i++) wall[i].push(...await page.evaluate(async ([j, n, o]) => window.dpBenchRun(j, n, o), [i, frames, orbit]));
  }
  rows.forEach((r, i) => { r.frameMs = med(wall[i]); });
  log(`  ${size.tag} frame ms: ${rows.map((r) => `${r.key} ${r.frameMs.toFixed(0)}`).join(', ')}`);
  return rows;
}

/** Each peer's cost at the DP's PSNR at every DP size, and the best peer's. */
function equalQuality(results) {
  const curveOf = (key) => qualityCurve(results.filter((r) => r.key === key).map((r) => ({ bytes: r.bytes, psnr: r.quality.psnr, ms: r.frameMs, size: r.size })));
  const curves = Object.fromEntries(PEERS.map((k) => [k, curveOf(k)]));
  return results.filter((r) => r.key === 'dp').map((dp) => {
    const peers = PEERS.map((k) => ({ key: k, ...costAtPsnr(curves[k], dp.quality.psnr) }));
    // the peers that reach the PSNR, ranked by their cost there; when none does at any size
    // tried, each costs more than its biggest size: the best costs more than the least of
    // those (the bound), and the peer named is the one that came closest
    const reached = peers.filter((p) => p.bound !== 'unreached');
    const none = !reached.length;
    const least = (field) => (none ? Math.min(...peers.map((p) => p[field])) : null);
    const closest = none ? PEERS.map((k) => curves[k].at(-1) && { key: k, ...curves[k].at(-1) }).filter(Boolean).reduce((a, b) => (b.psnr > a.psnr ? b : a)) : null;
    const best = (field) => (none
      ? { key: closest.key, psnr: closest.psnr, closestBytes: closest.bytes, bound: 'unreached', [field]: least(field) }
      : reached.reduce((a, b) => (b[field] < a[field] ? b : a)));
    return { size: dp.size, psnr: dp.quality.psnr, bytes: dp.bytes, ms: dp.frameMs, primitives: dp.primitives, peers, bestBytes: best('bytes'), bestMs: best('ms') };
  });
}

async function main() {
  const { values, positionals } = parseArgs({
    allowPositionals: true,
    options: {
      scenes: { type: 'string', default: 'teapot,bunny,igea' },
      sizes: { type: 'string', default: '5' },
      size: { type: 'string', default: '800x600' },
      frames: { type: 'string', default: '4' },
      rounds: { type: 'string', default: '2' },
      orbit: { type: 'string', default: '3' },
      out: { type: 'string', default: path.join(ROOT, 'bench/out') },
      'keep-builds': { type: 'boolean', default: false },
      json: { type: 'boolean', default: false },
      markdown: { type: 'boolean', default: false },
      help: { type: 'boolean', short: 'h', default: false },
    },
  });
  const usage = 'usage: node bench/peers.js [--scenes teapot,bunny,igea] [--sizes N] [--size WxH] [--frames F] [--rounds R] [--orbit DEG] [--out DIR] [--keep-builds] [--json|--markdown]\n'
    + '  --sizes N: the default build and the N-1 smallest other sizes of each scene\'s ladder\n';
  if (values.help) { process.stdout.write(usage); return; }
  const scenes = values.scenes.split(',');
  const nSizes = Number(values.sizes), frames = Number(values.frames), rounds = Number(values.rounds), orbit = Number(values.orbit);
  const bad = positionals.length > 0 || scenes.some((s) => !SCENES[s]) || !(Number.isInteger(nSizes) && nSizes >= 1)
    || !(Number.isInteger(frames) && frames >= 1) || !(Number.isInteger(rounds) && rounds >= 1) || !(orbit > 0 && orbit < 360);
  if (bad) { process.stderr.write(usage); process.exit(2); }
  const [width, height] = parseSize(values.size);
  const outDir = path.resolve(values.out);
  mkdirSync(outDir, { recursive: true });

  const extra = {};
  const plan = scenes.map((name) => {
    const sc = SCENES[name];
    const model = path.join(MODELS, sc.file);
    extra[`/__input/model/${sc.file}`] = model;
    const others = sc.ladder.filter((l) => l.tag !== 'default').slice(0, nSizes - 1);
    const ladder = sc.ladder.filter((l) => l.tag === 'default' || others.includes(l));
    const sizes = ladder.map((l) => {
      const b = build(model, path.join(outDir, `peers_${name}_${l.tag}.dp`), l.flags, values['keep-builds']);
      const src = `/__input/${name}_${l.tag}/scene.dp`;
      extra[src] = b.file;
      return { tag: l.tag, flags: l.flags, build: b, src };
    });
    return { name, model, up: sc.up, sizes, frame: unionBox(sizes.map((s) => s.build.file)) };
  });

  const server = await startStaticServer(extra);
  let browser;
  const result = { width, height, frames, rounds, orbit, scenes: [] };
  try {
    const opened = await openRenderPage(server.url);
    browser = opened.browser;
    const { page, errors } = opened;
    for (const sc of plan) {
      const base = { width, height, up: sc.up, doubleSided: true, frame: sc.frame };
      const main = sc.sizes.find((s) => s.tag === 'default');
      const refRes = await renderInPage(page, {
        ...base, mode: 'reference', src: main.src, frames: 0,
        model: `/__input/model/${encodeURIComponent(path.basename(sc.model))}`, modelName: path.basename(sc.model),
      }, errors);
      const ref = { width, height, data: refRes.rgba };
      result.renderer ??= refRes.renderer;
      log(`${sc.name}: reference, ${fmtNumber(refRes.stats.triangles)} triangles`);
      const rows = [];
      for (const size of sc.sizes) rows.push(...await measureSize(page, errors, base, size, ref, { frames, rounds, orbit }));
      const at = (key) => rows.find((r) => r.size === 'default' && r.key === key);
      const panels = [{ label: 'REFERENCE', image: ref },
        ...FIGURE.map(([key, label]) => ({ label: `${label} ${at(key).quality.psnr.toFixed(1)}DB`, image: at(key).image }))];
      const fig = sideBySide(panels, pickCrop(ref, [at('dp').image, at('spark').image]));
      const figFile = path.join(outDir, `peers_${sc.name}.png`);
      await writePNG(figFile, fig.width, fig.height, fig.data);
      log(`${sc.name}: ${figFile}`);
      result.scenes.push({
        name: sc.name, sizes: sc.sizes.map((s) => ({ tag: s.tag, flags: s.flags, dps: s.build.report.dps, bytes: s.build.bytes })),
        rows: rows.map((r) => ({
          method: r.key, size: r.size, primitives: r.primitives, bytes: r.bytes, psnr: r.quality.psnr, ssim: r.quality.ssim,
          holes: r.quality.holes, frameMs: r.frameMs, ...(r.key === 'spark' ? { packedBytes: r.stats.packedBytes } : {}),
        })),
        equal: equalQuality(rows),
      });
    }
  } finally {
    if (browser) await browser.close();
    await server.close();
  }
  writeFileSync(path.join(outDir, 'peers.json'), JSON.stringify(result, null, 1) + '\n');
  if (values.json) { process.stdout.write(JSON.stringify(result) + '\n'); return; }
  process.stdout.write(report(result) + (values.markdown ? '' : `\nAll numbers: ${path.join(outDir, 'peers.json')}\n`));
}

/** The three tables (markdown). */
function report(result) {
  const right = (title) => ({ title, right: true });
  const bytesCell = (r) => (r.packedBytes ? `${kb(r.bytes)} (packed ${kb(r.packedBytes)})` : kb(r.bytes));
  const main = markdownTable(
    [{ title: 'scene' }, { title: 'method' }, ...['primitives', 'bytes', 'B / primitive', 'PSNR dB', 'SSIM', 'holes', 'frame ms'].map(right)],
    result.scenes.flatMap((sc) => sc.rows.filter((r) => r.size === 'default').map((r) => [sc.name, labelOf(r.method),
      fmtNumber(r.primitives), bytesCell(r), (r.bytes / r.primitives).toFixed(1), r.psnr.toFixed(2), r.ssim.toFixed(3), String(r.holes), r.frameMs.toFixed(0)])));
  const maxSizes = Math.max(...result.scenes.map((sc) => sc.sizes.length));
  const ladder = markdownTable(
    [{ title: 'scene' }, { title: 'method' }, ...Array.from({ length: maxSizes }, (_, i) => right(`size ${i + 1}: KB / dB / ms`))],
    result.scenes.flatMap((sc) => {
      const order = [...sc.sizes].sort((a, b) => a.dps - b.dps).map((s) => s.tag);
      return METHODS.map((m) => [sc.name, m.label, ...order.map((tag) => {
        const r = sc.rows.find((x) => x.size === tag && x.method === m.key);
        return `${fmtNumber(r.bytes / 1000, 0)} / ${r.psnr.toFixed(1)} / ${r.frameMs.toFixed(0)}`;
      }), ...Array(maxSizes - order.length).fill('')]);
    }));
  const sizesLine = result.scenes.map((sc) => `${sc.name}: ${[...sc.sizes].sort((a, b) => a.dps - b.dps).map((s) => `${s.tag} ${fmtNumber(s.dps)}`).join(', ')}`).join('; ');
  // the ratio DP / peer is exact between sizes, an upper bound where the peer never reaches
  // the PSNR, a lower bound where even its smallest size is better
  const meets = (ratio, p, target) => {
    if (p.bound === 'unreached') return ratio <= target ? 'yes' : '?';
    if (p.bound === 'below') return ratio > target ? 'no' : '?';
    return ratio <= target ? 'yes' : 'no';
  };
  const bound = (p) => ({ interpolated: '', exact: '', below: ' (≤: its smallest size is better)', unreached: '' })[p.bound];
  const peerCell = (p, value) => (p.bound === 'unreached'
    ? `none reaches it (closest: ${labelOf(p.key)}, ${p.psnr.toFixed(1)} dB at ${kb(p.closestBytes)}); every peer > ${value}`
    : `${labelOf(p.key)} ${value}${bound(p)}`);
  const eq = markdownTable(
    [{ title: 'scene' }, { title: 'DP size' }, ...['DPs', 'DP PSNR dB', 'DP KB', 'DP ms'].map(right), { title: 'fewest bytes at that PSNR' },
      ...['bytes × DP / peer', `≤ ${BYTES_TARGET}?`].map(right), { title: 'fastest at that PSNR' }, ...['ms × DP / peer', `≤ ${TIME_TARGET}?`].map(right)],
    result.scenes.flatMap((sc) => sc.equal.map((e) => {
      const bRatio = e.bytes / e.bestBytes.bytes, tRatio = e.ms / e.bestMs.ms;
      const rel = (p) => ({ unreached: '< ', below: '≥ ' })[p.bound] ?? '';
      return [sc.name, e.size, fmtNumber(e.primitives), e.psnr.toFixed(2), fmtNumber(e.bytes / 1000, 0), e.ms.toFixed(0),
        peerCell(e.bestBytes, kb(e.bestBytes.bytes)), `${rel(e.bestBytes)}${bRatio.toFixed(2)}`, meets(bRatio, e.bestBytes, BYTES_TARGET),
        peerCell(e.bestMs, `${e.bestMs.ms.toFixed(0)} ms`), `${rel(e.bestMs)}${tRatio.toFixed(2)}`, meets(tRatio, e.bestMs, TIME_TARGET)];
    })));
  return [
    `Methods at the default build's size, ${result.width}x${result.height}, double-sided, ${result.renderer}; frame ms = median of ${result.rounds} rounds x ${result.frames} frames, the camera turning ${result.orbit}° before each\n\n${main}`,
    `PSNR against bytes (KB / PSNR dB / frame ms at each size; sizes, DPs: ${sizesLine})\n\n${ladder}`,
    `At the DP's PSNR: the peer (SP, RP, EP, Spark, Points) that needs the fewest bytes, and the fastest (interpolated between its sizes)\n\n${eq}`,
  ].join('\n');
}

await main();
