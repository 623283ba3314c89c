// The diffpoints app: opens on the default scene streamed from the server and drawn as its
// chunks arrive; models opened or dropped are built into DPs by the core in its worker;
// a panel sets the build, the render mode (DP, the baselines, debug views, a split
// screen), the lights and the material; share uploads the .dp and links to it with the
// view in the URL. Modules: app/viewer.js (drawing), app/scene_stream.js (incremental
// decoding), app/file_open.js + app/gltf_to_mesh.js (inputs), app/panel.js (lil-gui),
// app/share.js + app/url_state.js (links), app/snapshot.js (PNGs, the share thumbnail),
// app/up_axis.js (the first view), app/layout.js (narrow screens).
import { CoreClient } from './core_client.js';
import { Viewer } from './app/viewer.js';
import { BASELINES, MODE_LABELS } from './app/mode_labels.js';
import { MODES } from './render/render_modes.js';
import { streamDP, fetchReader, memoryReader, StreamCancelled } from './app/scene_stream.js';
import { lodStatsLine } from './lod/lod_stats.js';
import { NodeFetcher } from './lod/node_fetcher.js';
import { readInput, ACCEPT } from './app/file_open.js';
import { createPanel } from './app/panel.js';
import { uploadScene, uploadThumbnail, shareLink } from './app/share.js';
import { decodeHash, encodeHash, sceneIdFrom, sceneUrl } from './app/url_state.js';
import { snapshotPNG, thumbnailPNG } from './app/snapshot.js';
import { DEFAULT_BUILD, buildValuesOf, coreOptions } from './app/build_options.js';
import { initLayout } from './app/layout.js';
import { upFromFile, upFromShape } from './app/up_axis.js';
import { FLAG_SIZED_RECORDS } from '../format/dp_constants.js';
import { undrawableReason } from './render/drawable_range.js';
import {
  $, fmt, fmtBytes, showMessage, showViewportMessage, setBusy, clearBusy, cancelBusy, download, errorLog,
} from './app/ui.js';

const DEFAULT_SCENE = {
  url: '/public/scenes/teapot.dp', name: 'teapot.dp',
  source: { url: '/public/models/teapot.bpt', name: 'teapot.bpt' },
};

// --- state ----------------------------------------------------------------------------------

const hook = {
  loads: 0, streamDraws: 0, firstFrame: null, streaming: false, bytes: 0, totalBytes: null, busy: false,
};
const current = { name: null, file: null, source: null, reference: null, header: null, report: null, sharedId: null };
let generation = 0;
let buildsInFlight = 0;
const core = new CoreClient();
const viewer = new Viewer($('viewport'), {
  onStats: () => renderStats(),
  onError: (m) => { showMessage(m, true); showViewportMessage(m, true); },
  kthNeighbourDistances: (position, k) => core.kthNeighbourDistances(position, k).then((r) => r.distances),
});
const hashState = decodeHash(location.hash, { modes: MODES, baselines: BASELINES });
let panel = null;

function buildOptions() {
  return coreOptions(panel ? panel.buildValues() : DEFAULT_BUILD);
}

function renderStats() {
  const s = viewer.stats();
  const lines = [];
  if (current.name || hook.streaming) {
    const total = current.header?.dpCount ?? s.dpCount;
    const bytes = hook.bytes, totalBytes = hook.totalBytes ?? (current.file ? current.file.length : undefined);
    if (hook.streaming) lines.push(`streaming ${fmt(s.dps)} / ${fmt(total)} DPs · ${fmtBytes(bytes)} / ${fmtBytes(totalBytes)}`);
    else lines.push(`${fmt(s.dps)} DPs · ${fmtBytes(totalBytes)} · ${s.dps ? ((totalBytes ?? bytes) / s.dps).toFixed(2) : '–'} bytes/DP`);
  }
  if (s.lod) lines.push(lodStatsLine(s.lod));
  for (const p of s.panes) {
    const label = MODE_LABELS[p.mode] ?? p.mode;
    lines.push(`${label}: ${p.primitives ? `${fmt(p.primitives)} ${p.unit}` : 'nothing drawn'}`);
  }
  if (s.frameMs !== null) lines.push(`frame ${s.frameMs.toFixed(s.frameMs < 10 ? 1 : 0)} ms (${(1000 / Math.max(1e-3, s.frameMs)).toFixed(1)} fps)`);
  $('stats').textContent = lines.join('\n');
}

