// `diffpoints render <file.dp|model|scene> -o out.png [--mode M] [--size WxH] [--view az,el,dist]
//   [--up y|z] [--model mesh.obj|.ply|.bpt] [--double-sided] [--shading S] [--tent T] [--no-clip]
//   [--path P] [--frames N] [--scale N] [--json]`   (docs/RENDERING.md)
// Draws one frame in headless Chromium (SwiftShader WebGL2 unless a GPU is there) through
// web/render/render_page.html, served as the app serves it (server/static_files.js) on
// 127.0.0.1 (ephemeral port), and writes it as a PNG. A scene may be a .dp file, a model
// (built by the core first, as `diffpoints build` would) or an analytic test scene:
// sphere[:N][,eps=E], torus[:UxV][,eps=E].
import { createServer } from 'node:http';
import { mkdtemp, open, realpath, rm, stat, writeFile } from 'node:fs/promises';
import { existsSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { APP_MOUNTS } from '../server/app_server.js';
import { CompressionCache } from '../server/compression.js';
import { serveStatic } from '../server/static_files.js';
import { MODES } from '../web/render/render_modes.js';
import { callCore } from './core_node.js';
import { UsageError, parseNumber, readInput } from './args.js';

export const renderUsage =
  `diffpoints render <file.dp|model|sphere[:N]|torus[:UxV]> -o <out.png> [--mode ${MODES.join('|')}] [--size WxH] [--view az,el[,dist]] [--up y|z] [--model mesh.obj|.ply|.bpt] [--double-sided] [--shading deferred|forward|prepass] [--tent T] [--no-clip] [--path indexed|nonindexed|instanced:K|attributes] [--frames N] [--scale N] [--json]`;

export const CHROMIUM_ARGS = ['--no-sandbox', '--headless=new', '--use-gl=angle', '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'];

const INPUT_PREFIX = '/__input/';

/**
 * The app's static files (server/app_server.js APP_MOUNTS) on 127.0.0.1 (ephemeral port),
 * the render page at /render/render_page.html. `extra` maps URL paths under /__input/
 * (e.g. '/__input/0/scene.dp') to files elsewhere: each is served through a mount of its
 * own real directory that allows that one file, so nothing beside it is served and the
 * static server's no-symlinks-out rule holds. Returns { url, close }.
 */
export async function startStaticServer(extra = {}) {
  const inputs = new Map();
  for (const [urlPath, file] of Object.entries(extra)) {
    if (!urlPath.startsWith(INPUT_PREFIX)) throw new Error(`${urlPath}: render inputs are served under ${INPUT_PREFIX}`);
    const real = await realpath(file).catch(() => { throw new Error(`${file}: cannot read (no such file)`); });
    const name = path.basename(real);
    inputs.set(urlPath, { mounts: [[INPUT_PREFIX, path.dirname(real), (rel) => rel === name]], url: INPUT_PREFIX + encodeURIComponent(name) });
  }
  const inputOf = (urlPath) => {
    try {
      return inputs.get(decodeURIComponent(urlPath));
    } catch {
      return undefined;
    }
  };
  const cache = new CompressionCache();
  const server = createServer((req, res) => {
    const urlPath = req.url.split('?', 1)[0];
    const input = inputOf(urlPath);
    const served = input ? serveStatic(input.mounts, input.url, req, res, cache) : serveStatic(APP_MOUNTS, urlPath, req, res, cache);
    served.then((found) => {
      if (!found) res.writeHead(404, { 'content-type': 'text/plain' }).end('not found\n');
    }, (e) => {
      if (res.headersSent) res.destroy();
      else res.writeHead(500, { 'content-type': 'text/plain' }).end(String(e.message));
    });
  });
  await new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(0, '127.0.0.1', resolve);
  });
  const { port } = server.address();
  const close = () => new Promise((r) => server.close(r));
  return { url: `http://127.0.0.1:${port}`, close };
}

export function chromiumPath() {
  for (const p of [process.env.CHROMIUM_PATH, '/usr/bin/chromium', '/usr/bin/chromium-browser'].filter(Boolean)) {
    if (existsSync(p)) return p;
  }
  throw new Error('Chromium not found (apt-get install -y chromium, or set CHROMIUM_PATH)');
}

/** Launches headless Chromium; returns { browser, page } on the render page, ready. */
export async function openRenderPage(serverUrl, { args = CHROMIUM_ARGS } = {}) {
  const { chromium } = await import('playwright-core');
  const browser = await chromium.launch({ executablePath: chromiumPath(), args, headless: true });
  try {
    const page = await browser.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') errors.push(m.text()); });
    await page.goto(`${serverUrl}/render/render_page.html`);
    await page.waitForFunction(() => window.dpReady === true, null, { timeout: 30000 }).catch(() => {
      throw new Error(`the render page did not load: ${errors.join('; ') || 'timeout'}`);
    });
    return { browser, page, errors };
  } catch (e) {
    await browser.close();
    throw e;
  }
}

