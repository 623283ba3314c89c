// The bare page the headless renderer drives (cli/render.js). It takes the scene, mode and
// view from the query string or from window.dpRender(params), draws one frame at W×H on a
// uniform background, times a few more, and returns the pixels.
//
// params: src (URL of a .dp file) or scene ('sphere:2000', 'torus:32x64', analytic.js),
//   mode (dp dp-exact sp rp ep reference wireframe ku kv mean gauss rho), width, height,
//   view ('az,el,dist'), path (dp_mesh.js), frames (timed frames), model (URL of the model
//   for mode=reference, read by the core: .obj .ply .off .stl .bpt), modelName (its file
//   name, for the format), background ([r,g,b] 0..255), doubleSided, splat options,
//   lights (see rigFor), shininess, ambient, frame (the box the view frames). The peers (mode spark or points, bench/peers.js)
//   take the splats' radii and colours baked for the view: sigmaScale (spark, default
//   SPARK_SIGMA), sizeScale (points, default POINT_SIZE).
import * as THREE from 'three';
import { cutDps } from '../../format/dp_cut.js';
import { DPFileDecoder } from '../../format/dp_file_decoder.js';
import { concatChunks } from '../../format/dp_records.js';
import { analyticScene } from './analytic.js';
import { DEFAULT_FOV, makeCamera, parseView } from './view.js';
import { defaultLights, lightColors, MAX_LIGHTS } from './lights.js';
import { createNormalMapTexture } from './normal_maps.js';
import { DPMesh, expandedCorners } from './dp_mesh.js';
import { createDPDrawable } from './dp_material.js';
import { createReferenceMesh, dominantColors } from './reference_mesh.js';
import { createSplats, SPLAT_NEIGHBOURS } from './splats.js';
import { falseColorRange } from './debug_views.js';
import { MODES, DP_MODES, SPLAT_MODES, DEBUG_MODES, PEER_MODES } from './render_modes.js';
import { shadeSamples } from './sample_shading.js';
import { createSamplePoints } from './sample_points.js';

// The peers' one free size, each the best of a sweep on the analytic sphere:20000 and
// torus:64x128 (PSNR against their exact surfaces; never the shipped models): Spark's
// sigma = SPARK_SIGMA · r and the Points' half-width POINT_SIZE · r, r the distance to
// the 8th nearest sample (the splats' radius)
export const SPARK_SIGMA = 0.4;
export const POINT_SIZE = 0.4;

/**
 * The light rig: the default one of lights.js for the camera, or with p.lights (a list,
 * one entry a light) lights over it, each { diffuse, specular } or { color } (both) and
 * optionally { type, position | direction }; an entry without a place takes that of the
 * default light of its index. p.shininess and p.ambient (a number or [r,g,b]) replace
 * those of the rig.
 */
function rigFor(camera, p) {
  const rig = defaultLights(camera);
  if (Array.isArray(p.lights)) {
    if (p.lights.length < 1 || p.lights.length > MAX_LIGHTS) throw new Error(`lights: between 1 and ${MAX_LIGHTS}, got ${p.lights.length}`);
    rig.lights = p.lights.map((l, i) => {
      const base = l.type || l.position || l.direction ? {} : rig.lights[i];
      if (!base) throw new Error(`lights[${i}]: give its type and position or direction`);
      const out = { ...base, ...l, ...lightColors({ ...base, ...l }) };
      delete out.color;
      return out;
    });
  }
  if (p.shininess !== undefined) rig.shininess = Number(p.shininess);
  if (p.ambient !== undefined) rig.ambient = Array.isArray(p.ambient) ? p.ambient.map(Number) : [0, 1, 2].map(() => Number(p.ambient));
  return rig;
}

// The core (the WebAssembly module the app runs in its worker), loaded on first use: it
// reads the reference model and computes the splat radii.
let corePromise = null;
async function coreCall(fn, ...args) {
  corePromise ??= import('/wasm/dpcore_web.mjs').then((m) => m.default({ print: () => {}, printErr: () => {} }));
  const r = (await corePromise)[fn](...args);
  if (!r.ok) throw new Error(r.error);
  return r;
}

let renderer = null;

function getRenderer(width, height) {
  if (!renderer) {
    THREE.ColorManagement.enabled = false;
    renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true, alpha: false, powerPreference: 'high-performance' });
    renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
    renderer.setPixelRatio(1);
    document.body.appendChild(renderer.domElement);
  }
  renderer.setSize(width, height, true);
  return renderer;
}

async function loadDPs(src) {
  const res = await fetch(src);
  if (!res.ok) throw new Error(`${src}: HTTP ${res.status}`);
  const total = Number(res.headers.get('content-length')) || undefined;
  const dec = new DPFileDecoder({ totalBytes: total });
  const chunks = [];
  const reader = res.body.getReader();
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    chunks.push(...dec.feed(value).chunks);
  }
  dec.end();
  const v2 = dec.hierarchy;
  // version 2: the cut, level 0 where the file is complete
  const dps = v2 ? cutDps(v2.nodes, v2.present, v2.nodeDps) : concatChunks(chunks);
  return { header: dec.header, dps, incomplete: dec.incomplete };
}


