// three.js materials and drawables for differential points (RawShaderMaterial, GLSL ES
// 3.00, shaders/dp*.glsl). Shading strategies (docs/RENDERING.md §3):
//   'deferred' (default for dp, dp-exact)  pass 1 draws the rectangles z-buffered into an
//        R32UI target holding the nearest DP's index; pass 2, full screen, shades every
//        covered pixel once (dp_deferred.frag). Same image as forward, without paying the
//        per-pixel shading for every overlapping rectangle.
//   'forward'  one pass, corners carry map coordinates and light/half vectors (dp.frag),
//        the paper's structure; the debug views always use it (dp_debug.frag).
//   'prepass'  forward after a depth-only pass, shading pass tested EQUAL.
import * as THREE from 'three';
import { loadShaders } from './shader_sources.js';
import { lightUniforms } from './lights.js';
import { NM_LX, NM_MIN_RHO, NM_RES } from './normal_maps.js';
import { pathDefines } from './dp_mesh.js';
import { DP_MODES, DEBUG_MODES } from './render_modes.js';

export const SHADINGS = ['deferred', 'forward', 'prepass'];
// Depth tent of the deferred pass 1 (dp_id.frag): corners pushed back by tent·(a + b).
export const DEFAULT_TENT = 1;
// Silhouette clipping in the deferred pass 1 (dp_id.frag, DP_CLIP), on unless asked off.
export const DEFAULT_CLIP = true;

let sources;
export async function loadDPShaders() {
  sources ??= await loadShaders({
    vert: 'dp.vert', frag: 'dp.frag', debug: 'dp_debug.frag', depth: 'depth_only.frag',
    id: 'dp_id.frag', deferred: 'dp_deferred.frag', fsv: 'fullscreen.vert', quads: 'quads_baseline.vert',
  });
  return sources;
}

function modeDefines(mode, normalMaps) {
  const d = {};
  if (mode === 'dp-exact') d.DP_EXACT = 1;
  if (normalMaps && normalMaps.userData.unorm) d.NM_UNORM = 1;
  if (DEBUG_MODES.includes(mode)) d[`DEBUG_${mode.toUpperCase()}`] = 1;
  else if (!DP_MODES.includes(mode)) throw new Error(`unknown DP mode '${mode}'`);
  return d;
}

function shadingUniforms(mesh, rig, normalMaps, debug = {}) {
  return {
    ...mesh.uniforms(),
    ...lightUniforms(rig),
    normalMaps: { value: normalMaps },
    mapRangeX: { value: NM_LX },
    mapMinRho: { value: NM_MIN_RHO },
    falseRange: { value: debug.range ?? 1 },
  };
}

/** Forward shading material (dp.frag, or dp_debug.frag for the debug modes). */
export async function createDPMaterial({ mode = 'dp', mesh, rig, normalMaps, doubleSided = false, debug = {}, prepass = false }) {
  const src = await loadDPShaders();
  const defines = { NUM_LIGHTS: rig.lights.length, ...pathDefines(mesh.pathName), ...modeDefines(mode, normalMaps) };
  if (doubleSided) defines.DOUBLE_SIDED = 1;
  const mat = new THREE.RawShaderMaterial({
    glslVersion: THREE.GLSL3,
    vertexShader: src.vert,
    fragmentShader: DEBUG_MODES.includes(mode) ? src.debug : src.frag,
    uniforms: shadingUniforms(mesh, rig, normalMaps, debug),
    defines,
    side: doubleSided ? THREE.DoubleSide : THREE.FrontSide,
  });
  if (prepass) {
    mat.depthFunc = THREE.EqualDepth;
    mat.depthWrite = false;
  }
  return mat;
}

/** Corners only: the depth pre-pass (no colour), or with id the deferred pass 1. */
export async function createDPDepthMaterial({ mesh, doubleSided = false, id = false, tent = 0, clip = false }) {
  const src = await loadDPShaders();
  const defines = { NUM_LIGHTS: 1, ...pathDefines(mesh.pathName) };
  defines[id ? 'DP_ID_PASS' : 'DP_DEPTH_ONLY'] = 1;
  if (id && tent > 0) defines.DP_TENT = 1;
  if (id && clip) defines.DP_CLIP = 1;
  if (doubleSided) defines.DOUBLE_SIDED = 1;
  return new THREE.RawShaderMaterial({
    glslVersion: THREE.GLSL3,
    vertexShader: src.vert,
    fragmentShader: id ? src.id : src.depth,
    uniforms: { ...mesh.uniforms(), tent: { value: tent } },
    defines,
    colorWrite: id,
    side: doubleSided ? THREE.DoubleSide : THREE.FrontSide,
  });
}

function meshOf(geometry, material, order = 0) {
  const m = new THREE.Mesh(geometry, material);
  m.frustumCulled = false;
  m.renderOrder = order;
  return m;
}

/**
 * The DPs as a drawable: { draw(renderer, camera), dispose() }.
 * o: { mode, mesh (DPMesh), rig, normalMaps, doubleSided, debug, shading, width, height,
 *      tent, clip, bbox: [min, max] (limits the full-screen pass to the box's projection) }
 */
