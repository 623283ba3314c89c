// Progressive loading of version-2 files (DP hierarchies) in the app, headless Chromium
// (issue 14): each model built as `diffpoints build` does by default (or with --levels N), downloaded at a throttled rate (10 Mbit/s by
// default). Held after 5, 10, 25, 50 and 100% of the bytes: PSNR against the complete
// scene's frame of the same view (the reference here: every node in, no budget), holes (pixels
// of the complete frame's silhouette, eroded by 2 px, that the frame leaves background), DPs
// drawn and the levels of the cut. And the bytes and time until the first frame
// (with the whole model: nothing is drawn before every coarsest node is in), from the
// node table: the byte where the last coarsest node ends.
//
// Each held frame is written to bench/out/progressive/<model>-<percent>.png.
//   node bench/progressive.js [--models teapot,bunny] [--levels N] [--mbit 10]
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { PNG } from 'pngjs';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { holesIn, innerMask, launchBrowser, models as modelDir, openPage, snapshot, startServer, waitLoaded, BACKGROUND } from '../tests/app_helpers.js';
import { run, tempDir } from '../tests/cli_helpers.js';
import { pixelError } from '../web/render/image_error.js';
import { markdownTable } from './markdown_table.js';
import { decodeHierarchy } from '../format/dp_hierarchy_decoder.js';

const { values } = parseArgs({ options: { models: { type: 'string', default: 'teapot,bunny' }, levels: { type: 'string' }, mbit: { type: 'string', default: '10' } } });
const MODELS = { teapot: 'teapot.bpt', bunny: 'stanford-bunny.obj', igea: 'igea.ply', spot: 'spot.obj', fandisk: 'fandisk.obj' };
const FRACTIONS = [0.05, 0.1, 0.25, 0.5, 1];
const perSecond = (Number(values.mbit) * 1e6) / 8;
const dir = tempDir();

const held = async (browser, srv, gate, file) => {
  const { page } = await openPage(browser, srv.base);
  const shots = [];
  for (const f of FRACTIONS) {
    gate.limit = Math.ceil(f * file.length);
    // held there: the page decodes and draws what came, then is idle
    await page.waitForFunction((n) => window.diffpoints?.stats?.bytes >= n && window.diffpoints.viewer.idle, gate.limit, { timeout: 120000, polling: 100 });
    await page.waitForTimeout(300);
    const s = await page.evaluate(() => window.diffpoints.stats);
    shots.push({ f, stats: s, img: await snapshot(page) });
  }
  await waitLoaded(page);
  await page.close();
  return shots;
};

const rows = [];
for (const name of values.models.split(',')) {
  const out = path.join(dir, `${name}.dp`);
  const t0 = performance.now();
  const b = run(['build', path.join(modelDir, MODELS[name]), '-o', out, ...(values.levels ? ['--levels', values.levels] : [])]);
  if (b.code !== 0) throw new Error(b.stderr);
  const buildS = (performance.now() - t0) / 1000;
  const file = readFileSync(out);
  const gate = { limit: 0 };
  const srv = await startServer({ slow: { '/public/scenes/teapot.dp': { perSecond, body: file, allowed: () => gate.limit } } });
  const browser = await launchBrowser();
  try {
    const shots = await held(browser, srv, gate, file);
    const ref = shots[shots.length - 1].img;
    const mask = innerMask(ref, 2);
    const pngDir = path.join(path.dirname(new URL(import.meta.url).pathname), 'out', 'progressive');
    mkdirSync(pngDir, { recursive: true });
    for (const { f, stats, img } of shots) {
      writeFileSync(path.join(pngDir, `${name}-${(100 * f).toFixed(0)}.png`), PNG.sync.write(img));
      const holes = holesIn(img, mask);
      const e = pixelError(img, ref, BACKGROUND);
      rows.push([name, `${(100 * f).toFixed(0)}%`, stats.lod?.bytesLoaded ?? 0, Number.isFinite(e.psnr) ? e.psnr.toFixed(2) : 'ref', holes, stats.lod?.drawn ?? 0, (stats.lod?.levels ?? []).join(',')]);
    }
    // the first frame draws the whole model at its coarsest: once every coarsest node is in
    const { header } = decodeHierarchy(file);
    const top = header.levels.length - 1;
    const wholeAt = header.nodes.filter((n) => n.level === top).reduce((e, n) => Math.max(e, n.offset + n.bytes), header.headerBytes);
    console.log(`${name}: ${file.length} bytes, ${header.nodes.length} nodes, ${header.levels.length} levels (DPs ${header.levels.map((l) => l.dpCount).join(', ')}), built in ${buildS.toFixed(1)} s; ` +
      `the whole model is drawn from byte ${wholeAt} (${((100 * wholeAt) / file.length).toFixed(1)}% of the file, ${((1000 * wholeAt) / perSecond).toFixed(0)} ms at ${values.mbit} Mbit/s)`);
  } finally {
    await browser.close();
    await srv.close();
  }
}
const cols = ['model', 'bytes held at', 'node bytes in', 'PSNR dB vs complete', 'holes', 'DPs drawn', 'levels drawn'];
console.log(markdownTable(cols.map((title, i) => ({ title, right: i > 0 && i < 6 })), rows));
