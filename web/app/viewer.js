// The app's 3D view: one or two panes (DP, and beside it a chosen baseline), each a
// WebGL2 canvas with its own three.js renderer, sharing one camera (OrbitControls) and the
// scene's GPU data. A scene starts with its .dp header and grows chunk by chunk
// (appendChunks) while it streams; the panes are redrawn on demand only — when the
// camera, the mode, the lights or the data change — and a new frame starts only once the
// GPU has finished the previous one (fence), so slow frames (software GL) never queue up
// and the page stays responsive. The drawables come from web/render (the same assembly
// as render_page.js): DP modes and debug views over the streamed DPMesh, SP/RP/EP from
// the same samples once the whole scene is there, the reference mesh from the source.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { concatChunks } from '../../format/dp_records.js';
import { DPMesh } from '../render/dp_mesh.js';
import { createDPDrawable, loadDPShaders } from '../render/dp_material.js';
import { createNormalMapTexture } from '../render/normal_maps.js';
import { createSplats, SPLAT_NEIGHBOURS } from '../render/splats.js';
import { MODES, DP_MODES, SPLAT_MODES, DEBUG_MODES } from '../render/render_modes.js';
import { createReferenceMesh, dominantColors } from '../render/reference_mesh.js';
import { falseColorRange } from '../render/debug_views.js';
import { makeCamera, boundsSphere, DEFAULT_VIEW, DEFAULT_FOV } from '../render/view.js';
import { defaultLights, lightColors, MAX_LIGHTS, DEFAULT_SHININESS, DEFAULT_AMBIENT } from '../render/lights.js';
import { pixelError, heatColor } from '../render/image_error.js';
import { LodScene } from '../lod/lod_scene.js';

THREE.ColorManagement.enabled = false; // as render_page.js: colours are linear, unconverted

export const BASELINES = ['ep', 'rp', 'sp', 'reference', 'dp-exact'];
export const MODE_LABELS = {
  dp: 'DP (normal maps)', 'dp-exact': 'DP exact (eq. 11)', sp: 'SP (squares)', rp: 'RP (rectangles)',
  ep: 'EP (elliptical splats)', reference: 'reference mesh', wireframe: 'debug: rectangles', ku: 'debug: ku',
  kv: 'debug: kv', mean: 'debug: mean curvature', gauss: 'debug: Gauss curvature', rho: 'debug: rho',
};
export const BACKGROUND = [24, 26, 31];
export { MAX_LIGHTS };

const isDPMode = (m) => DP_MODES.includes(m) || DEBUG_MODES.includes(m);

// a tap: shorter and smaller than this; a double tap: two taps this close in time
const DOUBLE_TAP = { ms: 350, px: 12 };

// The canvases follow the device pixel ratio up to 2, and to at most ~2.1 Mpx in all
// (1920×1080): a phone at DPR 3 or a large high-DPI screen would otherwise ask 4–9× the
// fragments of its CSS size, which software GL (SwiftShader) and phone GPUs cannot keep
// interactive.
export const MAX_PIXEL_RATIO = 2;
export const MAX_CANVAS_PIXELS = 1920 * 1080;

/** The pixel ratio for panes of w×h CSS pixels (n of them) at device ratio dpr. */
export function canvasPixelRatio(dpr, w, h, n = 1) {
  const budget = Math.sqrt(MAX_CANVAS_PIXELS / Math.max(1, n * w * h));
  return Math.max(Math.min(1, dpr || 1), Math.min(dpr || 1, MAX_PIXEL_RATIO, budget));
}

function recolor(dps, material) {
  if (!material?.override) return dps;
  const d = material.diffuse.map((x) => Math.round(Math.min(1, Math.max(0, x)) * 255));
  const s = material.specular.map((x) => Math.round(Math.min(1, Math.max(0, x)) * 255));
  const diffuse = new Uint8Array(3 * dps.count), specular = new Uint8Array(3 * dps.count);
  for (let k = 0; k < dps.count; k++) {
    diffuse.set(d, 3 * k);
    specular.set(s, 3 * k);
  }
  return { ...dps, diffuse, specular };
}

/**
 * An app light, { type, position, diffuse, specular }, from one given with both colours,
 * one of them, or the single `color` of older states (both colours).
 */
export function appLight(l) {
  return { type: l.type === 'point' ? 'point' : 'directional', position: [...l.position], ...lightColors(l) };
}

/** The light rig of lights.js from the app's lights ({type, position, diffuse, specular}). */
export function rigOf(lights, shininess = DEFAULT_SHININESS, ambient = DEFAULT_AMBIENT[0]) {
  return {
    lights: lights.slice(0, MAX_LIGHTS).map(appLight).map((l) => (l.type === 'point'
      ? { type: 'point', position: l.position, diffuse: l.diffuse, specular: l.specular }
      : { type: 'directional', direction: l.position, diffuse: l.diffuse, specular: l.specular })),
    ambient: [ambient, ambient, ambient],
    shininess,
  };
}