/** Runs window.dpRender(params) in the page; returns its result with RGBA top row first. */
export async function renderInPage(page, params, errors = []) {
  const before = errors.length;
  const res = await page.evaluate(async (p) => {
    try { return await window.dpRender(p); } catch (e) { return { error: String(e && e.message || e) }; }
  }, params);
  if (res.error) throw new Error(res.error);
  const fresh = errors.slice(before).filter((e) => /Shader Error|INVALID_|not compiled/.test(e));
  if (fresh.length) throw new Error(`WebGL error while rendering: ${fresh[0].split('\n').slice(0, 12).join(' | ')}`);
  const raw = Buffer.from(res.pixels, 'base64');
  const { width, height } = res;
  const rgba = Buffer.alloc(raw.length);
  for (let y = 0; y < height; y++) raw.copy(rgba, y * width * 4, (height - 1 - y) * width * 4, (height - y) * width * 4);
  delete res.pixels;
  res.rgba = rgba;
  return res;
}

/** Writes RGBA pixels as a PNG; `text` ({ keyword: string }) adds tEXt chunks. */
export async function writePNG(file, width, height, rgba, text = null) {
  const { PNG } = await import('pngjs');
  const png = new PNG({ width, height });
  rgba.copy(png.data);
  let bytes = PNG.sync.write(png);
  if (text) bytes = (await import('../format/png_chunks.js')).addTextChunks(bytes, text);
  await writeFile(file, bytes);
}

export function parseSize(text) {
  const m = /^(\d+)x(\d+)$/.exec(text ?? '');
  if (!m) throw new UsageError(`--size needs WxH, got '${text}'`);
  const w = Number(m[1]), h = Number(m[2]);
  if (w < 1 || h < 1 || w > 8192 || h > 8192) throw new UsageError(`--size out of range: ${text}`);
  return [w, h];
}

export function isSceneName(s) {
  return /^(sphere|torus)(:[0-9x]+)?(,[a-z]+=[0-9.eE+-]+)*$/.test(s);
}

/**
 * Renders several jobs with one browser: jobs = [{ input, model?, mode, width, height, view, ... }].
 * Returns the results in order (rgba, frame times, stats).
 */
export async function renderJobs(jobs) {
  const extra = {};
  const params = jobs.map((j, i) => {
    const p = { mode: j.mode, width: j.width, height: j.height, view: j.view, frames: j.frames ?? 3, path: j.path, doubleSided: j.doubleSided, splat: j.splat, sort: j.sort, shading: j.shading, mapFormat: j.mapFormat, up: j.up, tent: j.tent, clip: j.clip };
    if (isSceneName(j.input) && !existsSync(j.input)) p.scene = j.input;
    else { extra[`/__input/${i}/scene.dp`] = path.resolve(j.input); p.src = `/__input/${i}/scene.dp`; }
    if (j.model) {
      const name = path.basename(j.model);
      extra[`/__input/${i}/${name}`] = path.resolve(j.model);
      p.model = `/__input/${i}/${encodeURIComponent(name)}`;
      p.modelName = name;
    }
    return p;
  });
  const server = await startStaticServer(extra);
  let browser;
  try {
    const opened = await openRenderPage(server.url);
    browser = opened.browser;
    const out = [];
    for (const p of params) out.push(await renderInPage(opened.page, p, opened.errors));
    return out;
  } finally {
    if (browser) await browser.close();
    await server.close();
  }
}

const DP_MAGIC = 'DPTS'; // docs/FORMAT.md

// 'scene' (analytic), 'dp' (by its magic) or 'model' (anything else: the core reads it).
async function inputKind(input) {
  if (isSceneName(input) && !existsSync(input)) return 'scene';
  const info = await stat(input).catch(() => null);
  if (!info || !info.isFile()) throw new Error(`${input}: cannot read (no such file)`);
  const f = await open(input, 'r');
  try {
    const { buffer, bytesRead } = await f.read(Buffer.alloc(4), 0, 4, 0);
    return bytesRead === 4 && buffer.toString('latin1') === DP_MAGIC ? 'dp' : 'model';
  } finally {
    await f.close();
  }
}

