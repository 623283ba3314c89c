// Headless Chromium (SwiftShader) renders of the analytic scenes through the render page:
// DPs against the analytic reference, against the splats at equal primitive count, the
// normal map against eq. 11 per pixel, deferred against forward shading; and the CLI.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import { renderJobs, startStaticServer, openRenderPage, renderInPage } from '../../cli/render.js';
import { compareImages } from '../../cli/compare.js';
import { run, models, tempDir } from '../cli_helpers.js';

const W = 320, H = 240;
let res = {};

const jobs = {
  sphereRef: { input: 'sphere:400', mode: 'reference' },
  sphereDP: { input: 'sphere:400', mode: 'dp' },
  sphereExact: { input: 'sphere:400', mode: 'dp-exact' },
  sphereForward: { input: 'sphere:400', mode: 'dp', shading: 'forward' },
  sphereDeferredZ: { input: 'sphere:400', mode: 'dp', tent: 0, clip: false },
  sphereNoClip: { input: 'sphere:400', mode: 'dp', clip: false },
  sphereEP: { input: 'sphere:400', mode: 'ep' },
  torusRef: { input: 'torus:16x32', mode: 'reference' },
  torusDP: { input: 'torus:16x32', mode: 'dp' },
  torusEP: { input: 'torus:16x32', mode: 'ep' },
  torusSP: { input: 'torus:16x32', mode: 'sp' },
  torusRP: { input: 'torus:16x32', mode: 'rp' },
  torusWire: { input: 'torus:16x32', mode: 'wireframe' },
  torusRho: { input: 'torus:16x32', mode: 'rho' },
};

before(async () => {
  const names = Object.keys(jobs);
  const out = await renderJobs(names.map((n) => ({ width: W, height: H, frames: 1, ...jobs[n] })));
  names.forEach((n, i) => { res[n] = { width: W, height: H, data: out[i].rgba, stats: out[i].stats, ms: out[i].medianFrameMs }; });
});

const cmp = (a, b) => compareImages(res[a], res[b]);

test('DP sphere against the analytic sphere: PSNR, and no holes', () => {
  const r = cmp('sphereDP', 'sphereRef');
  assert.equal(r.holes, 0);
  assert.ok(r.psnr > 27, `PSNR ${r.psnr}`); // measured 29.9 dB
  assert.ok(r.ssim > 0.95, `SSIM ${r.ssim}`);
  // without silhouette clipping the rectangles overrun the silhouette, still no holes
  const n = cmp('sphereNoClip', 'sphereRef');
  assert.equal(n.holes, 0);
  assert.ok(n.psnr > 22 && n.extra > r.extra, `PSNR ${n.psnr}`); // measured 23.5 dB
});

test('at equal primitive count DPs beat the elliptical splats by more than 3 dB', () => {
  const sphere = cmp('sphereDP', 'sphereRef').psnr - cmp('sphereEP', 'sphereRef').psnr;
  const torus = cmp('torusDP', 'torusRef').psnr - cmp('torusEP', 'torusRef').psnr;
  assert.ok(sphere > 3, `sphere: DP − EP = ${sphere} dB`); // measured 6.8
  assert.ok(torus > 3, `torus: DP − EP = ${torus} dB`); // measured 11.3
});

test('the normal maps shade like eq. 11 evaluated per pixel (dp vs dp-exact)', () => {
  const r = cmp('sphereDP', 'sphereExact');
  assert.equal(r.holes + r.extra, 0);
  assert.ok(r.psnr > 40, `PSNR ${r.psnr}`);
});

test('deferred shading reproduces forward shading (z-buffer selection, tent 0)', () => {
  const r = cmp('sphereDeferredZ', 'sphereForward');
  assert.equal(r.holes + r.extra, 0);
  assert.ok(r.psnr > 40, `PSNR ${r.psnr}`);
});

