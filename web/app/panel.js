// The control panel (lil-gui): build parameters (re-run the build in the worker), the
// render mode, split screen and difference view, the camera's up axis, lights (count,
// shininess, ambient; each light's type, position or direction, diffuse and specular
// colour), a material override, and the snapshot's size and overlay.
import { MAX_BUDGET } from '../lod/lod_scene.js';
import GUI from 'lil-gui';
import { MAX_LIGHTS } from '../render/lights.js';
import { BASELINES, MODE_LABELS } from './mode_labels.js';
import { MODES } from '../render/render_modes.js';

const optionsOf = (modes) => Object.fromEntries(modes.map((m) => [MODE_LABELS[m] ?? m, m]));

// A light as the panel edits it (lil-gui wants one number a control: x, y, z).
const panelLight = (l) => ({
  type: l.type, x: l.position[0], y: l.position[1], z: l.position[2],
  diffuse: [...(l.diffuse ?? l.color)], specular: [...(l.specular ?? l.color)],
});

const EXTRA_LIGHTS = [
  { type: 'directional', position: [0.6, 0.4, -0.7], diffuse: [0.3, 0.3, 0.35], specular: [0.3, 0.3, 0.35] },
  { type: 'directional', position: [0, -1, 0.2], diffuse: [0.2, 0.18, 0.15], specular: [0.2, 0.18, 0.15] },
];

/**
 * @param {HTMLElement} container
 * @param {object} o  { viewer, build: {eps, delta, grid, curvature, simplify, fit}, onRebuild(build),
 *                      onViewChange() }
 */