class Pane {
  constructor(viewer, name) {
    this.viewer = viewer;
    this.name = name;
    this.el = document.createElement('div');
    this.el.className = `pane pane-${name}`;
    this.canvas = document.createElement('canvas');
    this.label = document.createElement('div');
    this.label.className = 'pane-label';
    this.note = document.createElement('div');
    this.note.className = 'pane-note';
    this.el.append(this.canvas, this.label, this.note);
    const gl = this.canvas.getContext('webgl2', {
      antialias: false, preserveDrawingBuffer: true, alpha: false, depth: true, stencil: false,
      powerPreference: 'high-performance',
    });
    if (!gl) throw new Error('WebGL2 is not available in this browser (or it is turned off): the scene cannot be drawn');
    this.gl = gl;
    this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, context: gl, antialias: false, preserveDrawingBuffer: true });
    this.renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
    this.renderer.setPixelRatio(1);
    this.canvas.addEventListener('webglcontextlost', (e) => {
      e.preventDefault();
      viewer.fail('the WebGL context was lost (the GPU was reset or ran out of memory): reload the page');
    });
    this.key = null;
    this.drawable = null;
    this.building = null;
    this.width = 1;
    this.height = 1;
  }

  setSize(w, h) {
    w = Math.max(1, Math.floor(w));
    h = Math.max(1, Math.floor(h));
    if (w === this.width && h === this.height) return false;
    this.width = w;
    this.height = h;
    this.renderer.setSize(w, h, false);
    return true;
  }

  setNote(text) {
    this.note.textContent = text || '';
    this.note.hidden = !text;
  }

  dispose() {
    this.drawable?.dispose?.();
    this.drawable = null;
    this.key = null;
  }
}

export class Viewer {
  /**
   * @param {HTMLElement} container  the element the panes fill
   * @param {{onStats?: Function, onError?: Function, kthNeighbourDistances?: Function}} hooks
   *   kthNeighbourDistances(position, k) → Promise<Float32Array>: the splat radii (the core)
   */
  constructor(container, hooks = {}) {
    this.container = container;
    this.hooks = hooks;
    this.error = null;
    this.mode = 'dp';
    this.split = false;
    this.baseline = 'ep';
    this.difference = null; // the difference pane, when shown
    this.up = 'y';
    this.doubleSided = false;
    this.material = { override: false, diffuse: [0.8, 0.55, 0.35], specular: [0.5, 0.5, 0.5] };
    this.lights = [];
    this.shininess = DEFAULT_SHININESS;
    this.ambient = DEFAULT_AMBIENT[0];
    this.rigVersion = 0;
    this.scene = null;
    this.sceneCounter = 0;
    this.meshCounter = 0;
    this.frame = { dirty: false, scheduled: false, preparing: false, inFlight: false, t0: 0, ms: null, draws: 0 };
    this.background = new THREE.Color(BACKGROUND[0] / 255, BACKGROUND[1] / 255, BACKGROUND[2] / 255);
    this.camera = new THREE.PerspectiveCamera(DEFAULT_FOV, 1, 0.01, 100);
    this.panes = [];
    this.frameListeners = [];
    try {
      this.panes.push(new Pane(this, 'main'));
    } catch (e) {
      this.error = e.message;
      return;
    }
    container.append(this.panes[0].el);
    this.normalMaps = createNormalMapTexture(this.panes[0].renderer);
    this.shaders = loadDPShaders().catch((e) => { this.fail(`the shaders failed to load: ${e.message}`); });
    this._makeControls();
    this._listenForDoubleTap();
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
    this._updateLabels();
  }

  get ok() {
    return !this.error;
  }

  fail(message) {
    this.error = message;
    this.hooks.onError?.(message);
  }

  _makeControls() {
    this.controls?.dispose();
    this.camera.up.set(0, this.up === 'z' ? 0 : 1, this.up === 'z' ? 1 : 0);
    const target = this.controls ? this.controls.target.clone() : new THREE.Vector3();
    this.controls = new OrbitControls(this.camera, this.container);
    this.controls.target.copy(target);
    this.controls.enableDamping = false;
    this.controls.zoomSpeed = 1.2;
    this.controls.addEventListener('change', () => this.requestDraw());
    this.controls.addEventListener('end', () => this.hooks.onCameraEnd?.());
  }

