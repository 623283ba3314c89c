#!/usr/bin/env node
// Renderer timings, interleaved so that every configuration sees the same machine load:
//   node bench/render_bench.js <file.dp|scene> [--size WxH] [--rounds N] [--frames F] [--json]
//        [--config 'mode=dp,path=indexed,shading=deferred'] ...
//   node bench/render_bench.js <file.dp|scene> --quality [--model mesh|patches] [--out DIR] ...
//        renders the reference and each configuration (default dp, dp-exact, sp, rp, ep) once
//        and prints PSNR / SSIM / holes against the reference (cli/compare.js)
//   --markdown prints either as one markdown table row per input under a header, a column
//        a configuration (docs/RENDERING.md's tables)
// Without --config it times whole frames of DP (deferred, exact, forward) against the
// splats, and the DP rectangles alone (pass 1) on each drawing path against the cheapest
// way to draw them: a precomputed mesh of their corners (baselineQuads). Each round draws every configuration F frames in turn. Prints the
// min and median wall time of a frame and, on Linux, the median CPU time a frame of
// Chromium's GPU process (where SwiftShader rasterises): steadier than wall time when
// other work shares the machine.
import { existsSync, mkdirSync } from 'node:fs';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { startStaticServer, openRenderPage, isSceneName, parseSize, renderJobs, writePNG } from '../cli/render.js';
import { compareImages } from '../cli/compare.js';
import { gpuProcessCpuMs } from './gpu_process_time.js';
import { fmtNumber, markdownTable } from './markdown_table.js';

const DEFAULT_CONFIGS = [
  // whole frames
  'mode=dp',
  'mode=dp-exact',
  'mode=dp,shading=forward',
  'mode=sp',
  'mode=rp',
  'mode=ep',
  // the rectangles alone (deferred pass 1), by drawing path, against a precomputed mesh
  'mode=dp,passOneOnly=true,tent=0,clip=false',
  'mode=dp,passOneOnly=true,tent=0,clip=false,path=nonindexed',
  'mode=dp,passOneOnly=true,tent=0,clip=false,path=instanced:256',
  'mode=dp,passOneOnly=true,tent=0,clip=false,path=instanced:1',
  'mode=dp,passOneOnly=true,tent=0,clip=false,path=attributes',
  'mode=dp,passOneOnly=true,baselineQuads=true',
];

function parseConfig(text) {
  const p = {};
  for (const kv of text.split(',').filter(Boolean)) {
    const [k, v] = kv.split('=');
    if (k.startsWith('splat.')) { p.splat ??= {}; p.splat[k.slice(6)] = Number(v); } else p[k] = v === 'true' ? true : v === 'false' ? false : v;
  }
  return p;
}

const { values, positionals } = parseArgs({
  allowPositionals: true,
  options: {
    size: { type: 'string', default: '800x600' },
    rounds: { type: 'string', default: '5' },
    frames: { type: 'string', default: '2' },
    config: { type: 'string', multiple: true },
    view: { type: 'string' },
    up: { type: 'string', default: 'y' },
    'double-sided': { type: 'boolean', default: false },
    json: { type: 'boolean', default: false },
    markdown: { type: 'boolean', default: false },
    quality: { type: 'boolean', default: false },
    model: { type: 'string' },
    out: { type: 'string' },
  },
});
if (positionals.length !== 1) {
  process.stderr.write('usage: node bench/render_bench.js <file.dp|scene> [--size WxH] [--rounds N] [--frames F] [--view az,el,dist] [--up y|z] [--double-sided] [--config k=v,...]... [--quality [--model M] [--out DIR]] [--json|--markdown]\n');
  process.exit(2);
}
const input = positionals[0];
const [width, height] = parseSize(values.size);
const extra = {};
const base = { width, height, view: values.view, up: values.up, doubleSided: values['double-sided'] };
if (isSceneName(input) && !existsSync(input)) base.scene = input;
else { extra['/__input/bench.dp'] = path.resolve(input); base.src = '/__input/bench.dp'; }
const configs = (values.config ?? (values.quality ? ['mode=dp', 'mode=dp-exact', 'mode=sp', 'mode=rp', 'mode=ep'] : DEFAULT_CONFIGS))
  .map((c) => ({ label: c, params: { ...base, ...parseConfig(c) } }));