export function createPanel(container, o) {
  const { viewer } = o;
  const gui = new GUI({ container, title: 'diffpoints', width: 290 });
  gui.domElement.id = 'panel';
  if (window.innerWidth < 760) gui.close(); // on a small screen the view comes first

  // --- build ---
  const build = { ...o.build, rebuild: () => o.onRebuild({ ...buildValues() }) };
  const buildValues = () => ({ eps: build.eps, delta: build.delta, grid: build.grid, curvature: build.curvature, simplify: build.simplify, fit: build.fit, compress: build.compress });
  const fb = gui.addFolder('Build');
  let rebuildTimer = null;
  const rebuildSoon = () => {
    clearTimeout(rebuildTimer);
    rebuildTimer = setTimeout(() => build.rebuild(), 150);
  };
  const buildCtl = [
    fb.add(build, 'eps', 0.001, 0.3, 0.001).name('eps (max error)').onFinishChange(rebuildSoon),
    fb.add(build, 'delta', 0, 10, 0.001).name('delta (0 = auto)').onFinishChange(rebuildSoon),
    fb.add(build, 'grid', 2, 200, 1).name('grid (patches)').onFinishChange(rebuildSoon),
    fb.add(build, 'curvature', ['quadric', 'taubin']).name('curvature').onFinishChange(rebuildSoon),
    fb.add(build, 'simplify').name('simplify').onFinishChange(rebuildSoon),
    fb.add(build, 'fit').name('fit rectangles').onFinishChange(rebuildSoon),
    fb.add(build, 'rebuild').name('rebuild now'),
  ];
  const buildNote = document.createElement('div');
  buildNote.className = 'panel-note';
  fb.$children.append(buildNote);

  // --- view ---
  const view = {
    mode: viewer.mode, split: viewer.split, baseline: viewer.baseline, up: viewer.up,
    doubleSided: viewer.doubleSided, difference: !!viewer.difference, resetCamera: () => viewer.resetCamera(),
    budget: budgetValue(viewer.budget),
  };
  const fv = gui.addFolder('View');
  const changed = () => o.onViewChange?.();
  const viewCtl = {
    mode: fv.add(view, 'mode', optionsOf(MODES)).name('render mode').onChange((m) => { viewer.setMode(m); changed(); }),
    split: fv.add(view, 'split').name('split: DP | baseline').onChange((on) => {
      try { viewer.setSplit(on, view.baseline); } catch (e) { o.onError?.(e.message); view.split = false; viewCtl.split.updateDisplay(); }
      changed();
    }),
    baseline: fv.add(view, 'baseline', optionsOf(BASELINES)).name('baseline').onChange((b) => { viewer.setSplit(viewer.split, b); changed(); }),
    difference: fv.add(view, 'difference').name('difference vs reference').onChange((on) => { viewer.setDifference(on); changed(); }),
    up: fv.add(view, 'up', ['y', 'z']).name('up axis').onChange((u) => { viewer.setUp(u); changed(); }),
    doubleSided: fv.add(view, 'doubleSided').name('double-sided').onChange((d) => { viewer.setDoubleSided(d); changed(); }),
    // level of detail (version-2 scenes): the most DPs drawn, 0 for no cap
    budget: fv.add(view, 'budget', 0, MAX_BUDGET, 1000).name('DP budget (0 = none)')
      .onFinishChange((b) => { viewer.setBudget(b > 0 ? b : Infinity); changed(); }),
  };
  fv.add(view, 'resetCamera').name('reset camera');

  // --- lights ---
  const fl = gui.addFolder('Lights');
  const lightsState = { count: 2, shininess: viewer.shininess, ambient: viewer.ambient };
  let lightFolders = [];
  let lights = [];
  const applyLights = () => {
    viewer.setLights(lights.map((l) => ({ type: l.type, position: [l.x, l.y, l.z], diffuse: [...l.diffuse], specular: [...l.specular] })), lightsState.shininess, lightsState.ambient);
    changed();
  };
  const countCtl = fl.add(lightsState, 'count', 1, MAX_LIGHTS, 1).name('count').onFinishChange((n) => {
    while (lights.length < n) {
      const e = EXTRA_LIGHTS[(lights.length) % EXTRA_LIGHTS.length];
      lights.push(panelLight(e));
    }
    lights.length = n;
    rebuildLightFolders();
    applyLights();
  });
  const shinCtl = fl.add(lightsState, 'shininess', 1, 200, 1).name('shininess').onChange(applyLights);
  const ambCtl = fl.add(lightsState, 'ambient', 0, 0.5, 0.01).name('ambient').onChange(applyLights);
  const rebuildLightFolders = () => {
    for (const f of lightFolders) f.destroy();
    lightFolders = [];
    const sc = viewer.scene;
    const r = sc ? sc.radius : 1;
    const c = sc ? sc.center : [0, 0, 0];
    lights.forEach((l, i) => {
      const f = fl.addFolder(`Light ${i + 1}`);
      const ranges = () => (l.type === 'point' ? [0, 1, 2].map((k) => [c[k] - 8 * r, c[k] + 8 * r]) : [[-1, 1], [-1, 1], [-1, 1]]);
      let xyz = [];
      const makeXYZ = () => {
        for (const ctl of xyz) ctl.destroy();
        const rg = ranges();
        xyz = ['x', 'y', 'z'].map((k, j) => f.add(l, k, rg[j][0], rg[j][1]).decimals(3).name(l.type === 'point' ? `position ${k}` : `direction ${k}`).onChange(applyLights));
      };
      f.add(l, 'type', ['directional', 'point']).name('type').onChange(() => {
        if (l.type === 'point') {
          // from a direction to a point that far out, 3 radii from the centre
          const n = Math.hypot(l.x, l.y, l.z) || 1;
          [l.x, l.y, l.z] = [0, 1, 2].map((k) => c[k] + (3 * r * [l.x, l.y, l.z][k]) / n);
        } else {
          const d = [l.x - c[0], l.y - c[1], l.z - c[2]];
          const n = Math.hypot(...d) || 1;
          [l.x, l.y, l.z] = d.map((v) => v / n);
        }
        makeXYZ();
        applyLights();
      });
      f.addColor(l, 'diffuse').name('diffuse colour').onChange(applyLights);
      f.addColor(l, 'specular').name('specular colour').onChange(applyLights);
      l.fromCamera = () => {
        const cam = viewer.getCameraState();
        const d = [0, 1, 2].map((k) => cam.position[k] - cam.target[k]);
        if (l.type === 'point') [l.x, l.y, l.z] = cam.position;
        else { const n = Math.hypot(...d) || 1; [l.x, l.y, l.z] = d.map((v) => v / n); }
        for (const ctl of xyz) ctl.updateDisplay();
        applyLights();
      };
      f.add(l, 'fromCamera').name('place at the camera');
      makeXYZ();
      f.close();
      lightFolders.push(f);
    });
  };

  // --- snapshot (app/snapshot.js) ---
  const fs = gui.addFolder('Snapshot (PNG)');
  const snap = { size: '1', width: 3840, overlay: false, save: () => o.onSnapshot?.(snapshotValues()) };
  const snapshotValues = () => (snap.size === 'width' ? { width: snap.width, overlay: snap.overlay } : { scale: Number(snap.size), overlay: snap.overlay });
  fs.add(snap, 'size', { '1× the view': '1', '2×': '2', '4×': '4', 'a chosen width': 'width' }).name('size');
  fs.add(snap, 'width', 16, 8192, 1).name('width (px)');
  fs.add(snap, 'overlay').name('with the overlay');
  fs.add(snap, 'save').name('save PNG');
  fs.close();

  // --- material ---
  const fm = gui.addFolder('Material (override)');
  const mat = { override: viewer.material.override, diffuse: [...viewer.material.diffuse], specular: [...viewer.material.specular] };
  const applyMaterial = () => { viewer.setMaterial(mat); changed(); };
  const matCtl = [
    fm.add(mat, 'override').name('override the file\'s colours').onChange(applyMaterial),
    fm.addColor(mat, 'diffuse').name('diffuse').onFinishChange(applyMaterial),
    fm.addColor(mat, 'specular').name('specular').onFinishChange(applyMaterial),
  ];
  fm.close();

  return {
    gui,
    /** Re-reads the viewer's state (after a scene loads or a URL state is applied). */
    refresh() {
      Object.assign(view, { mode: viewer.mode, split: viewer.split, baseline: viewer.baseline, up: viewer.up, doubleSided: viewer.doubleSided, difference: !!viewer.difference, budget: budgetValue(viewer.budget) });
      for (const c of Object.values(viewCtl)) c.updateDisplay();
      lights = viewer.lights.map(panelLight);
      lightsState.count = lights.length;
      lightsState.shininess = viewer.shininess;
      lightsState.ambient = viewer.ambient;
      countCtl.updateDisplay(); shinCtl.updateDisplay(); ambCtl.updateDisplay();
      rebuildLightFolders();
      Object.assign(mat, { override: viewer.material.override, diffuse: [...viewer.material.diffuse], specular: [...viewer.material.specular] });
      for (const c of matCtl) c.updateDisplay();
    },
    /** Slider ranges for the scene's size (delta is a length). */
    setScale(diagonal) {
      const d = buildCtl[1];
      d.max(Math.max(1e-6, 0.2 * diagonal)).step(Math.max(1e-6, diagonal / 2000));
      d.updateDisplay();
    },
    setBuild(values) {
      Object.assign(build, values);
      for (const c of buildCtl) c.updateDisplay?.();
    },
    /** Whether the current scene has a source to rebuild from (else the build folder is off). */
    setBuildable(ok, note = '') {
      for (const c of buildCtl) c.enable(ok);
      buildNote.textContent = note;
      buildNote.hidden = !note;
    },
    buildValues,
    /** The snapshot folder's choice: { scale | width, overlay }. */
    snapshotValues,
  };
}

// The slider's value for a budget: 0 for none.
const budgetValue = (b) => (Number.isFinite(b) ? b : 0);