  // A double tap (two short touches close in time and place; touch sends no dblclick) or
  // a double click re-frames the model.
  _listenForDoubleTap() {
    const el = this.container;
    let down = null, lastTap = null;
    el.addEventListener('pointerdown', (e) => {
      if (!e.isPrimary) {
        // a second finger: a pinch or a pan, not a tap
        if (down) down.multi = true;
        lastTap = null;
      } else down = e.pointerType === 'touch' ? { x: e.clientX, y: e.clientY, t: e.timeStamp, id: e.pointerId, multi: false } : null;
    });
    el.addEventListener('pointerup', (e) => {
      const d = down;
      if (!d || e.pointerId !== d.id) return;
      down = null;
      const tap = !d.multi && e.timeStamp - d.t < DOUBLE_TAP.ms && Math.hypot(e.clientX - d.x, e.clientY - d.y) < DOUBLE_TAP.px;
      if (!tap) { lastTap = null; return; }
      if (lastTap && e.timeStamp - lastTap.t < DOUBLE_TAP.ms && Math.hypot(e.clientX - lastTap.x, e.clientY - lastTap.y) < 2 * DOUBLE_TAP.px) {
        lastTap = null;
        this.frameScene();
      } else lastTap = { x: e.clientX, y: e.clientY, t: e.timeStamp };
    });
    el.addEventListener('dblclick', () => this.frameScene());
  }

  _pane(name) {
    return this.panes.find((p) => p.name === name);
  }

  _visiblePanes() {
    return this.panes.filter((p) => p.name === 'main' || this.split);
  }

  resize() {
    if (!this.ok) return;
    const rect = this.container.getBoundingClientRect();
    const n = (this.split ? 2 : 1) + (this.difference ? 1 : 0);
    // side by side, or stacked where app.css stacks them (a phone held upright)
    const stacked = getComputedStyle(this.container).flexDirection === 'column';
    const w = stacked ? rect.width : rect.width / n, h = stacked ? rect.height / n : rect.height;
    const ratio = canvasPixelRatio(devicePixelRatio, w, h, n);
    this.pixelRatio = ratio;
    let changed = false;
    for (const p of this._visiblePanes()) changed = p.setSize(Math.floor(w) * ratio, Math.floor(h) * ratio) || changed;
    if (this.difference) this.difference.size = [Math.floor(w), Math.floor(h)];
    this.camera.aspect = Math.max(1, Math.floor(w)) / Math.max(1, Math.floor(h));
    this.camera.updateProjectionMatrix();
    if (changed) this.requestDraw();
  }

  _updateLabels() {
    for (const p of this.panes) {
      const m = this._paneMode(p);
      p.label.textContent = MODE_LABELS[m] ?? m;
      p.label.hidden = !this.split;
    }
  }

  _paneMode(p) {
    return p.name === 'main' ? this.mode : this.baseline;
  }

  // --- view state ------------------------------------------------------------------------

  setMode(mode) {
    if (!MODES.includes(mode)) throw new Error(`unknown mode '${mode}'`);
    this.mode = mode;
    this._updateLabels();
    this.requestDraw();
  }

  setSplit(on, baseline = this.baseline) {
    if (!MODES.includes(baseline)) throw new Error(`unknown baseline '${baseline}'`);
    this.baseline = baseline;
    this.split = !!on;
    if (this.split && !this._pane('baseline') && this.ok) {
      try {
        const p = new Pane(this, 'baseline');
        this.panes.push(p);
      } catch (e) {
        this.split = false;
        throw e;
      }
    }
    const b = this._pane('baseline');
    if (b) {
      if (this.split) this.container.append(b.el);
      else b.el.remove();
    }
    this.container.classList.toggle('split', this.split);
    this._updateLabels();
    this.resize();
    this.requestDraw();
  }

  /**
   * The difference pane beside the others: the per-pixel error of the main pane's mode
   * against the reference mesh, as a heat map (image_error.js: RMS over RGB, 0 black to
   * 32 of 255 and more pale yellow) with the PSNR over the union of the silhouettes, as
   * `diffpoints compare` measures it. Recomputed once the view has settled.
   */
  setDifference(on) {
    if (!!on === !!this.difference) return;
    if (on) {
      const el = document.createElement('div');
      el.className = 'pane pane-difference';
      const canvas = document.createElement('canvas');
      const label = document.createElement('div');
      label.className = 'pane-label';
      const note = document.createElement('div');
      note.className = 'pane-note';
      note.hidden = true;
      el.append(canvas, label, note);
      this.container.append(el);
      this.difference = { el, canvas, label, note, size: [1, 1], key: null, busy: false, pending: false, again: false, timer: null, last: null };
      this.container.classList.add('difference');
    } else {
      clearTimeout(this.difference.timer);
      this.difference.el.remove();
      this.difference = null;
      this.container.classList.remove('difference');
    }
    this.resize();
    this.requestDraw();
  }

