#!/usr/bin/env node
// Decoding speed of the JS .dp decoder (format/dp_decoder.js, with compressed_chunk.js for
// compressed files), in node and in headless Chromium (Playwright, /usr/bin/chromium):
//   node bench/decode_speed.js [--rounds N] <file.dp>...
// Each file is decoded whole (decodeDP: checksums, decoding and the value checks of every
// DP) N times (default 15) after two warm-up decodes; prints the median and best rate in
// million DPs per second, one row a file and runtime, and each runtime's rate on a plain
// loop summing 16 MB (so a loaded machine shows as one).
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { startStaticServer, CHROMIUM_ARGS, chromiumPath } from '../cli/render.js';
import { decodeDP } from '../format/dp_decoder.js';
import { markdownTable } from './markdown_table.js';

const { values, positionals: files } = parseArgs({ allowPositionals: true, options: { rounds: { type: 'string', default: '15' } } });
if (!files.length) {
  console.error('usage: node bench/decode_speed.js [--rounds N] <file.dp>...');
  process.exit(2);
}
const rounds = Number(values.rounds);

// The same loop runs in node and, serialised, in the page.
async function timeDecodes(decode, bytes, rounds) {
  let count = 0;
  for (let w = 0; w < 2; w++) count = decode(bytes).dps.count;
  const ms = [];
  for (let r = 0; r < rounds; r++) {
    const t0 = performance.now();
    decode(bytes);
    ms.push(performance.now() - t0);
  }
  ms.sort((a, b) => a - b);
  return { count, median: ms[ms.length >> 1], best: ms[0] };
}

// The plain loop: a sense of how fast this runtime runs on this machine now.
function byteSumMBs() {
  const a = new Uint8Array(1 << 24);
  let sum = 0;
  const t0 = performance.now();
  for (let i = 0; i < a.length; i++) sum += a[i];
  return sum + a.length / 1e3 / (performance.now() - t0);
}

const rows = [];
const loops = [];
const row = (file, runtime, t, bytes) => rows.push([path.basename(file), runtime, t.count, (bytes / t.count).toFixed(2),
  (t.count / t.median / 1e3).toFixed(1), (t.count / t.best / 1e3).toFixed(1)]);

loops.push(`node ${process.versions.node}: ${byteSumMBs().toFixed(0)} MB/s`);
for (const f of files) {
  const bytes = new Uint8Array(readFileSync(f));
  row(f, `node ${process.versions.node}`, await timeDecodes(decodeDP, bytes, rounds), bytes.length);
}

const { chromium } = await import('playwright-core');
const inputs = Object.fromEntries(files.map((f, i) => [`/__input/${i}/${path.basename(f)}`, f]));
const server = await startStaticServer(inputs);
const browser = await chromium.launch({ executablePath: chromiumPath(), args: CHROMIUM_ARGS, headless: true });
try {
  const page = await browser.newPage();
  await page.goto(`${server.url}/app.css`);
  const version = browser.version();
  loops.push(`Chromium ${version}: ${(await page.evaluate(`(${byteSumMBs.toString()})()`)).toFixed(0)} MB/s`);
  for (const [i, f] of files.entries()) {
    const t = await page.evaluate(async ({ url, rounds, loop }) => {
      const { decodeDP } = await import('/format/dp_decoder.js');
      const bytes = new Uint8Array(await (await fetch(url)).arrayBuffer());
      const timeDecodes = new Function(`return (${loop})`)();
      return { ...(await timeDecodes(decodeDP, bytes, rounds)), bytes: bytes.length };
    }, { url: `/__input/${i}/${encodeURIComponent(path.basename(f))}`, rounds, loop: timeDecodes.toString() });
    row(f, `Chromium ${version}`, t, t.bytes);
  }
} finally {
  await browser.close();
  await server.close();
}
const columns = [{ title: 'file' }, { title: 'runtime' }, { title: 'DPs', right: true }, { title: 'B/DP', right: true },
  { title: 'median M DPs/s', right: true }, { title: 'best M DPs/s', right: true }];
process.stdout.write(markdownTable(columns, rows));
console.log(`plain byte-sum loop: ${loops.join(', ')}`);
