// The app's 3D view: one or two panes (DP, and beside it a chosen baseline; pane.js) and
// optionally the difference pane (difference_pane.js), sharing one camera (orbit_camera.js)
// and the scene's GPU data (streamed_scene.js). A scene starts with its .dp header and
// grows chunk by chunk (appendChunks) while it streams; each pane shows the drawable of its
// mode (drawables.js), made anew only when what it depends on changes, and the panes are
// redrawn on demand only (frame_loop.js).
import * as THREE from 'three';
import { createNormalMapTexture } from '../render/normal_maps.js';
import { loadDPShaders } from '../render/dp_material.js';
import { MODES } from '../render/render_modes.js';
import { defaultLights, MAX_LIGHTS, DEFAULT_SHININESS, DEFAULT_AMBIENT } from '../render/lights.js';
import { appLight, rigOf } from './app_lights.js';
import { BACKGROUND } from './background.js';
import { canvasPixelRatio } from './canvas_pixel_ratio.js';
import { DifferencePane } from './difference_pane.js';
import { listenForDoubleTap } from './double_tap.js';
import { buildDrawable, drawableKey, isDPMode } from './drawables.js';
import { FrameLoop } from './frame_loop.js';
import { modeLabel } from './mode_labels.js';
import { OrbitCamera, clipPlanes } from './orbit_camera.js';
import { Pane } from './pane.js';
import { panesSideBySide, renderTiles } from './pane_images.js';
import { StreamedScene } from './streamed_scene.js';

THREE.ColorManagement.enabled = false; // as render_page.js: colours are linear, unconverted

export class Viewer {
  /**
   * @param {HTMLElement} container  the element the panes fill
   * @param {{onStats?: Function, onError?: Function, onCameraEnd?: Function, kthNeighbourDistances?: Function}} hooks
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
    this.doubleSided = false;
    this.material = { override: false, diffuse: [0.8, 0.55, 0.35], specular: [0.5, 0.5, 0.5] };
    this.lights = [];
    this.shininess = DEFAULT_SHININESS;
    this.ambient = DEFAULT_AMBIENT[0];
    this.rigVersion = 0;
    this.scene = null;
    this.background = new THREE.Color(BACKGROUND[0] / 255, BACKGROUND[1] / 255, BACKGROUND[2] / 255);
    this.panes = [];
    this.frameListeners = [];
    this.lastFrame = null; // { drawn: [{ pane, mode, primitives, unit }], dps, complete }
    this.loop = new FrameLoop({
      canDraw: () => this.ok,
      prepare: () => Promise.all(this._visiblePanes().map((p) => this._prepare(p))),
      draw: () => this._draw(),
      finished: () => {
        this.difference?.schedule();
        this.hooks.onStats?.(this.stats());
      },
      idle: () => this.hooks.onStats?.(this.stats()),
    });
    this.orbit = new OrbitCamera(container, { onChange: () => this.requestDraw(), onEnd: () => this.hooks.onCameraEnd?.() });
    try {
      this.panes.push(this._newPane('main'));
    } catch (e) {
      this.error = e.message;
      return;
    }
    container.append(this.panes[0].el);
    this.normalMaps = createNormalMapTexture(this.panes[0].renderer);
    this.shaders = loadDPShaders().catch((e) => { this.fail(`the shaders failed to load: ${e.message}`); });
    listenForDoubleTap(container, () => this.frameScene());
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
    this._updateLabels();
  }

  get ok() {
    return !this.error;
  }

  get camera() {
    return this.orbit.camera;
  }

  get controls() {
    return this.orbit.controls;
  }

  get up() {
    return this.orbit.up;
  }

  fail(message) {
    this.error = message;
    this.hooks.onError?.(message);
  }

  _newPane(name) {
    return new Pane(name, () => this.fail('the WebGL context was lost (the GPU was reset or ran out of memory): reload the page'));
  }

  _pane(name) {
    return this.panes.find((p) => p.name === name);
  }

  _visiblePanes() {
    return this.panes.filter((p) => p.name === 'main' || this.split);
  }

  _paneMode(p) {
    return p.name === 'main' ? this.mode : this.baseline;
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
    this.orbit.setAspect(Math.max(1, Math.floor(w)) / Math.max(1, Math.floor(h)));
    if (changed) this.requestDraw();
  }

  _updateLabels() {
    for (const p of this.panes) {
      p.label.textContent = modeLabel(this._paneMode(p));
      p.label.hidden = !this.split;
    }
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
        this.panes.push(this._newPane('baseline'));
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

  /** The difference pane (difference_pane.js) beside the others, or not. */
  setDifference(on) {
    if (!!on === !!this.difference) return;
    if (on) {
      this.difference = new DifferencePane(this.container, {
        mode: () => this.mode,
        scene: () => this.scene,
        viewKey: () => {
          const cam = [...this.camera.matrixWorld.elements, this.camera.aspect].map((x) => x.toFixed(6)).join(',');
          return `${this.doubleSided}|${this.rigVersion}|${cam}`;
        },
        render: (width, height, modes) => this.renderImage({ width, height, modes }),
      });
    } else {
      this.difference.remove();
      this.difference = null;
    }
    this.container.classList.toggle('difference', !!this.difference);
    this.resize();
    this.requestDraw();
  }