function setSceneName(name) {
  current.name = name;
  $('scene-name').textContent = name ?? '';
  document.title = name ? `${name} — diffpoints` : 'diffpoints';
}

function updateButtons() {
  const has = !!current.file;
  $('download-dp').disabled = !has;
  $('share').disabled = !has;
  $('download-png').disabled = !viewer.ok || !viewer.scene;
}

function updateBuildable() {
  if (!panel) return;
  if (current.source) panel.setBuildable(true, current.source.url && !current.source.bytes ? `rebuilds from ${current.source.name}` : '');
  else panel.setBuildable(false, 'this scene came as a .dp file without its source model: open the model to rebuild it');
}

// --- loading a .dp (streamed or in memory) ----------------------------------------------

/**
 * Decodes and draws a .dp from `reader` as it arrives. meta: { name, source, reference,
 * keepView, viewState (camera, lights, … from a URL), verb, built, sharedId, linkNote,
 * doneMessage }. Resolves whether the whole file was drawn.
 */
async function loadDP(reader, meta) {
  const load = startLoad(reader, meta);
  let result;
  try {
    result = await streamDP(reader, {
      isCancelled: load.cancelled,
      onHeader: (header) => { openScene(header, reader, meta, load); },
      onChunks: async (chunks, p) => {
        viewer.appendChunks(chunks);
        hook.bytes = p.bytes;
        if (!load.firstDrawn) {
          load.firstDrawn = true;
          // the first frame now, before the rest arrives (reading waits for it)
          await viewer.drawNow();
        }
      },
      onNodes: async (nodes, p) => {
        viewer.appendNodes(nodes);
        hook.bytes = p.bytes;
        if (!load.firstDrawn) {
          load.firstDrawn = true;
          await viewer.drawNow();
        }
      },
      onProgress: (p) => showLoadProgress(p, meta),
    });
  } catch (e) {
    loadStopped(e, meta, load);
    return false;
  }
  if (load.cancelled()) return false;
  loadFinished(result, meta, load);
  return true;
}

// A load takes over from any before it: { cancelled(), userCancelled, scene, firstView, firstDrawn }.
function startLoad(reader, meta) {
  const gen = ++generation;
  const load = { cancelled: () => gen !== generation, userCancelled: false, scene: null, firstView: null, firstDrawn: false };
  hook.busy = true;
  hook.firstFrame = null;
  hook.streamDraws = 0;
  const cancel = () => {
    load.userCancelled = true;
    generation++;
    reader.cancel?.();
  };
  setBusy(`${meta.verb ?? 'loading'} ${meta.name}`, 0, reader.total, { cancel });
  return load;
}