test('splats cover the torus without holes; every mode draws the same silhouette region', () => {
  for (const m of ['torusSP', 'torusRP', 'torusEP', 'torusDP', 'torusWire', 'torusRho']) {
    const r = cmp(m, 'torusRef');
    assert.equal(r.interiorHoles, 0, m);
    assert.ok(r.imagePixels > 0.9 * r.referencePixels, m);
  }
});

test('CLI: render writes a PNG, compare reads two and reports JSON', () => {
  const dir = tempDir();
  const a = path.join(dir, 'a.png'), b = path.join(dir, 'b.png');
  let r = run(['render', 'sphere:300', '-o', a, '--size', '96x72', '--frames', '1', '--json']);
  assert.equal(r.code, 0, r.stderr);
  assert.equal(JSON.parse(r.stdout).mode, 'dp');
  r = run(['render', 'sphere:300', '-o', b, '--size', '96x72', '--frames', '0', '--mode', 'reference']);
  assert.equal(r.code, 0, r.stderr);
  assert.equal(readFileSync(a).subarray(1, 4).toString(), 'PNG');
  r = run(['compare', a, b, '--json']);
  assert.equal(r.code, 0, r.stderr);
  const j = JSON.parse(r.stdout);
  assert.equal(j.holes, 0);
  assert.ok(j.psnr > 18);
  assert.equal(run(['render', 'sphere', '-o', a, '--mode', 'nope']).code, 2);
  assert.equal(run(['render', path.join(dir, 'missing.dp'), '-o', a]).code, 1);
  assert.equal(run(['compare', a]).code, 2);
});

test('CLI: render <model> --mode reference draws the model, framed as its .dp', () => {
  const dir = tempDir();
  const spot = path.join(models, 'spot.obj');
  const size = ['--size', '120x90', '--frames', '0'];
  const own = path.join(dir, 'own.png'), viaDP = path.join(dir, 'via.png'), dp = path.join(dir, 'dp.png');
  let r = run(['render', spot, '-o', own, '--mode', 'reference', '--json', ...size]);
  assert.equal(r.code, 0, r.stderr);
  const report = JSON.parse(r.stdout);
  assert.equal(report.mode, 'reference');
  assert.equal(report.stats.triangles, 5856);
  // the same pixels as the .dp built from it with the model beside it
  const file = path.join(dir, 'spot.dp');
  assert.equal(run(['build', spot, '--no-simplify', '-o', file]).code, 0);
  r = run(['render', file, '--model', spot, '-o', viaDP, '--mode', 'reference', ...size]);
  assert.equal(r.code, 0, r.stderr);
  // pixels, not bytes: each PNG's text chunk names its own input
  const pixels = (f) => PNG.sync.read(readFileSync(f)).data;
  assert.ok(pixels(own).equals(pixels(viaDP)), 'a model renders as its .dp with --model');
  // any mode takes the model: its DPs, built as `diffpoints build` would, cover it
  r = run(['render', spot, '-o', dp, '--json', ...size]);
  assert.equal(r.code, 0, r.stderr);
  assert.equal(JSON.parse(r.stdout).mode, 'dp');
  const c = JSON.parse(run(['compare', dp, own, '--json']).stdout);
  assert.ok(c.referencePixels > 0.1 * 120 * 90, String(c.referencePixels));
  assert.ok(c.holes < 0.01 * c.referencePixels, `${c.holes} holes`);
  assert.equal(run(['render', spot, '--model', spot, '-o', dp]).code, 2, 'a model needs no --model');
  assert.equal(run(['render', file, '-o', dp, '--mode', 'reference']).code, 2, 'a .dp needs its --model for the reference');
});