  _scheduleDifference() {
    const d = this.difference;
    if (!d) return;
    clearTimeout(d.timer);
    d.pending = true;
    d.timer = setTimeout(() => {
      if (d.busy) return void (d.again = true); // after this one
      this._updateDifference(d).finally(() => {
        d.pending = false;
        if (d.again) {
          d.again = false;
          this._scheduleDifference();
        }
      });
    }, 150);
  }

  async _updateDifference(d) {
    const sc = this.scene;
    if (d !== this.difference) return;
    const [w, h] = d.size;
    const cam = [...this.camera.matrixWorld.elements, this.camera.aspect].map((x) => x.toFixed(6)).join(',');
    const key = `${this.mode}|${this.doubleSided}|${this.rigVersion}|${sc?.id}|${sc?.meshId}|${sc?.complete}|${w}x${h}|${cam}`;
    if (key === d.key) return;
    const show = (note, label = '') => {
      d.note.textContent = note;
      d.note.hidden = !note;
      d.label.textContent = label;
    };
    if (!sc?.complete) return show('difference: waits for the whole scene…');
    if (!sc.reference) return show('difference: this scene came without its source model — open the model file to compare with it');
    d.busy = true;
    try {
      const { canvas } = await this.renderImage({ width: w, height: h, modes: [this.mode, 'reference'] });
      if (d !== this.difference) return;
      const px = canvas.getContext('2d').getImageData(0, 0, 2 * w, h);
      const half = (k) => {
        const data = new Uint8ClampedArray(4 * w * h);
        for (let y = 0; y < h; y++) data.set(px.data.subarray(4 * (y * 2 * w + k * w), 4 * (y * 2 * w + k * w + w)), 4 * y * w);
        return { width: w, height: h, data };
      };
      const r = pixelError(half(0), half(1), BACKGROUND);
      const heat = new ImageData(w, h);
      for (let p = 0; p < w * h; p++) {
        const c = Number.isNaN(r.error[p]) ? BACKGROUND : heatColor(r.error[p]);
        heat.data.set([c[0], c[1], c[2], 255], 4 * p);
      }
      d.canvas.width = w;
      d.canvas.height = h;
      d.canvas.getContext('2d').putImageData(heat, 0, 0);
      d.key = key;
      d.last = { mode: this.mode, psnr: r.psnr, mse: r.mse, union: r.union, width: w, height: h };
      show('', `|${MODE_LABELS[this.mode] ?? this.mode} − reference|: PSNR ${Number.isFinite(r.psnr) ? `${r.psnr.toFixed(2)} dB` : '∞ (identical)'}`);
    } catch (e) {
      show(`difference: ${e.message}`);
    } finally {
      d.busy = false;
    }
  }

  setUp(up) {
    if (up !== 'y' && up !== 'z') throw new Error(`up must be y or z, got '${up}'`);
    if (up === this.up) return;
    this.up = up;
    this._makeControls();
    this.resetCamera();
  }

  setDoubleSided(on) {
    this.doubleSided = !!on;
    this.requestDraw();
  }

  /**
   * lights: [{type: 'directional'|'point', position: [x,y,z] (towards the light for
   * directional), diffuse: [r,g,b], specular: [r,g,b]}] (0..1); a light with one `color`
   * (older states and links) gets it for both.
   */
  setLights(lights, shininess = this.shininess, ambient = this.ambient) {
    if (!lights.length) throw new Error('at least one light');
    this.lights = lights.slice(0, MAX_LIGHTS).map(appLight);
    this.shininess = shininess;
    this.ambient = ambient;
    this.rigVersion++;
    this.requestDraw();
  }

  /** The default rig of lights.js for the current camera (world space from then on). */
  defaultLightsForView() {
    this.camera.updateMatrixWorld(true);
    const cam = this.camera.clone();
    cam.userData.radius = this.scene?.radius ?? 1;
    const rig = defaultLights(cam);
    return rig.lights.map((l) => appLight({ ...l, position: l.type === 'point' ? l.position : l.direction }));
  }

  setMaterial(material) {
    this.material = { override: !!material.override, diffuse: [...material.diffuse], specular: [...material.specular] };
    const sc = this.scene;
    if (sc) {
      // repack the DPs with the new colours
      const old = sc.mesh;
      sc.mesh = new DPMesh(sc.header.dpCount);
      if (sc.complete) sc.mesh.append(recolor(sc.dps, this.material));
      else for (const c of sc.chunks) sc.mesh.append(recolor(c, this.material));
      sc.meshId = ++this.meshCounter;
      sc.effective = null;
      old.dispose();
    }
    this.requestDraw();
  }