// The header is in: from here on the new scene replaces the old one.
function openScene(header, reader, meta, load) {
  const undrawable = undrawableReason(header);
  if (undrawable) throw new Error(`cannot be shown: ${undrawable}`);
  hook.streaming = true;
  hook.bytes = 0;
  hook.totalBytes = reader.total ?? null;
  current.file = null;
  current.header = header;
  current.sharedId = meta.sharedId ?? null;
  const vs = meta.viewState ?? {};
  if (vs.material) viewer.setMaterial(vs.material);
  const fileUp = upFromFile(meta.source?.name ?? meta.name, header);
  hook.upChoice = meta.keepView ? hook.upChoice : vs.up ? 'link' : fileUp ? 'file' : 'default';
  load.scene = viewer.beginScene(header, {
    name: meta.name, keepView: meta.keepView, reference: meta.reference ?? null,
    up: vs.up ?? fileUp ?? 'y', doubleSided: vs.doubleSided ?? header.source === 'parametric',
    camera: vs.camera, lights: vs.lights, shininess: vs.shininess, ambient: vs.ambient,
  });
  // a version-2 scene on a server: the nodes the view wants come by Range, out of file order
  if (load.scene.lod && meta.rangeUrl) load.scene.lod.fetcher = rangeFetcher(meta.rangeUrl, load.scene, meta.name);
  // the view the scene opened with, while the shape decides the up axis
  load.firstView = !meta.keepView && hook.upChoice === 'default' ? { camera: viewer.getCameraState(), lights: !vs.lights } : null;
  setSceneName(meta.name);
  current.source = meta.source ?? null;
  updateBuildable();
  updateButtons();
  showViewportMessage('');
  panel?.refresh();
  panel?.setScale(header.diagonal);
  if (!meta.built) panel?.setBuild(buildValuesOf(header)); // a .dp made elsewhere: what it was built with
}

function showLoadProgress(p, meta) {
  hook.bytes = p.bytes;
  $('stage').textContent = `${meta.verb ?? 'loading'} ${meta.name}: ${fmt(p.dps)}${p.dpCount ? ` / ${fmt(p.dpCount)}` : ''} DPs, ${fmtBytes(p.bytes)}${p.total ? ` / ${fmtBytes(p.total)}` : ''}`;
  if (p.total) $('progress').value = p.bytes / p.total;
  renderStats();
}

// The stream stopped early: a newer load took over, the user cancelled, or the file is
// bad. What arrived and checked out stays drawn.
function loadStopped(e, meta, load) {
  const mine = load.scene && viewer.scene === load.scene;
  if ((e instanceof StreamCancelled || load.cancelled()) && !load.userCancelled) {
    // a newer load took over; what this one drew stays until that one replaces it
    if (mine) {
      hook.streaming = false;
      viewer.endScene();
    }
    return;
  }
  hook.streaming = false;
  hook.busy = false;
  clearBusy();
  if (mine) viewer.endScene();
  if (e instanceof StreamCancelled || load.cancelled()) {
    showMessage(`${meta.name}: cancelled${mine ? `; ${fmt(load.scene.loaded)} of ${fmt(load.scene.header.dpCount)} DPs shown` : ''}`);
  } else {
    const msg = `${meta.name}: ${e.message}`;
    showMessage(msg, true);
    if (!viewer.scene || !viewer.scene.loaded) showViewportMessage(msg, true);
  }
  renderStats();
}

function loadFinished(result, meta, load) {
  viewer.endScene();
  if (load.firstView) chooseUpFromShape(load.firstView);
  hook.streaming = false;
  hook.busy = false;
  current.file = result.bytes;
  current.source = meta.source ?? null;
  current.reference = meta.reference ?? null;
  hook.totalBytes = result.bytes.length;
  hook.bytes = result.bytes.length;
  hook.loads++;
  clearBusy();
  updateButtons();
  updateBuildable();
  const h = result.header;
  let done = meta.doneMessage ?? `${meta.name}: ${fmt(h.dpCount)} differential points, ${fmtBytes(result.bytes.length)} (${(result.bytes.length / Math.max(1, h.dpCount)).toFixed(2)} bytes/DP)`;
  // a version-2 file cut short or corrupt opens up to its last valid node, and says so
  if (result.incomplete) done = `${meta.name}: the file is incomplete, coarser levels stand in: ${result.incomplete}`;
  // what the link got wrong stays in view after the scene it opened has loaded
  showMessage(meta.linkNote ? `${done}; ${meta.linkNote}` : done, !!meta.linkNote || !!result.incomplete);
  renderStats();
}