  setUp(up) {
    if (up !== 'y' && up !== 'z') throw new Error(`up must be y or z, got '${up}'`);
    if (up === this.up) return;
    this.orbit.setUp(up);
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
    this.scene?.recolor(this.material);
    this.requestDraw();
  }

  getCameraState() {
    return this.orbit.getState();
  }

  setCameraState(state) {
    this.orbit.setState(state);
    this.requestDraw();
  }

  /** The default view of render_page.js (view.js): az 30, el 20, the bounding sphere fitting the pane. */
  resetCamera(view = null) {
    const sc = this.scene;
    this.orbit.reset(sc ? sc.header.bboxMin : [-1, -1, -1], sc ? sc.header.bboxMax : [1, 1, 1], view);
    this.requestDraw();
  }

  /** Re-frames the model (a double tap or double click), seen from where the camera looks now. */
  frameScene() {
    const sc = this.scene;
    this.orbit.frame(sc ? sc.center : [0, 0, 0], sc ? sc.radius : 1);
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
    this.scene = new StreamedScene(header, { name: opts.name, reference: opts.reference ?? null, budget: this.budget ?? Infinity });
    if (!opts.keepView) {
      if (opts.up) this.orbit.setUp(opts.up);
      if (opts.doubleSided !== undefined) this.doubleSided = !!opts.doubleSided;
      if (opts.camera) this.setCameraState(opts.camera);
      else this.resetCamera();
      this.setLights(opts.lights ?? this.defaultLightsForView(), opts.shininess ?? this.shininess, opts.ambient ?? this.ambient);
    }
    this.requestDraw();
    return this.scene;
  }

  appendChunks(chunks) {
    if (!this.scene) return;
    this.scene.append(chunks, this.material);
    this.requestDraw();
  }

  /** Nodes of a version-2 scene: drawn as its cut allows (web/lod/lod_scene.js). */
  appendNodes(nodes) {
    if (!this.scene?.lod) return;
    this.scene.appendNodes(nodes, this.material);
    this.requestDraw();
  }

  /** Caps the DPs a version-2 scene draws (web/lod/view_cut.js); Infinity for no cap. */
  setBudget(budget) {
    this.budget = budget;
    if (this.scene?.lod) this.scene.lod.budget = budget;
    this.requestDraw();
  }

  /** All chunks are in: the baselines (which need every sample) can be built. */
  endScene() {
    if (!this.scene || this.scene.complete) return;
    this.scene.end();
    this.requestDraw();
  }