  getCameraState() {
    return { position: this.camera.position.toArray(), target: this.controls.target.toArray() };
  }

  setCameraState({ position, target }) {
    this.camera.position.fromArray(position);
    this.controls.target.fromArray(target);
    this.camera.lookAt(this.controls.target);
    this.controls.update();
    this.requestDraw();
  }

  /** Camera distance, in bounding-sphere radii, at which the sphere fits the pane's height and width. */
  _fitDistance() {
    const half = (DEFAULT_FOV / 2) * Math.PI / 180;
    const hHalf = Math.atan(Math.tan(half) * Math.min(1, this.camera.aspect));
    return 1 / Math.sin(Math.min(half, hHalf));
  }

  /** The default view of render_page.js (view.js): az 30, el 20, the bounding sphere fitting the pane. */
  resetCamera(view = null) {
    const sc = this.scene;
    const min = sc ? sc.header.bboxMin : [-1, -1, -1], max = sc ? sc.header.bboxMax : [1, 1, 1];
    view ??= { ...DEFAULT_VIEW, dist: this._fitDistance() };
    const cam = makeCamera(min, max, view, this.camera.aspect, this.up);
    this.camera.position.copy(cam.position);
    this.controls.target.fromArray(cam.userData.center);
    this.camera.lookAt(this.controls.target);
    this.controls.update();
    this.requestDraw();
  }

  /**
   * Re-frames the model (a double tap or double click): the orbit target back at the
   * centre of its bounding sphere and the sphere fitting the pane, seen from where the
   * camera looks now.
   */
  frameScene() {
    const sc = this.scene;
    const center = new THREE.Vector3(...(sc ? sc.center : [0, 0, 0]));
    const dir = this.camera.position.clone().sub(this.controls.target);
    if (dir.lengthSq() === 0) dir.set(0, 0, 1);
    dir.setLength(this._fitDistance() * (sc ? sc.radius : 1));
    this.controls.target.copy(center);
    this.camera.position.copy(center).add(dir);
    this.camera.lookAt(center);
    this.controls.update();
    this.requestDraw();
  }

  // --- the scene --------------------------------------------------------------------------

  /**
   * A new scene from its .dp header; its DPs follow with appendChunks.
   * opts: { name, up, doubleSided, camera, lights, shininess, ambient, keepView, reference }
   * (reference: async () => mesh for the reference mode, or null)
   */
  beginScene(header, opts = {}) {
    this.disposeScene();
    const { center, radius } = boundsSphere(header.bboxMin, header.bboxMax);
    this.scene = {
      id: ++this.sceneCounter, header, name: opts.name ?? 'scene',
      mesh: new DPMesh(header.dpCount), meshId: ++this.meshCounter,
      chunks: [], loaded: 0, dps: null, effective: null, complete: false,
      center, radius, reference: opts.reference ?? null, referenceMesh: null, radii: null,
      lod: null,
    };
    // a version-2 file: a hierarchy, drawn by level of detail
    if (header.version === 2) this.scene.lod = new LodScene(header, this.scene.mesh, { budget: this.budget ?? Infinity });
    if (!opts.keepView) {
      if (opts.up) {
        this.up = opts.up;
        this._makeControls();
      }
      if (opts.doubleSided !== undefined) this.doubleSided = !!opts.doubleSided;
      if (opts.camera) this.setCameraState(opts.camera);
      else this.resetCamera();
      this.setLights(opts.lights ?? this.defaultLightsForView(), opts.shininess ?? this.shininess, opts.ambient ?? this.ambient);
    }
    this.requestDraw();
    return this.scene;
  }

  appendChunks(chunks) {
    const sc = this.scene;
    if (!sc) return;
    for (const c of chunks) {
      sc.mesh.append(recolor(c, this.material));
      sc.chunks.push(c);
      sc.loaded += c.count;
    }
    this.requestDraw();
  }

  /** Nodes of a version-2 scene (format/dp_hierarchy_decoder.js): drawn as its cut allows. */
  appendNodes(results) {
    const sc = this.scene;
    if (!sc?.lod) return;
    sc.lod.add(results.map((r) => (r.dps ? { ...r, dps: recolor(r.dps, this.material) } : r)));
    sc.loaded = sc.mesh.count;
    this.requestDraw();
  }

  /** Caps the DPs a version-2 scene draws (web/lod/view_cut.js). */
  setBudget(budget) {
    this.budget = budget;
    if (this.scene?.lod) this.scene.lod.budget = budget;
    this.requestDraw();
  }

  /** All chunks are in: the baselines (which need every sample) can be built. */
  endScene() {
    const sc = this.scene;
    if (!sc || sc.complete) return;
    sc.dps = sc.lod ? sc.lod.cutDps() : concatChunks(sc.chunks);
    sc.chunks = [];
    sc.complete = true;
    this.requestDraw();
  }