// Fetches the nodes a version-2 scene's view wants by HTTP Range (web/lod/node_fetcher.js).
function rangeFetcher(url, scene, name) {
  return new NodeFetcher(url, scene.header, (i) => scene.lod.present[i], {
    onNodes: (nodes) => { if (viewer.scene === scene) viewer.appendNodes(nodes); },
    onError: (m) => { if (viewer.scene === scene) showMessage(`${name}: ${m}`, true); },
  });
}

// Neither the link nor the file said which way is up: the shape decides (up_axis.js),
// unless the camera has moved since the scene opened.
function chooseUpFromShape(first) {
  const sc = viewer.scene;
  const now = viewer.getCameraState();
  const moved = [0, 1, 2].some((i) => now.position[i] !== first.camera.position[i] || now.target[i] !== first.camera.target[i]);
  if (!sc?.dps || moved) return;
  const { up } = upFromShape(sc.dps, sc.header.bboxMin, sc.header.bboxMax);
  if (!up) return;
  hook.upChoice = 'shape';
  if (up === viewer.up) return;
  viewer.setUp(up);
  if (first.lights) viewer.setLights(viewer.defaultLightsForView());
  panel?.refresh();
}

async function streamURL(url, meta) {
  const gen = generation;
  hook.busy = true;
  let userCancelled = false;
  setBusy(`fetching ${meta.name}`, 0, 0, { cancel: () => { userCancelled = true; generation++; } });
  let reader;
  try {
    reader = await fetchReader(url);
  } catch (e) {
    hook.busy = false;
    clearBusy();
    if (gen !== generation) return false;
    const msg = `${meta.name}: ${e.message}`;
    showMessage(msg, true);
    if (!viewer.scene) showViewportMessage(msg, true);
    return false;
  }
  if (gen !== generation) {
    reader.cancel();
    if (userCancelled) {
      hook.busy = false;
      clearBusy();
      showMessage(`${meta.name}: cancelled`);
    }
    return false;
  }
  return loadDP(reader, { ...meta, verb: 'streaming' });
}

// --- building a model in the worker -------------------------------------------------------

/** input: { name, bytes | file | mesh, coreName, url? } (bytes may be fetched from url). */
async function buildModel(input, { keepView = false } = {}) {
  const gen = ++generation;
  hook.busy = true;
  let bytes = input.bytes;
  try {
    if (!bytes && !input.mesh && !input.file && input.url) {
      setBusy(`fetching ${input.name}`, 0, 0);
      const res = await fetch(input.url);
      if (!res.ok) throw new Error(`could not fetch ${input.url}: HTTP ${res.status}`);
      bytes = input.bytes = new Uint8Array(await res.arrayBuffer());
    }
    await core.ready;
  } catch (e) {
    hook.busy = false;
    clearBusy();
    showMessage(`${input.name}: ${e.message}`, true);
    return false;
  }
  if (gen !== generation) return false;
  const options = { ...buildOptions(), reference: true };
  showMessage(`building ${input.name}…`);
  setBusy(`building ${input.name}`, 0, 0, { stages: 'parse', cancel: () => core.cancel() });
  let out;
  try {
    hook.progressLog = [];
    if (buildsInFlight > 0) core.cancel(); // a newer model replaces the one being built
    buildsInFlight++;
    // handed over to the worker: a copy, so that a rebuild finds its input still here (a File
    // is a handle: the worker reads it in slices)
    const handed = input.mesh ? { position: input.mesh.position.slice(), index: input.mesh.index.slice() } : input.file ?? bytes.slice();
    out = await core.build(handed, input.coreName ?? input.name, options, (stage, done, total) => {
      if (gen !== generation) return;
      if (hook.progressLog.length < 1000) hook.progressLog.push([stage, done, total]);
      const step = /^simplify_step_(\d+)$/.exec(stage);
      const label = step ? `simplification step ${+step[1] + 1}, tiles on ${core.threads} worker${core.threads > 1 ? 's' : ''}` : stage;
      setBusy(label, done, total, { stages: stage, cancel: () => core.cancel() });
    });
  } catch (e) {
    buildsInFlight--;
    if (gen !== generation) return false;
    hook.busy = false;
    clearBusy();
    if (e.message === 'cancelled') showMessage(`${input.name}: build cancelled${viewer.scene ? '; the previous scene stays' : ''}`);
    else {
      showMessage(e.message.startsWith(input.coreName ?? input.name) || e.message.startsWith(input.name) ? e.message : `${input.name}: ${e.message}`, true);
      if (!viewer.scene) showViewportMessage($('message').textContent, true);
    }
    return false;
  }
  buildsInFlight--;
  if (gen !== generation) return false;
  current.report = out.report;
  const dpName = input.name.replace(/\.[^.]+$/, '') + '.dp';
  const r = out.report;
  const ok = await loadDP(memoryReader(out.file), {
    name: dpName, source: input, reference: () => Promise.resolve(out.reference), keepView, verb: 'decoding', built: true,
    doneMessage: `${input.name}: ${fmt(r.dps)} differential points from ${fmt(r.samples)} samples, ${fmtBytes(r.bytes)} (${r.bytes_per_dp.toFixed(2)} bytes/DP)`,
  });
  return ok;
}