async function timeFrames(r, drawFrame, frames) {
  const gl = r.getContext();
  const px = new Uint8Array(4);
  const times = [];
  for (let i = 0; i < frames; i++) {
    const t0 = performance.now();
    await drawFrame(i);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px); // waits for the frame
    times.push(performance.now() - t0);
  }
  return times;
}

function toBase64(u8) {
  let s = '';
  const CH = 0x8000;
  for (let i = 0; i < u8.length; i += CH) s += String.fromCharCode.apply(null, u8.subarray(i, i + CH));
  return btoa(s);
}

const sceneCache = new Map();

async function loadScene(p) {
  const key = p.scene ? `scene:${p.scene}` : `src:${p.src}`;
  if (sceneCache.has(key)) return sceneCache.get(key);
  let out;
  if (p.scene) {
    const sc = analyticScene(p.scene);
    if (!sc) throw new Error(`unknown scene '${p.scene}'`);
    out = { dps: sc.dps, bboxMin: sc.meta.bboxMin, bboxMax: sc.meta.bboxMax, meshFn: sc.mesh, header: null };
  } else if (p.src) {
    const f = await loadDPs(p.src);
    out = { dps: f.dps, bboxMin: f.header.bboxMin, bboxMax: f.header.bboxMax, meshFn: null, header: f.header, incomplete: f.incomplete };
  } else {
    throw new Error('give src (a .dp URL) or scene');
  }
  sceneCache.clear(); // keep one scene
  sceneCache.set(key, out);
  return out;
}

/** Builds everything a frame needs; returns { drawFrame, stats, width, height }. */
async function prepare(p) {
  const width = Number(p.width ?? 800), height = Number(p.height ?? 600);
  const mode = p.mode ?? 'dp';
  if (!MODES.includes(mode) && !PEER_MODES.includes(mode)) throw new Error(`unknown mode '${mode}' (${[...MODES, ...PEER_MODES].join(' ')})`);
  const view = typeof p.view === 'object' && p.view ? p.view : parseView(p.view);
  const bg = p.background ?? [0, 0, 0];
  const { dps, bboxMin, bboxMax, meshFn, incomplete } = await loadScene(p);
  const r = getRenderer(width, height);
  // p.frame ([min, max]): the box the view frames instead of the scene's, so that builds
  // of one model whose boxes differ by a sample are seen from the same camera
  const [frameMin, frameMax] = p.frame ?? [bboxMin, bboxMax];
  const camera = makeCamera(frameMin, frameMax, view, width / height, p.up ?? 'y');
  // a moving camera (dpBenchRun's orbit): the same camera object, which every draw reads
  const moveTo = (v) => camera.copy(makeCamera(frameMin, frameMax, v, width / height, p.up ?? 'y'));
  const rig = rigFor(camera, p);
  const doubleSided = p.doubleSided === true || p.doubleSided === 'true';
  const sort = !(p.sort === false || p.sort === 'false');
  const stats = { mode, primitives: dps.count };
  if (incomplete) stats.incomplete = incomplete; // a version-2 file cut short: its cut is drawn
  let draw;
  if (DP_MODES.includes(mode) || DEBUG_MODES.includes(mode)) {
    const normalMaps = createNormalMapTexture(r, { format: p.mapFormat ?? 'half' });
    const mesh = new DPMesh(dps.count, { path: p.path ?? 'indexed' }).append(dps);
    if (sort) stats.sorted = mesh.sortForView(camera.position.toArray());
    const debug = {};
    if (DEBUG_MODES.includes(mode) && mode !== 'wireframe' && mode !== 'rho') {
      debug.range = falseColorRange(dps, mode);
      stats.falseColorRange = debug.range;
    }
    const dr = await createDPDrawable({
      mode, mesh, rig, normalMaps, doubleSided, debug, shading: p.shading, width, height, bbox: [bboxMin, bboxMax],
      tent: p.tent === undefined ? undefined : Number(p.tent),
      clip: p.clip === undefined ? undefined : !(p.clip === false || p.clip === 'false'),
      // bench/render_bench.js only: time pass 1 alone, or pass 1 from a precomputed mesh
      passOneOnly: p.passOneOnly === true || p.passOneOnly === 'true',
      baselineQuads: p.baselineQuads === true || p.baselineQuads === 'true' ? expandedCorners(dps) : null,
    });
    stats.shading = dr.shading;
    stats.path = mesh.pathName;
    draw = () => dr.draw(r, camera);
  } else if (SPLAT_MODES.includes(mode)) {
    const k = p.splat?.k ?? SPLAT_NEIGHBOURS;
    const t0 = performance.now();
    const radii = (await coreCall('kthNeighbourDistances', dps.position, k)).distances;
    stats.knnMs = performance.now() - t0;
    const splats = await createSplats(dps, { mode, rig, doubleSided, renderer: r, width, height, path: p.path, ...(p.splat ?? {}), radii });
    if (sort) stats.sorted = splats.mesh.sortForView(camera.position.toArray());
    Object.assign(stats, splats.stats);
    draw = () => splats.draw(r, camera);
  } else if (PEER_MODES.includes(mode)) {
    const radii = (await coreCall('kthNeighbourDistances', dps.position, SPLAT_NEIGHBOURS)).distances;
    const { rgb, visible } = shadeSamples(dps, rig, camera.position.toArray(), { doubleSided });
    if (mode === 'spark') {
      const { createSparkSplats } = await import('./spark_splats.js');
      const { center } = camera.userData;
      const sigmaScale = p.sigmaScale === undefined ? SPARK_SIGMA : Number(p.sigmaScale);
      const splats = await createSparkSplats(dps, { renderer: r, radii, rgb, center, sigmaScale });
      Object.assign(stats, splats.stats, { spzBytes: await splats.spzBytes() });
      draw = () => splats.draw(r, camera);
    } else {
      const points = createSamplePoints(dps, { radii, rgb, visible, fov: DEFAULT_FOV, sizeScale: p.sizeScale === undefined ? POINT_SIZE : Number(p.sizeScale) });
      Object.assign(stats, points.stats);
      draw = () => points.draw(r, camera);
    }
  } else {
    let mesh;
    if (p.model) {
      const res = await fetch(p.model);
      if (!res.ok) throw new Error(`${p.model}: HTTP ${res.status}`);
      mesh = (await coreCall('referenceGeometry', new Uint8Array(await res.arrayBuffer()), p.modelName ?? p.model)).reference;
    } else if (meshFn) {
      mesh = meshFn();
    } else {
      throw new Error('mode reference needs a model (the mesh the DPs came from: --model)');
    }
    const { kd, ks } = dominantColors(dps);
    const scene = new THREE.Scene();
    scene.add(await createReferenceMesh(mesh, { rig, kd, ks, doubleSided }));
    stats.triangles = mesh.index ? mesh.index.length / 3 : mesh.position.length / 9;
    draw = () => r.render(scene, camera);
  }
  const clear = new THREE.Color(bg[0] / 255, bg[1] / 255, bg[2] / 255);
  const drawFrame = () => {
    r.setSize(width, height, true);
    r.setClearColor(clear, 1);
    return draw();
  };
  return { drawFrame, stats, width, height, renderer: r, view, moveTo };
}