  disposeScene() {
    for (const p of this.panes) p.dispose();
    if (this.scene) this.scene.mesh.dispose();
    this.scene?.lod?.fetcher?.stop();
    this.scene = null;
  }

  _effective(sc) {
    sc.effective ??= recolor(sc.dps, this.material);
    return sc.effective;
  }

  // --- drawing ----------------------------------------------------------------------------

  _keyFor(p, mode) {
    const sc = this.scene;
    if (!sc) return 'none';
    const base = `${mode}|${this.doubleSided}|${this.rigVersion}|${sc.id}`;
    if (DP_MODES.includes(mode)) return `${base}|${sc.meshId}`;
    if (DEBUG_MODES.includes(mode)) return `${base}|${sc.meshId}|${sc.complete}`;
    if (mode === 'ep') return `${base}|${sc.meshId}|${sc.complete}|${p.width}x${p.height}`;
    return `${base}|${sc.meshId}|${sc.complete}`;
  }

  async _buildDrawable(p, mode) {
    const sc = this.scene;
    if (!sc) return { note: '' };
    const rig = rigOf(this.lights, this.shininess, this.ambient);
    const doubleSided = this.doubleSided;
    await this.shaders;
    if (isDPMode(mode)) {
      const debug = {};
      if (DEBUG_MODES.includes(mode) && mode !== 'wireframe' && mode !== 'rho') {
        const dps = sc.complete ? sc.dps : { count: sc.loaded, ...concatKuKv(sc.chunks) };
        if (dps.count) debug.range = falseColorRange(dps, mode);
      }
      const mesh = sc.mesh;
      const dr = await createDPDrawable({
        mode, mesh, rig, normalMaps: this.normalMaps, doubleSided, debug, width: p.width, height: p.height,
        bbox: [sc.header.bboxMin, sc.header.bboxMax],
      });
      return { draw: (r, c) => dr.draw(r, c), dispose: () => dr.dispose?.(), primitives: () => mesh.drawnCount, unit: 'DPs' };
    }
    if (SPLAT_MODES.includes(mode)) {
      if (!sc.complete) return { note: `${MODE_LABELS[mode]}: waits for the whole scene…` };
      if (!this.hooks.kthNeighbourDistances) return { note: `${MODE_LABELS[mode]}: needs the core for its radii` };
      sc.radii ??= this.hooks.kthNeighbourDistances(sc.dps.position, SPLAT_NEIGHBOURS);
      let radii;
      try {
        radii = await sc.radii;
      } catch (e) {
        sc.radii = null; // asked again the next time (a cancelled build restarts the core)
        return { note: `${MODE_LABELS[mode]}: ${e.message}` };
      }
      const dps = this._effective(sc);
      const sp = await createSplats(dps, { mode, rig, doubleSided, renderer: p.renderer, width: p.width, height: p.height, radii });
      return { draw: (r, c) => sp.draw(r, c), dispose: () => sp.dispose(), primitives: () => dps.count, unit: 'splats' };
    }
    if (mode === 'reference') {
      if (!sc.reference) return { note: 'reference: this scene came without its source model — open the model file to compare with it' };
      if (!sc.complete) return { note: 'reference: waits for the whole scene…' };
      sc.referenceMesh ??= sc.reference();
      let mesh;
      try {
        mesh = await sc.referenceMesh;
      } catch (e) {
        return { note: `reference: ${e.message}` };
      }
      if (!mesh || !mesh.position?.length || (mesh.index && !mesh.index.length)) return { note: 'reference: the source has no triangles to draw' };
      const { kd, ks } = this.material.override ? { kd: this.material.diffuse, ks: this.material.specular } : dominantColors(sc.dps);
      const scene = new THREE.Scene();
      const m = await createReferenceMesh(mesh, { rig, kd, ks, doubleSided });
      scene.add(m);
      const triangles = mesh.index ? mesh.index.length / 3 : mesh.position.length / 9;
      return {
        draw: (r, c) => r.render(scene, c),
        dispose: () => { m.geometry.dispose(); m.material.dispose(); },
        primitives: () => triangles, unit: 'triangles',
      };
    }
    throw new Error(`unknown mode '${mode}'`);
  }