async function openFiles(fileList) {
  const files = [...fileList];
  if (!files.length) return;
  $('share-box').hidden = true;
  let input;
  try {
    hook.busy = true;
    setBusy(`reading ${files[0].name}`, 0, 0);
    input = await readInput(files);
  } catch (e) {
    hook.busy = false;
    clearBusy();
    showMessage(e.message, true);
    if (!viewer.scene) showViewportMessage(e.message, true);
    return;
  }
  if (input.kind === 'dp') {
    await loadDP(memoryReader(input.bytes), { name: input.name, verb: 'decoding' });
    return;
  }
  await buildModel(input);
}

// --- buttons ------------------------------------------------------------------------------

function viewState() {
  return {
    mode: viewer.mode, split: viewer.split, baseline: viewer.baseline, up: viewer.up, doubleSided: viewer.doubleSided,
    camera: viewer.getCameraState(), lights: viewer.lights, shininess: viewer.shininess, ambient: viewer.ambient,
    material: viewer.material, budget: viewer.budget,
  };
}

// The core's name for a snapshot's Software chunk: waits for the core to load (a snapshot
// taken the moment a page opens would otherwise name no version), at most 10 s.
function coreVersionText() {
  const loaded = core.ready.then((version) => `core ${version}`, () => 'core unavailable');
  return Promise.race([loaded, new Promise((resolve) => setTimeout(resolve, 10000, 'core not loaded'))]);
}

// The PNG text chunks of a snapshot: what it shows and how to see it again.
async function snapshotText() {
  const h = current.header;
  const scene = { name: current.name, id: current.sharedId ?? null, bytes: current.file?.length ?? null };
  if (h) Object.assign(scene, { dpCount: h.dpCount, sampleCount: h.sampleCount, source: h.source, bboxMin: h.bboxMin, bboxMax: h.bboxMax });
  const build = h ? { eps: h.eps, delta: h.delta, encoding: h.encodingName, grid: h.source === 'parametric' ? h.grid : undefined, fit: (h.flags & FLAG_SIZED_RECORDS) !== 0 || undefined } : {};
  if (current.report && panel) Object.assign(build, panel.buildValues());
  return {
    Software: `diffpoints (${await coreVersionText()})`,
    'diffpoints:scene': JSON.stringify(scene),
    'diffpoints:view': encodeHash(viewState()),
    'diffpoints:build': JSON.stringify(build),
  };
}

/** opts: { scale, width, overlay (bool), maxTile }: the PNG's bytes and what it is. */
async function snapshot(opts = {}) {
  const labels = viewer.stats().split ? [viewer.mode, viewer.baseline].map((m) => MODE_LABELS[m] ?? m) : [MODE_LABELS[viewer.mode] ?? viewer.mode];
  const caption = current.header ? `${current.name} · ${fmt(current.header.dpCount)} DPs${viewer.stats().split ? '' : ` · ${labels[0]}`}` : '';
  return snapshotPNG(viewer, { ...opts, overlay: opts.overlay ? { labels, caption } : false, text: await snapshotText() });
}