test('CLI: render draws a version-2 file: level 0 when complete, the cut when cut short', () => {
  const dir = tempDir();
  const spot = path.join(models, 'spot.obj');
  const size = ['--size', '120x90', '--frames', '0'];
  const file = path.join(dir, 'spot.dp'), cut = path.join(dir, 'cut.dp');
  const b = run(['build', spot, '-o', file, '--levels', '3', '--json']);
  assert.equal(b.code, 0, b.stderr);
  const levels = JSON.parse(b.stdout.trim().split('\n').pop()).hierarchy.levels;
  const png = path.join(dir, 'whole.png'), ref = path.join(dir, 'ref.png');
  let r = run(['render', file, '-o', png, '--json', ...size]);
  assert.equal(r.code, 0, r.stderr);
  assert.equal(JSON.parse(r.stdout).primitives, levels[0].dps);
  assert.equal(r.stderr, '');
  assert.equal(run(['render', spot, '-o', ref, '--mode', 'reference', ...size]).code, 0);
  const c = JSON.parse(run(['compare', png, ref, '--json']).stdout);
  assert.ok(c.holes < 0.01 * c.referencePixels, `${c.holes} holes`);
  // a partial download: the coarser levels stand in, and stderr says so
  const bytes = readFileSync(file);
  const header = JSON.parse(run(['inspect', file]).stdout);
  const firstFine = header.nodes.find((n) => n.level === 0);
  writeFileSync(cut, bytes.subarray(0, firstFine.offset + 1));
  r = run(['render', cut, '-o', png, '--json', ...size]);
  assert.equal(r.code, 0, r.stderr);
  assert.match(r.stderr, /incomplete, coarser levels stand in/);
  const drawn = run(['inspect', cut, '--points']).stdout.trim().split('\n').length - 1;
  assert.equal(JSON.parse(r.stdout).primitives, drawn);
  assert.ok(drawn < levels[0].dps, String(drawn));
});

// Two open surfaces, each seen from its concave side (all back faces) and from its convex
// side: a bowl (a triangulated hemisphere, wound and oriented outwards) from above and
// below, and a dish (one bicubic Bézier patch, z = (x² + y²) / 2, whose n = Su × Sv points
// down) from +z and -z. Every mode culls back faces unless asked to draw both sides.
test('every mode has one back-face default: culled, unless double-sided', async () => {
  const dir = tempDir();
  const n = 12, m = 24, v = ['v 0 -1 0'], f = [];
  for (let i = 0; i < n; i++) {
    const t = Math.PI / 2 + (i * Math.PI) / 2 / n; // polar angle from the rim (i = 0) down
    for (let j = 0; j < m; j++) v.push(`v ${Math.sin(t) * Math.cos((2 * Math.PI * j) / m)} ${Math.cos(t)} ${Math.sin(t) * Math.sin((2 * Math.PI * j) / m)}`);
  }
  const at = (i, j) => 2 + i * m + (j % m); // 1-based; the pole is 1
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < m; j++) {
      if (i + 1 < n) f.push(`f ${at(i, j)} ${at(i, j + 1)} ${at(i + 1, j)}`, `f ${at(i, j + 1)} ${at(i + 1, j + 1)} ${at(i + 1, j)}`);
      else f.push(`f ${at(i, j)} ${at(i, j + 1)} 1`);
    }
  }
  const grid = [-1, -1 / 3, 1 / 3, 1], dish = ['1', '3 3'];
  for (const x of grid) for (const y of grid) dish.push(`${x} ${y} ${(x * x + y * y) / 2}`); // rows in x, points in y
  const sources = [
    { file: 'bowl.obj', text: [...v, ...f].join('\n') + '\n', up: 'y' },
    { file: 'dish.bpt', text: dish.join('\n') + '\n', up: 'z' },
  ];
  const w = 96, h = 72, list = [];
  for (const src of sources) {
    const model = path.join(dir, src.file), dp = path.join(dir, `${src.file}.dp`);
    writeFileSync(model, src.text);
    const b = run(['build', model, '--no-simplify', '-o', dp]);
    assert.equal(b.code, 0, b.stderr);
    for (const mode of ['reference', 'dp', 'dp-exact', 'sp', 'rp', 'ep']) {
      for (const view of ['0,90', '0,-90']) {
        for (const doubleSided of [false, true]) list.push({ input: dp, model, up: src.up, mode, view, doubleSided, width: w, height: h, frames: 0 });
      }
    }
  }
  const out = await renderJobs(list);
  const covered = (rgba) => { let k = 0; for (let i = 0; i < rgba.length; i += 4) if (rgba[i] | rgba[i + 1] | rgba[i + 2]) k++; return k; };
  list.forEach((job, i) => {
    const px = covered(out[i].rgba);
    const label = `${path.basename(job.model)}, ${job.mode} from ${job.view}${job.doubleSided ? ', double-sided' : ''}: ${px} px`;
    if (job.view === '0,90' && !job.doubleSided) assert.ok(px < 0.01 * w * h, label);
    else assert.ok(px > 0.15 * w * h, label);
  });
});