  /**
   * Makes sure pane p has the drawable its mode needs. DP modes are awaited (they are
   * quick, and the first streamed frame needs them); the baselines (splat radii in a
   * worker, the reference mesh) are built in the background while the pane says so, and
   * a redraw follows when they are ready — the other pane and the camera do not wait.
   */
  _prepare(p) {
    const mode = this._paneMode(p);
    const key = this._keyFor(p, mode);
    if (p.key === key) return null;
    if (p.building?.key !== key) {
      const install = (d) => {
        if (p.building?.key !== key) { d.dispose?.(); return; } // superseded
        if (p.drawable !== d) p.drawable?.dispose?.();
        p.drawable = d;
        p.key = key;
        p.building = null;
        p.setNote(d.note);
        if (!isDPMode(mode)) this.requestDraw(); // a DP drawable is awaited by the frame itself
      };
      const promise = this._buildDrawable(p, mode).then(install, (e) => install({ note: `${MODE_LABELS[mode] ?? mode}: ${e.message}` }));
      p.building = { key, promise };
    }
    if (isDPMode(mode)) return p.building.promise;
    if (!p.drawable?.pending) {
      p.drawable?.dispose?.();
      p.drawable = { note: `${MODE_LABELS[mode] ?? mode}: preparing…`, pending: true };
      p.setNote(p.drawable.note);
    }
    return null;
  }

  requestDraw() {
    this.frame.dirty = true;
    this._schedule();
  }

  _schedule() {
    const f = this.frame;
    if (!this.ok || f.scheduled || f.inFlight || f.preparing) return;
    f.scheduled = true;
    requestAnimationFrame(() => this._tick());
  }

  async _tick() {
    const f = this.frame;
    f.scheduled = false;
    if (!f.dirty) return this._emitIdle();
    await this.drawNow();
  }

  /** Prepares what the visible panes need and draws them now (not waiting for a frame). */
  async drawNow() {
    const f = this.frame;
    if (!this.ok) return;
    f.dirty = false;
    f.preparing = true;
    try {
      await Promise.all(this._visiblePanes().map((p) => this._prepare(p)));
    } finally {
      f.preparing = false;
    }
    if (!this.ok) return;
    this._draw();
  }

  // near and far planes that hold the bounding sphere
  _clipPlanes(camera) {
    const sc = this.scene;
    if (sc) {
      const dc = camera.position.distanceTo(new THREE.Vector3(...sc.center));
      camera.near = Math.max(dc - 1.5 * sc.radius, 1e-3 * dc, 1e-6 * sc.radius);
      camera.far = dc + 1.5 * sc.radius;
      camera.updateProjectionMatrix();
    }
    camera.updateMatrixWorld();
  }