async function savePNG(opts = panel?.snapshotValues() ?? {}) {
  $('download-png').disabled = true;
  try {
    const png = await snapshot(opts);
    download(new Blob([png.bytes], { type: 'image/png' }), `${(current.name ?? 'scene').replace(/\.dp$/, '')}-${viewer.mode}${viewer.split ? `-vs-${viewer.baseline}` : ''}.png`);
    if (png.scale !== 1 || png.tiles > 1 || png.limited) showMessage(`PNG ${png.width}×${png.height}${png.tiles > 1 ? ` in ${png.tiles} tiles` : ''}${png.limited ? ' (limited to 8192 px a side)' : ''}`);
  } catch (e) {
    showMessage(`PNG: ${e.message}`, true);
  } finally {
    updateButtons();
  }
}

async function share() {
  if (!current.file) return;
  $('share').disabled = true;
  showMessage('uploading the scene…');
  try {
    const uploaded = await uploadScene(current.file);
    const link = shareLink(uploaded, viewState());
    current.sharedId = uploaded.id;
    hook.lastShare = { ...uploaded, link };
    $('share-url').value = link;
    $('open-share').href = link;
    $('share-box').hidden = false;
    $('share-url').select();
    showMessage(`shared as ${uploaded.id}`);
    // the picture the link unfurls with; the link works without it
    try {
      hook.lastShare.thumbnail = await uploadThumbnail(uploaded.id, await thumbnailPNG(viewer, await snapshotText()));
    } catch (e) {
      hook.lastShare.thumbnailError = e.message;
      showMessage(`shared as ${uploaded.id}; its preview picture was not stored: ${e.message}`);
    }
  } catch (e) {
    showMessage(`share: ${e.message}`, true);
  } finally {
    $('share').disabled = !current.file;
  }
}

$('file-input').accept = ACCEPT;
initLayout({ header: document.querySelector('header'), menuButton: $('menu-button'), actions: $('actions'), main: $('drop-zone'), sheet: $('panel-container') });
$('file-input').onchange = (e) => {
  const files = e.target.files;
  if (files && files.length) openFiles(files).finally(() => { e.target.value = ''; });
};
$('cancel').onclick = cancelBusy;
$('download-dp').onclick = () => current.file && download(new Blob([current.file], { type: 'application/octet-stream' }), current.name ?? 'scene.dp');
$('download-png').onclick = () => savePNG();
$('share').onclick = share;
$('copy-share').onclick = () => {
  navigator.clipboard?.writeText($('share-url').value).then(() => showMessage('link copied'), () => $('share-url').select());
};
$('close-share').onclick = () => { $('share-box').hidden = true; };