export async function dpRender(p = {}) {
  const t0 = performance.now();
  const frames = Number(p.frames ?? 3);
  const { drawFrame, stats, width, height, renderer: r } = await prepare(p);
  const tSetup = performance.now();
  await drawFrame(); // the first frame compiles and uploads
  const gl = r.getContext();
  const pixels = new Uint8Array(width * height * 4);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  const tFirst = performance.now();
  const times = frames > 0 ? await timeFrames(r, drawFrame, frames) : [];
  const sorted = [...times].sort((a, b) => a - b);
  return {
    width, height,
    pixels: toBase64(pixels), // RGBA, bottom row first
    frameMs: times,
    medianFrameMs: sorted.length ? sorted[sorted.length >> 1] : null,
    setupMs: tSetup - t0, firstFrameMs: tFirst - tSetup,
    stats,
    renderer: gl.getParameter(gl.getExtension('WEBGL_debug_renderer_info')?.UNMASKED_RENDERER_WEBGL ?? gl.RENDERER),
  };
}

window.dpRender = dpRender;

// Benchmarking (bench/render_bench.js): prepare several configurations, then draw any of
// them on demand, so that the caller can interleave them and read CPU counters between.
const benchPrepared = [];
window.dpBenchPrepare = async (list) => {
  benchPrepared.length = 0;
  for (const p of list) {
    const pr = await prepare(p);
    await pr.drawFrame();
    await timeFrames(pr.renderer, pr.drawFrame, 1);
    pr.framesDrawn = 0;
    benchPrepared.push(pr);
  }
  return benchPrepared.map((pr) => pr.stats);
};
// orbitDeg > 0: the camera turns by orbitDeg about the up axis before every frame, and on
// from where the configuration's last run left it, so each frame is a new view (a renderer
// that sorts or accumulates per view cannot reuse the last frame's)
window.dpBenchRun = async (i, frames, orbitDeg = 0) => {
  const pr = benchPrepared[i];
  const frame = !orbitDeg ? pr.drawFrame : () => {
    pr.framesDrawn++;
    pr.moveTo({ ...pr.view, az: pr.view.az + orbitDeg * pr.framesDrawn });
    return pr.drawFrame();
  };
  return timeFrames(pr.renderer, frame, frames);
};
window.dpReady = true;

// Query-string use: render once and leave the result on window.dpResult.
const q = new URLSearchParams(location.search);
if (q.has('mode') || q.has('src') || q.has('scene')) {
  const params = Object.fromEntries(q.entries());
  if (params.background) params.background = params.background.split(',').map(Number);
  dpRender(params).then((res) => { window.dpResult = res; }, (e) => { window.dpError = String(e && e.stack || e); });
}