// One light, diffuse pure green and specular pure red, no ambient: green where lit, red only
// in the highlight, no blue anywhere; swapping the two colours moves the specular term from
// the red channel to the green one unchanged (the analytic scenes' ks is grey). And the
// default rig written out with one colour a light (the older form) draws the same pixels.
test('each light has its own diffuse and specular colour, in every mode', async (t) => {
  const server = await startStaticServer();
  const { browser, page, errors } = await openRenderPage(server.url);
  try {
    const render = (p) => renderInPage(page, { width: W, height: H, frames: 0, scene: 'sphere:400', ...p }, errors);
    const greenRed = [{ diffuse: [0, 1, 0], specular: [1, 0, 0] }];
    const redGreen = [{ diffuse: [1, 0, 0], specular: [0, 1, 0] }];
    for (const job of [{ mode: 'dp' }, { mode: 'dp', shading: 'forward' }, { mode: 'dp-exact' }, { mode: 'ep' }, { mode: 'sp' }, { mode: 'reference' }]) {
      const name = `${job.mode}${job.shading ? `/${job.shading}` : ''}`;
      const a = (await render({ ...job, lights: greenRed, ambient: 0 })).rgba;
      const b = (await render({ ...job, lights: redGreen, ambient: 0 })).rgba;
      let model = 0, maxBlue = 0, highlight = 0, greenOnly = 0, redest = -1, redestG = 0, swapDiff = 0;
      for (let i = 0; i < a.length; i += 4) {
        if (a[i] + a[i + 1] + a[i + 2] === 0) continue; // background
        model++;
        maxBlue = Math.max(maxBlue, a[i + 2], b[i + 2]);
        if (a[i] >= 40) highlight++;
        if (a[i + 1] >= 40 && a[i] <= 3) greenOnly++;
        if (a[i] > redest) { redest = a[i]; redestG = a[i + 1]; }
        swapDiff = Math.max(swapDiff, Math.abs(a[i] - b[i + 1]));
      }
      t.diagnostic(`${name}: ${model} px, highlight ${highlight}, green only ${greenOnly}, red peak ${redest} (green ${redestG}), swap ${swapDiff}`);
      assert.ok(model > 0.12 * W * H, `${name}: the sphere is drawn (${model} px)`);
      assert.ok(maxBlue <= 2, `${name}: no light is blue, yet blue ${maxBlue}`);
      assert.ok(highlight > 20 && highlight < 0.15 * model, `${name}: a red highlight of ${highlight} of ${model} px`);
      assert.ok(greenOnly > 0.3 * model, `${name}: green diffuse without red on ${greenOnly} of ${model} px`);
      assert.ok(redest > 50 && redestG > 60, `${name}: the highlight (red ${redest}) sits on the lit side (green ${redestG})`);
      assert.ok(swapDiff <= 1, `${name}: the specular term moves with the specular colour (max diff ${swapDiff})`);
    }
    const rigDefault = (await render({ mode: 'dp' })).rgba;
    const rigOneColour = (await render({ mode: 'dp', lights: [{ color: [0.75, 0.75, 0.75] }, { color: [0.35, 0.35, 0.35] }] })).rgba;
    assert.ok(rigDefault.equals(rigOneColour), 'one colour a light is both colours');
  } finally {
    await browser.close();
    await server.close();
  }
});