const zone = $('drop-zone');
let dragDepth = 0;
zone.addEventListener('dragenter', (e) => { e.preventDefault(); dragDepth++; zone.classList.add('dragging'); });
zone.addEventListener('dragover', (e) => { e.preventDefault(); if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy'; });
zone.addEventListener('dragleave', () => { if (--dragDepth <= 0) { dragDepth = 0; zone.classList.remove('dragging'); } });
zone.addEventListener('drop', (e) => {
  e.preventDefault();
  dragDepth = 0;
  zone.classList.remove('dragging');
  if (e.dataTransfer?.files?.length) openFiles(e.dataTransfer.files);
});

// --- the test hook ------------------------------------------------------------------------

viewer.frameListeners.push((f) => {
  if (hook.streaming) {
    hook.streamDraws++;
    if (!hook.firstFrame && f.dps > 0) {
      hook.firstFrame = { dps: f.dps, dpCount: viewer.scene?.header.dpCount, bytes: hook.bytes, totalBytes: hook.totalBytes, at: performance.now() };
    }
  }
});

window.diffpoints = {
  viewer, core,
  get stats() {
    const s = viewer.stats();
    return {
      ...s, name: current.name, loads: hook.loads, streaming: hook.streaming, streamDraws: hook.streamDraws,
      firstFrame: hook.firstFrame, bytes: current.file ? current.file.length : hook.bytes, totalBytes: hook.totalBytes,
      bytesPerDP: current.file && s.dpCount ? current.file.length / s.dpCount : null,
      idle: viewer.idle && !hook.busy, errors: [...errorLog], lastShare: hook.lastShare ?? null,
      progressLog: hook.progressLog ?? [], upChoice: hook.upChoice ?? null,
      error: $('message').classList.contains('error') ? $('message').textContent : null,
      buildReport: current.report,
    };
  },
  viewState,
  snapshot: () => viewer.snapshotCanvas().toDataURL('image/png'),
  /** A snapshot PNG (snapshot.js) as base64 with its size and tiles. */
  snapshotPNG: async (opts) => {
    const png = await snapshot(opts);
    let bin = '';
    for (let i = 0; i < png.bytes.length; i += 0x8000) bin += String.fromCharCode(...png.bytes.subarray(i, i + 0x8000));
    return { ...png, bytes: btoa(bin) };
  },
  setCamera: (c) => viewer.setCameraState(c),
  openFiles,
};

// --- start --------------------------------------------------------------------------------

core.ready.then(
  (version) => { $('core-version').textContent = `core ${version}`; },
  (e) => {
    $('core-version').textContent = 'core unavailable';
    showMessage(`the core failed to load (models cannot be built; .dp files still open): ${e.message}`, true);
  },
);

if (!viewer.ok) {
  showViewportMessage(`${viewer.error}. Use a browser with WebGL2 (a recent Chrome, Firefox or Safari) and hardware acceleration on.`, true);
  showMessage(viewer.error, true);
} else {
  panel = createPanel($('panel-container'), {
    viewer,
    build: { ...DEFAULT_BUILD },
    onRebuild: () => {
      if (!current.source) return showMessage('nothing to rebuild: this scene has no source model', true);
      buildModel(current.source, { keepView: true });
    },
    onViewChange: () => renderStats(),
    onSnapshot: (opts) => savePNG(opts),
    onError: (m) => showMessage(m, true),
  });
  const vs = hashState.state;
  try {
    if (vs.mode) viewer.setMode(vs.mode);
    if (vs.split) viewer.setSplit(true, vs.baseline);
    if (vs.budget) viewer.setBudget(vs.budget);
  } catch (e) {
    showMessage(e.message, true);
  }
  const linkNote = hashState.ignored.length ? `ignored malformed link parameters: ${hashState.ignored.join(', ')}` : '';
  if (linkNote) showMessage(linkNote, true);
  panel.refresh();
  updateBuildable();
  const id = sceneIdFrom(location.search);
  showViewportMessage('loading the scene…');
  if (id === '') {
    showViewportMessage('this link names no valid scene (?scene=<id>)', true);
    showMessage(['bad ?scene= parameter', linkNote].filter(Boolean).join('; '), true);
  } else if (id) {
    streamURL(sceneUrl(id), { name: `scene-${id.slice(0, 12)}.dp`, viewState: vs, sharedId: id, linkNote, rangeUrl: sceneUrl(id) });
  } else {
    const src = DEFAULT_SCENE.source;
    // the scene's source model, read by the core when the reference view is first shown
    const reference = () => fetch(src.url).then((r) => {
      if (!r.ok) throw new Error(`${src.url}: HTTP ${r.status}`);
      return r.arrayBuffer();
    }).then((b) => core.reference(new Uint8Array(b), src.name)).then((r) => r.reference);
    streamURL(DEFAULT_SCENE.url, {
      name: DEFAULT_SCENE.name, viewState: vs, linkNote,
      source: { name: src.name, url: src.url, coreName: src.name },
      reference,
    });
  }
}