  disposeScene() {
    for (const p of this.panes) p.dispose();
    this.scene?.dispose();
    this.scene = null;
  }

  // --- drawing ----------------------------------------------------------------------------

  _drawableContext() {
    return {
      rig: rigOf(this.lights, this.shininess, this.ambient), doubleSided: this.doubleSided, material: this.material,
      normalMaps: this.normalMaps, shaders: this.shaders, kthNeighbourDistances: this.hooks.kthNeighbourDistances,
    };
  }

  /**
   * Makes sure pane p has the drawable its mode needs. DP modes are awaited (they are
   * quick, and the first streamed frame needs them); the baselines (splat radii in a
   * worker, the reference mesh) are built in the background while the pane says so, and
   * a redraw follows when they are ready — the other pane and the camera do not wait.
   */
  _prepare(p) {
    const mode = this._paneMode(p);
    const key = drawableKey(this.scene, mode, p, this);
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
      const promise = buildDrawable(this.scene, mode, p, this._drawableContext())
        .then(install, (e) => install({ note: `${modeLabel(mode)}: ${e.message}` }));
      p.building = { key, promise };
    }
    if (isDPMode(mode)) return p.building.promise;
    if (!p.drawable?.pending) {
      p.drawable?.dispose?.();
      p.drawable = { note: `${modeLabel(mode)}: preparing…`, pending: true };
      p.setNote(p.drawable.note);
    }
    return null;
  }

  requestDraw() {
    this.loop.request();
  }

  /** Prepares what the visible panes need and draws them now (not waiting for a frame). */
  drawNow() {
    return this.loop.drawNow();
  }

  // Draws every visible pane with its drawable; returns the fences of their GL work.
  _draw() {
    const sc = this.scene;
    clipPlanes(this.camera, sc);
    sc?.lod?.update(this.camera, this._pane('main').height);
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
    this.lastFrame = { drawn, dps: sc ? sc.loaded : 0, complete: sc ? sc.complete : false };
    for (const l of this.frameListeners) l(this.lastFrame);
    return fences;
  }

  /** Nothing waiting to be drawn, nothing being prepared, the last frame finished. */
  get idle() {
    return this.loop.quiet && this._visiblePanes().every((p) => !p.building) && !this.difference?.working;
  }

  stats() {
    const sc = this.scene;
    return {
      mode: this.mode, split: this.split, baseline: this.baseline,
      dps: sc ? sc.loaded : 0, dpCount: sc ? sc.header.dpCount : 0, complete: sc ? sc.complete : false,
      lod: sc?.lod ? sc.lod.stats() : null,
      panes: this.lastFrame?.drawn ?? [], frameMs: this.loop.ms, draws: this.loop.draws, difference: this.difference?.last ?? null,
    };
  }

  /**
   * Renders the view off-screen at any size (pane_images.js renderTiles): each pane of
   * `panes` ('visible' or 'main') in its mode, or `modes` side by side, all drawn by the
   * main pane's renderer. Resolves { canvas (2D, side by side), tiles, tile }.
   */
  async renderImage({ width, height, panes = 'visible', modes = null, maxTile = 4096 }) {
    if (!this.ok) throw new Error(this.error);
    const main = this._pane('main');
    const jobs = modes ? modes.map((mode) => ({ pane: main, mode }))
      : (panes === 'main' ? [main] : this._visiblePanes()).map((p) => ({ pane: p, mode: this._paneMode(p) }));
    return renderTiles(jobs, {
      width, height, maxTile, camera: this.camera, sphere: this.scene, background: this.background,
      build: (p, target, mode) => buildDrawable(this.scene, mode, target, this._drawableContext()),
      redraw: () => this.requestDraw(),
    });
  }

  /** A canvas holding what the visible panes show, side by side. */
  snapshotCanvas() {
    return panesSideBySide(this._visiblePanes());
  }
}