  _draw() {
    const f = this.frame;
    const sc = this.scene;
    this._clipPlanes(this.camera);
    sc?.lod?.update(this.camera, this._pane('main').height);
    f.t0 = performance.now();
    const fences = [];
    const drawn = [];
    for (const p of this._visiblePanes()) {
      const r = p.renderer;
      r.setRenderTarget(null);
      r.setClearColor(this.background, 1);
      const d = p.drawable;
      if (d?.draw) {
        d.draw(r, this.camera);
        drawn.push({ pane: p.name, mode: this._paneMode(p), primitives: d.primitives(), unit: d.unit });
      } else {
        r.clear(true, true, false);
        drawn.push({ pane: p.name, mode: this._paneMode(p), primitives: 0, unit: '' });
      }
      const gl = p.gl;
      const sync = gl.fenceSync ? gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0) : null;
      gl.flush();
      if (sync) fences.push({ gl, sync });
    }
    f.draws++;
    f.last = { drawn, dps: sc ? sc.loaded : 0, complete: sc ? sc.complete : false };
    for (const l of this.frameListeners) l(f.last);
    f.inFlight = true;
    const finish = () => {
      f.inFlight = false;
      f.ms = performance.now() - f.t0;
      this._scheduleDifference();
      this.hooks.onStats?.(this.stats());
      if (f.dirty) this._schedule();
      else this._emitIdle();
    };
    if (!fences.length) return finish();
    const poll = () => {
      const done = fences.every(({ gl, sync }) => gl.getSyncParameter(sync, gl.SYNC_STATUS) === gl.SIGNALED || gl.isContextLost());
      if (!done) return void setTimeout(poll, 2);
      for (const { gl, sync } of fences) gl.deleteSync(sync);
      finish();
    };
    setTimeout(poll, 0);
  }

  _emitIdle() {
    this.hooks.onStats?.(this.stats());
  }

  /** Nothing waiting to be drawn, nothing being prepared, the last frame finished. */
  get idle() {
    const f = this.frame;
    const d = this.difference;
    return !f.dirty && !f.scheduled && !f.preparing && !f.inFlight && this._visiblePanes().every((p) => !p.building) && !(d && (d.pending || d.busy));
  }

  stats() {
    const sc = this.scene, f = this.frame;
    return {
      mode: this.mode, split: this.split, baseline: this.baseline,
      dps: sc ? sc.loaded : 0, dpCount: sc ? sc.header.dpCount : 0, complete: sc ? sc.complete : false,
      lod: sc?.lod ? sc.lod.stats() : null,
      panes: f.last?.drawn ?? [], frameMs: f.ms, draws: f.draws, difference: this.difference?.last ?? null,
    };
  }

  /**
   * Renders the view off-screen at any size: each pane of `panes` ('visible' or 'main')
   * at width×height pixels (the camera's aspect follows), in tiles of at most `maxTile`
   * pixels a side and never more than the GPU's render-buffer, texture and viewport
   * limits, each tile a view offset of the full frustum (so the tiles join exactly).
   * Resolves { canvas (2D, panes side by side), tiles, tile }. The panes' canvases serve
   * as the tiles' drawing buffers and are given back, redrawn, before anything is shown.
   */
  async renderImage({ width, height, panes = 'visible', modes = null, maxTile = 4096 }) {
    if (!this.ok) throw new Error(this.error);
    // modes: those modes side by side, all drawn by the main pane's renderer
    const main = this._pane('main');
    const jobs = modes ? modes.map((mode) => ({ pane: main, mode }))
      : (panes === 'main' ? [main] : this._visiblePanes()).map((p) => ({ pane: p, mode: this._paneMode(p) }));
    const list = [...new Set(jobs.map((j) => j.pane))];
    const gl = main.gl;
    const limit = Math.min(gl.getParameter(gl.MAX_RENDERBUFFER_SIZE), gl.getParameter(gl.MAX_TEXTURE_SIZE), ...gl.getParameter(gl.MAX_VIEWPORT_DIMS));
    const tile = Math.max(16, Math.min(maxTile, limit));
    const tw = Math.min(tile, width), th = Math.min(tile, height);
    // every tile is tw×th (the last ones reach past the image's edge), so one drawable a pane serves them all
    const drawables = [];
    for (const { pane: p, mode } of jobs) {
      const d = await this._buildDrawable({ ...p, width: tw, height: th, renderer: p.renderer }, mode);
      if (!d.draw) {
        for (const x of drawables) x.dispose?.();
        throw new Error(d.note || `${MODE_LABELS[mode] ?? mode}: nothing to draw yet`);
      }
      drawables.push(d);
    }
    const out = document.createElement('canvas');
    out.width = width * jobs.length;
    out.height = height;
    const ctx = out.getContext('2d');
    const camera = this.camera.clone();
    camera.aspect = width / height;
    this._clipPlanes(camera);
    let tiles = 0;
    try {
      jobs.forEach(({ pane: p }, k) => {
        const r = p.renderer;
        r.setSize(tw, th, false);
        if (p.gl.drawingBufferWidth !== tw || p.gl.drawingBufferHeight !== th) {
          throw new Error(`the browser gave a ${p.gl.drawingBufferWidth}×${p.gl.drawingBufferHeight} drawing buffer for a ${tw}×${th} tile`);
        }
        r.setRenderTarget(null);
        r.setClearColor(this.background, 1);
        for (let y = 0; y < height; y += th) {
          for (let x = 0; x < width; x += tw) {
            camera.setViewOffset(width, height, x, y, tw, th);
            drawables[k].draw(r, camera);
            ctx.drawImage(p.canvas, 0, 0, Math.min(tw, width - x), Math.min(th, height - y), k * width + x, y, Math.min(tw, width - x), Math.min(th, height - y));
            tiles++;
          }
        }
      });
    } finally {
      for (const d of drawables) d.dispose?.();
      for (const p of list) {
        p.renderer.setSize(p.width, p.height, false);
        if (p.drawable?.draw) p.drawable.draw(p.renderer, this.camera);
        else p.renderer.clear(true, true, false);
      }
      this.requestDraw();
    }
    return { canvas: out, tiles, tile: [tw, th] };
  }

  /** A canvas holding what the visible panes show, side by side. */
  snapshotCanvas() {
    const panes = this._visiblePanes();
    const out = document.createElement('canvas');
    out.width = panes.reduce((s, p) => s + p.canvas.width, 0);
    out.height = Math.max(...panes.map((p) => p.canvas.height));
    const ctx = out.getContext('2d');
    let x = 0;
    for (const p of panes) {
      ctx.drawImage(p.canvas, x, 0);
      x += p.canvas.width;
    }
    return out;
  }
}

function concatKuKv(chunks) {
  const n = chunks.reduce((s, c) => s + c.count, 0);
  const ku = new Float32Array(n), kv = new Float32Array(n);
  let at = 0;
  for (const c of chunks) {
    ku.set(c.ku, at);
    kv.set(c.kv, at);
    at += c.count;
  }
  return { ku, kv };
}
