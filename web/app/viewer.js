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
import { concatChunks } from '../render/dp_decoder.js';
import { DPMesh } from '../render/dp_mesh.js';
import { createDPDrawable, loadDPShaders, DP_MODES, DEBUG_MODES } from '../render/dp_material.js';
import { createNormalMapTexture } from '../render/normal_maps.js';
import { createSplats, SPLAT_MODES, SPLAT_NEIGHBOURS } from '../render/splats.js';
import { createReferenceMesh, dominantColors } from '../render/reference_mesh.js';
import { falseColorRange } from '../render/debug_views.js';
import { makeCamera, boundsSphere, DEFAULT_VIEW, DEFAULT_FOV } from '../render/view.js';
import { defaultLights, lightColors, MAX_LIGHTS, DEFAULT_SHININESS, DEFAULT_AMBIENT } from '../render/lights.js';

THREE.ColorManagement.enabled = false; // as render_page.js: colours are linear, unconverted

export const ALL_MODES = [...DP_MODES, ...SPLAT_MODES, 'reference', ...DEBUG_MODES];
export const BASELINES = ['ep', 'rp', 'sp', 'reference', 'dp-exact'];
export const MODE_LABELS = {
  dp: 'DP (normal maps)', 'dp-exact': 'DP exact (eq. 11)', sp: 'SP (squares)', rp: 'RP (rectangles)',
  ep: 'EP (elliptical splats)', reference: 'reference mesh', wireframe: 'debug: rectangles', ku: 'debug: ku',
  kv: 'debug: kv', mean: 'debug: mean curvature', gauss: 'debug: Gauss curvature', rho: 'debug: rho',
};
export const BACKGROUND = [24, 26, 31];
export { MAX_LIGHTS };

const isDPMode = (m) => DP_MODES.includes(m) || DEBUG_MODES.includes(m);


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

  _pane(name) {
    return this.panes.find((p) => p.name === name);
  }

  _visiblePanes() {
    return this.panes.filter((p) => p.name === 'main' || this.split);
  }

  resize() {
    if (!this.ok) return;
    const rect = this.container.getBoundingClientRect();
    const n = this.split ? 2 : 1;
    const w = Math.floor(rect.width / n), h = Math.floor(rect.height);
    let changed = false;
    for (const p of this._visiblePanes()) changed = p.setSize(w, h) || changed;
    this.camera.aspect = Math.max(1, w) / Math.max(1, h);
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
    if (!ALL_MODES.includes(mode)) throw new Error(`unknown mode '${mode}'`);
    this.mode = mode;
    this._updateLabels();
    this.requestDraw();
  }

  setSplit(on, baseline = this.baseline) {
    if (!ALL_MODES.includes(baseline)) throw new Error(`unknown baseline '${baseline}'`);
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

  /** The default view of render_page.js (view.js): az 30, el 20, the bounding sphere fitting the pane. */
  resetCamera(view = null) {
    const sc = this.scene;
    const min = sc ? sc.header.bboxMin : [-1, -1, -1], max = sc ? sc.header.bboxMax : [1, 1, 1];
    if (!view) {
      // fit the bounding sphere in the width too where the pane is narrower than tall
      const half = (DEFAULT_FOV / 2) * Math.PI / 180;
      const hHalf = Math.atan(Math.tan(half) * Math.min(1, this.camera.aspect));
      view = { ...DEFAULT_VIEW, dist: 1 / Math.sin(Math.min(half, hHalf)) };
    }
    const cam = makeCamera(min, max, view, this.camera.aspect, this.up);
    this.camera.position.copy(cam.position);
    this.controls.target.fromArray(cam.userData.center);
    this.camera.lookAt(this.controls.target);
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
    };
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

  /** All chunks are in: the baselines (which need every sample) can be built. */
  endScene() {
    const sc = this.scene;
    if (!sc || sc.complete) return;
    sc.dps = concatChunks(sc.chunks);
    sc.chunks = [];
    sc.complete = true;
    this.requestDraw();
  }

  disposeScene() {
    for (const p of this.panes) p.dispose();
    if (this.scene) this.scene.mesh.dispose();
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
      return { draw: (r, c) => dr.draw(r, c), dispose: () => dr.dispose?.(), primitives: () => mesh.count, unit: 'DPs' };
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
      const m = await createReferenceMesh(mesh, { rig, kd, ks, doubleSided: doubleSided || !!mesh.doubleSided });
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

  _draw() {
    const f = this.frame;
    const sc = this.scene;
    if (sc) {
      const dc = this.camera.position.distanceTo(new THREE.Vector3(...sc.center));
      this.camera.near = Math.max(dc - 1.5 * sc.radius, 1e-3 * dc, 1e-6 * sc.radius);
      this.camera.far = dc + 1.5 * sc.radius;
      this.camera.updateProjectionMatrix();
    }
    this.camera.updateMatrixWorld();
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
    return !f.dirty && !f.scheduled && !f.preparing && !f.inFlight && this._visiblePanes().every((p) => !p.building);
  }

  stats() {
    const sc = this.scene, f = this.frame;
    return {
      mode: this.mode, split: this.split, baseline: this.baseline,
      dps: sc ? sc.loaded : 0, dpCount: sc ? sc.header.dpCount : 0, complete: sc ? sc.complete : false,
      panes: f.last?.drawn ?? [], frameMs: f.ms, draws: f.draws,
    };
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