export async function renderCommand(argv) {
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: {
      output: { type: 'string', short: 'o' },
      mode: { type: 'string', default: 'dp' },
      size: { type: 'string', default: '800x600' },
      view: { type: 'string' },
      model: { type: 'string' },
      path: { type: 'string' },
      frames: { type: 'string', default: '3' },
      'double-sided': { type: 'boolean', default: false },
      up: { type: 'string', default: 'y' },
      shading: { type: 'string' },
      tent: { type: 'string' },
      'no-clip': { type: 'boolean', default: false },
      scale: { type: 'string', default: '1' },
      json: { type: 'boolean', default: false },
    },
  });
  if (positionals.length !== 1 || !values.output) throw new UsageError(renderUsage);
  if (!['y', 'z'].includes(values.up)) throw new UsageError(`--up must be y or z, got '${values.up}'`);
  if (values.shading !== undefined && !['deferred', 'forward', 'prepass'].includes(values.shading)) {
    throw new UsageError(`--shading must be deferred, forward or prepass, got '${values.shading}'`);
  }
  const tent = values.tent === undefined ? undefined : parseNumber('--tent', values.tent);
  if (tent !== undefined && !(tent >= 0)) throw new UsageError('--tent must be >= 0');
  if (values.path !== undefined && !/^(indexed|nonindexed|attributes|instanced:[1-9][0-9]*)$/.test(values.path)) {
    throw new UsageError(`--path must be indexed, nonindexed, attributes or instanced:K, got '${values.path}'`);
  }
  if (!MODES.includes(values.mode)) throw new UsageError(`--mode must be one of ${MODES.join(' ')}, got '${values.mode}'`);
  // --scale N: N times the pixels of --size, the same framing (a high-resolution still)
  const scale = parseNumber('--scale', values.scale, { integer: true });
  if (scale < 1) throw new UsageError('--scale must be a whole number >= 1');
  const [width, height] = parseSize(values.size).map((x) => x * scale);
  if (width > 8192 || height > 8192) throw new UsageError(`--size ${values.size} at --scale ${scale} is ${width}x${height}, over 8192 px a side`);
  const frames = parseNumber('--frames', values.frames, { integer: true });
  if (frames < 0 || frames > 100) throw new UsageError('--frames must be 0..100');
  if (values.view !== undefined) {
    const { parseView } = await import('../web/render/view.js');
    try { parseView(values.view); } catch (e) { throw new UsageError(e.message); }
  }
  let input = positionals[0], model = values.model;
  const kind = await inputKind(input);
  if (kind === 'model' && model) throw new UsageError(`${input} is a model already: --model is for a .dp file's source`);
  if (kind === 'dp' && values.mode === 'reference' && !model) {
    throw new UsageError('--mode reference of a .dp file needs --model (the mesh or patches it was built from)');
  }
  if (model) {
    const info = await stat(model).catch(() => null);
    if (!info || !info.isFile()) throw new Error(`${model}: cannot read (no such file)`);
  }
  let built = null;
  try {
    if (kind === 'model') {
      // The core reads the model as `diffpoints build` does: its DPs frame the view and give
      // the colours (and in the other modes are what is drawn), so a reference render and
      // a DP render of one model line up pixel for pixel. The reference needs no simplification.
      built = await mkdtemp(path.join(os.tmpdir(), 'diffpoints-render-build-'));
      const { file } = await callCore('build', await readInput(input), input, { simplify: values.mode !== 'reference' }, undefined);
      const dp = path.join(built, 'scene.dp');
      await writeFile(dp, file);
      if (values.mode === 'reference') model = input;
      input = dp;
    }
    const [res] = await renderJobs([{
      input, model, mode: values.mode, width, height, view: values.view, frames, path: values.path,
      doubleSided: values['double-sided'], up: values.up, shading: values.shading, tent,
      clip: values['no-clip'] ? false : undefined,
    }]);
    if (res.stats.incomplete) process.stderr.write(`diffpoints render: ${positionals[0]} is incomplete, coarser levels stand in: ${res.stats.incomplete}\n`);
    await writePNG(values.output, width, height, res.rgba, {
      Software: 'diffpoints render',
      'diffpoints:render': JSON.stringify({ input: path.basename(positionals[0]), mode: values.mode, size: values.size, scale, view: values.view ?? null, up: values.up, primitives: res.stats.primitives }),
    });
    const report = {
      output: values.output, mode: values.mode, width, height, scale, primitives: res.stats.primitives,
      medianFrameMs: res.medianFrameMs, frameMs: res.frameMs, stats: res.stats, renderer: res.renderer,
    };
    if (values.json) process.stdout.write(JSON.stringify(report) + '\n');
    else {
      const ft = res.medianFrameMs === null ? '' : `, median frame ${res.medianFrameMs.toFixed(1)} ms (${frames} timed)`;
      const what = values.mode === 'reference' ? `${res.stats.triangles} triangles` : `${res.stats.primitives} primitives`;
      process.stdout.write(`${values.output}: ${values.mode}, ${what}, ${width}x${height}${ft}\n`);
    }
  } finally {
    if (built) await rm(built, { recursive: true, force: true });
  }
}