if (values.quality) {
  const job = (params) => ({ input, width, height, frames: 1, ...params, view: values.view });
  const list = [job({ ...base, mode: 'reference' }), ...configs.map((c) => job(c.params))];
  if (values.model) list[0].model = values.model;
  const res = await renderJobs(list);
  const ref = { width, height, data: res[0].rgba };
  if (values.out) mkdirSync(values.out, { recursive: true });
  if (values.out) await writePNG(path.join(values.out, 'reference.png'), width, height, res[0].rgba);
  const rows = [];
  for (let i = 0; i < configs.length; i++) {
    const r = compareImages({ width, height, data: res[i + 1].rgba }, ref);
    rows.push({ config: configs[i].label, ...r, primitives: res[i + 1].stats.primitives });
    if (values.out) await writePNG(path.join(values.out, `${i}_${configs[i].params.mode}.png`), width, height, res[i + 1].rgba);
  }
  if (values.json) process.stdout.write(JSON.stringify({ input, width, height, rows: rows.map((r) => ({ ...r, psnr: Number.isFinite(r.psnr) ? r.psnr : 'inf' })) }) + '\n');
  else if (values.markdown) {
    const psnr = (r) => (Number.isFinite(r.psnr) ? r.psnr.toFixed(2) : 'inf');
    process.stdout.write(markdownTable([{ title: 'scene (primitives)' }, ...rows.map((r) => ({ title: r.config }))],
      [[`${input} (${fmtNumber(rows[0]?.primitives ?? 0)})`, ...rows.map((r) => `${psnr(r)} / ${r.ssim.toFixed(3)} / ${r.holes}${r.holes ? ` (${r.interiorHoles})` : ''}`)]]));
  } else {
    process.stdout.write(`${input} at ${width}x${height}, ${rows[0]?.primitives} primitives, against the reference\n`);
    for (const r of rows) {
      process.stdout.write(`${r.config.padEnd(40)} PSNR ${r.psnr.toFixed(2).padStart(6)} dB   SSIM ${r.ssim.toFixed(3)}   holes ${r.holes} (interior ${r.interiorHoles})   extra ${r.extra}\n`);
    }
  }
  process.exit(0);
}
const server = await startStaticServer(extra);
const { browser, page, errors } = await openRenderPage(server.url);
try {
  const rootPid = process.platform === "linux" ? process.pid : undefined; // Chromium runs below this process
  const stats = await page.evaluate(async (list) => window.dpBenchPrepare(list), configs.map((c) => c.params));
  const bad = errors.filter((e) => /Shader Error|INVALID_/.test(e));
  if (bad.length) throw new Error(bad[0].slice(0, 500));
  const rounds = Number(values.rounds);
  const frames = Number(values.frames);
  const wall = configs.map(() => []), cpu = configs.map(() => []);
  for (let k = 0; k < rounds; k++) {
    for (let i = 0; i < configs.length; i++) {
      const c0 = rootPid ? gpuProcessCpuMs(rootPid) : null;
      const ts = await page.evaluate(async ([i, n]) => window.dpBenchRun(i, n), [i, frames]);
      const c1 = rootPid ? gpuProcessCpuMs(rootPid) : null;
      wall[i].push(...ts);
      if (c0 !== null && c1 !== null) cpu[i].push((c1 - c0) / frames);
    }
  }
  const med = (a) => { const s = [...a].sort((x, y) => x - y); return s.length ? s[s.length >> 1] : null; };
  const rows = configs.map((c, i) => ({
    config: c.label, minMs: Math.min(...wall[i]), medianMs: med(wall[i]), frameMs: wall[i],
    gpuCpuMs: cpu[i].length ? med(cpu[i]) : null, primitives: stats[i].primitives, stats: stats[i],
  }));
  if (values.json) process.stdout.write(JSON.stringify({ input, width, height, rounds, rows }) + '\n');
  else if (values.markdown) {
    const cell = (r) => (r.gpuCpuMs === null ? `${r.medianMs.toFixed(0)} (wall)` : r.gpuCpuMs.toFixed(0));
    process.stdout.write(markdownTable([{ title: 'scene (primitives)' }, ...rows.map((r) => ({ title: r.config, right: true }))],
      [[`${input} (${fmtNumber(rows[0]?.primitives ?? 0)})`, ...rows.map(cell)]]));
  } else {
    process.stdout.write(`${input} at ${width}x${height}, ${rows[0]?.primitives} primitives, ${rounds} interleaved rounds (wall ms; GPU-process CPU ms a frame, median)\n`);
    for (const r of rows) {
      const c = r.gpuCpuMs === null ? '' : `   cpu ${r.gpuCpuMs.toFixed(0).padStart(6)} ms`;
      process.stdout.write(`${r.config.padEnd(58)} min ${r.minMs.toFixed(1).padStart(8)}   median ${r.medianMs.toFixed(1).padStart(8)}${c}\n`);
    }
  }
} finally {
  await browser.close();
  await server.close();
}