export async function createDPDrawable(o) {
  const shading = DEBUG_MODES.includes(o.mode) ? 'forward' : (o.shading ?? 'deferred');
  if (!SHADINGS.includes(shading)) throw new Error(`unknown shading '${shading}' (${SHADINGS.join(', ')})`);
  if (shading !== 'deferred') {
    const scene = new THREE.Scene();
    const prepass = shading === 'prepass';
    if (prepass) scene.add(meshOf(o.mesh.geometry, await createDPDepthMaterial(o), 0));
    scene.add(meshOf(o.mesh.geometry, await createDPMaterial({ ...o, prepass }), 1));
    return { shading, scene, draw: (r, camera) => r.render(scene, camera), dispose() {} };
  }
  const src = await loadDPShaders();
  const idScene = new THREE.Scene();
  if (o.baselineQuads) {
    // bench only: the rectangles as a precomputed mesh instead of vertex pulling
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(o.baselineQuads, 3));
    g.setIndex(o.mesh.geometry.index);
    idScene.add(meshOf(g, new THREE.RawShaderMaterial({
      glslVersion: THREE.GLSL3, vertexShader: src.quads, fragmentShader: src.id,
      uniforms: { tent: { value: 0 } }, side: o.doubleSided ? THREE.DoubleSide : THREE.FrontSide,
      defines: o.doubleSided ? { DOUBLE_SIDED: 1 } : {},
    })));
  } else {
    const idMaterial = await createDPDepthMaterial({ ...o, id: true, tent: o.tent ?? DEFAULT_TENT, clip: o.clip ?? DEFAULT_CLIP });
    idScene.add(meshOf(o.mesh.geometry, idMaterial));
  }
  const target = new THREE.WebGLRenderTarget(o.width, o.height, {
    type: THREE.UnsignedIntType, format: THREE.RedIntegerFormat, internalFormat: 'R32UI',
    minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter, generateMipmaps: false, depthBuffer: true,
  });
  const defines = {
    NUM_LIGHTS: o.rig.lights.length, DP_TEX_SHIFT: pathDefines(o.mesh.pathName).DP_TEX_SHIFT,
    NM_RES, NM_LEVELS: Math.log2(NM_RES) + 1, ...modeDefines(o.mode, o.normalMaps),
  };
  const uniforms = {
    ...shadingUniforms(o.mesh, o.rig, o.normalMaps),
    idBuffer: { value: target.texture },
    invViewProj: { value: new THREE.Matrix4() },
    viewport: { value: new THREE.Vector2(o.width, o.height) },
    cameraPosition: { value: new THREE.Vector3() },
  };
  const fsGeom = new THREE.BufferGeometry();
  fsGeom.setDrawRange(0, 3);
  const fsScene = new THREE.Scene();
  fsScene.add(meshOf(fsGeom, new THREE.RawShaderMaterial({
    glslVersion: THREE.GLSL3, vertexShader: src.fsv, fragmentShader: src.deferred,
    defines, uniforms, depthTest: false, depthWrite: false,
  })));
  const fsCam = new THREE.OrthographicCamera();
  const clear = new THREE.Color();
  // Pass 2 only needs the pixels the model's bounding box can cover.
  const corner = new THREE.Vector3();
  const scissorOf = (camera, w, h) => {
    if (!o.bbox) return null;
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (let c = 0; c < 8; c++) {
      corner.set(o.bbox[c & 1 ? 1 : 0][0], o.bbox[c & 2 ? 1 : 0][1], o.bbox[c & 4 ? 1 : 0][2]);
      corner.applyMatrix4(camera.matrixWorldInverse);
      if (corner.z > -camera.near) return null; // a corner behind the near plane: no bound
      corner.applyMatrix4(camera.projectionMatrix);
      x0 = Math.min(x0, corner.x); x1 = Math.max(x1, corner.x);
      y0 = Math.min(y0, corner.y); y1 = Math.max(y1, corner.y);
    }
    const px0 = Math.max(0, Math.floor((x0 * 0.5 + 0.5) * w) - 2), px1 = Math.min(w, Math.ceil((x1 * 0.5 + 0.5) * w) + 2);
    const py0 = Math.max(0, Math.floor((y0 * 0.5 + 0.5) * h) - 2), py1 = Math.min(h, Math.ceil((y1 * 0.5 + 0.5) * h) + 2);
    return px1 > px0 && py1 > py0 ? [px0, py0, px1 - px0, py1 - py0] : [0, 0, 1, 1];
  };
  return {
    shading,
    draw(r, camera) {
      camera.updateMatrixWorld();
      uniforms.invViewProj.value.multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse).invert();
      uniforms.cameraPosition.value.setFromMatrixPosition(camera.matrixWorld);
      const size = r.getDrawingBufferSize(new THREE.Vector2());
      if (size.x !== target.width || size.y !== target.height) target.setSize(size.x, size.y);
      uniforms.viewport.value.copy(size);
      const prevAuto = r.autoClear;
      r.getClearColor(clear);
      const alpha = r.getClearAlpha();
      r.autoClear = false;
      r.setRenderTarget(target);
      r.setClearColor(0x000000, 0);
      r.clear(true, true, false);
      r.render(idScene, camera);
      if (o.passOneOnly) { r.setRenderTarget(null); r.autoClear = prevAuto; return; }
      r.setRenderTarget(null);
      r.setClearColor(clear, alpha);
      r.clear(true, true, false);
      const sc = scissorOf(camera, size.x, size.y);
      if (sc) {
        r.setScissor(sc[0] / r.getPixelRatio(), sc[1] / r.getPixelRatio(), sc[2] / r.getPixelRatio(), sc[3] / r.getPixelRatio());
        r.setScissorTest(true);
      }
      r.render(fsScene, fsCam);
      r.setScissorTest(false);
      r.autoClear = prevAuto;
    },
    dispose() { target.dispose(); fsGeom.dispose(); },
  };
}
