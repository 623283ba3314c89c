// The paper's splat baselines (SPEC §7), drawn from the same samples as the DPs (their
// positions, normals and colours), each with a bounding-ball radius r = the distance to
// its k-th nearest sample (k = SPLAT_NEIGHBOURS = 8; the core's kthNeighbourDistances,
// wasm/src/neighbour_distances.h, computes them) so the splats leave no holes:
//   sp  squares parallel to the view plane, z-buffered, no blending. The paper's "width
//       equal to the radius" (half-width r/2) leaves holes on our test surfaces, so the
//       default half-width is r (spScale = 1; pass spScale 0.5 for the literal reading)
//   rp  the tangent disc's projection onto the view-parallel plane is an ellipse; its
//       bounding rectangle, sides along the ellipse axes; z-buffered, no blending
//   ep  rp textured with the closest of 256 ellipse alpha masks (aspect (i+0.5)/256),
//       drawn as in [5]: a depth pass pushed back by a small offset (depthOffset·r, 1 by
//       default), then the splats blended additively (colour·alpha, alpha) where they pass
//       that depth, then divided out
// All are flat shaded: one colour per splat (light at its centre).
import * as THREE from 'three';
import { loadShaders } from './shader_sources.js';
import { lightUniforms } from './lights.js';
import { DPMesh, pathDefines } from './dp_mesh.js';
import { SPLAT_MODES } from './render_modes.js';

export const SPLAT_NEIGHBOURS = 8;
export const MASK_RES = 32;
export const MASK_LAYERS = 256;

let sources;

/** 256 ellipse masks x² + (y/q)² <= 1 on [-1, 1]², q = (i + 0.5)/256, 4×4 supersampled. */
export function ellipseMaskData() {
  const data = new Uint8Array(MASK_LAYERS * MASK_RES * MASK_RES);
  for (let k = 0; k < MASK_LAYERS; k++) {
    const q = (k + 0.5) / MASK_LAYERS;
    for (let j = 0; j < MASK_RES; j++) {
      for (let i = 0; i < MASK_RES; i++) {
        let inside = 0;
        for (let sy = 0; sy < 4; sy++) {
          for (let sx = 0; sx < 4; sx++) {
            const x = -1 + (2 * (i + (sx + 0.5) / 4)) / MASK_RES;
            const y = -1 + (2 * (j + (sy + 0.5) / 4)) / MASK_RES;
            if (x * x + (y / q) * (y / q) <= 1) inside++;
          }
        }
        data[(k * MASK_RES + j) * MASK_RES + i] = Math.round((inside / 16) * 255);
      }
    }
  }
  return data;
}

function maskTexture() {
  const tex = new THREE.DataArrayTexture(ellipseMaskData(), MASK_RES, MASK_RES, MASK_LAYERS);
  tex.format = THREE.RedFormat;
  tex.type = THREE.UnsignedByteType;
  tex.minFilter = tex.magFilter = THREE.LinearFilter;
  tex.wrapS = tex.wrapT = THREE.ClampToEdgeWrapping;
  tex.generateMipmaps = false;
  tex.unpackAlignment = 1;
  tex.needsUpdate = true;
  return tex;
}

/**
 * @param {object} dps  decoded DPs
 * @param {object} o  { mode, rig, doubleSided, width, height, radii, k, radiusScale, spScale, depthOffset, path }
 *   radii: Float32Array, the distance of each sample to its k-th nearest (k = SPLAT_NEIGHBOURS
 *   unless o.k says otherwise), from the core; the bounding-ball radius is radii × radiusScale
 * @returns {{ draw(renderer, camera, bg), stats, dispose() }}
 */
export async function createSplats(dps, o) {
  const mode = o.mode;
  if (!SPLAT_MODES.includes(mode)) throw new Error(`unknown splat mode '${mode}'`);
  sources ??= await loadShaders({ vert: 'splat.vert', frag: 'splat.frag', fsv: 'fullscreen.vert', norm: 'splat_normalize.frag' });
  const k = o.k ?? SPLAT_NEIGHBOURS;
  if (!(o.radii?.length === dps.count)) throw new Error(`${mode}: the splats need one radius a sample (the core's kthNeighbourDistances)`);
  const scale = o.radiusScale ?? 1;
  const radii = scale === 1 ? o.radii : o.radii.map((r) => r * scale);
  const mesh = new DPMesh(dps.count, { path: o.path ?? 'indexed' }).append({ ...dps, a: radii });
  const defines = { NUM_LIGHTS: o.rig.lights.length, ...pathDefines(mesh.pathName), [`SPLAT_${mode.toUpperCase()}`]: 1 };
  if (o.doubleSided) defines.DOUBLE_SIDED = 1;
  const masks = mode === 'ep' ? maskTexture() : null;
  const uniforms = {
    ...mesh.uniforms(),
    ...lightUniforms(o.rig),
    splatScale: { value: mode === 'sp' ? (o.spScale ?? 1) : 1 },
    depthOffset: { value: o.depthOffset ?? 1 },
    masks: { value: masks },
  };
  const make = (extra, props = {}) => new THREE.RawShaderMaterial({
    glslVersion: THREE.GLSL3, vertexShader: sources.vert, fragmentShader: sources.frag,
    defines: { ...defines, ...extra }, uniforms, side: THREE.DoubleSide, ...props,
  });
  const stats = { primitives: dps.count, k, meanRadius: radii.reduce((s, x) => s + x, 0) / Math.max(1, radii.length) };
  if (mode !== 'ep') {
    const scene = new THREE.Scene();
    mesh.mesh.material = make({});
    scene.add(mesh.mesh);
    return { stats, mesh, draw: (r, camera) => r.render(scene, camera), dispose: () => mesh.dispose() };
  }
  // EP: visibility pass, accumulation pass, normalisation
  const depthScene = new THREE.Scene();
  const depthMesh = new THREE.Mesh(mesh.geometry, make({ EP_DEPTH: 1 }, { colorWrite: false }));
  depthMesh.frustumCulled = false;
  depthScene.add(depthMesh);
  const accumScene = new THREE.Scene();
  const accumMesh = new THREE.Mesh(mesh.geometry, make({ EP_ACCUM: 1 }, {
    depthWrite: false, depthFunc: THREE.LessEqualDepth,
    blending: THREE.CustomBlending, blendEquation: THREE.AddEquation,
    blendSrc: THREE.OneFactor, blendDst: THREE.OneFactor, blendSrcAlpha: THREE.OneFactor, blendDstAlpha: THREE.OneFactor,
  }));
  accumMesh.frustumCulled = false;
  accumScene.add(accumMesh);
  const target = new THREE.WebGLRenderTarget(o.width, o.height, {
    type: THREE.HalfFloatType, format: THREE.RGBAFormat, depthBuffer: true,
    minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter, generateMipmaps: false,
  });
  const fsGeom = new THREE.BufferGeometry();
  fsGeom.setDrawRange(0, 3);
  const fs = new THREE.Mesh(fsGeom, new THREE.RawShaderMaterial({
    glslVersion: THREE.GLSL3, vertexShader: sources.fsv, fragmentShader: sources.norm,
    uniforms: { accum: { value: target.texture } }, depthTest: false, depthWrite: false,
  }));
  fs.frustumCulled = false;
  const fsScene = new THREE.Scene();
  fsScene.add(fs);
  const fsCam = new THREE.OrthographicCamera();
  const clear = new THREE.Color();
  return {
    stats,
    mesh,
    draw(r, camera) {
      const prevAuto = r.autoClear;
      r.getClearColor(clear);
      const prevAlpha = r.getClearAlpha();
      r.autoClear = false;
      r.setRenderTarget(target);
      r.setClearColor(0x000000, 0);
      r.clear(true, true, false);
      r.render(depthScene, camera);
      r.render(accumScene, camera);
      r.setRenderTarget(null);
      r.setClearColor(clear, prevAlpha);
      r.clear(true, true, false);
      r.render(fsScene, fsCam);
      r.autoClear = prevAuto;
    },
    dispose() { mesh.dispose(); target.dispose(); masks.dispose(); },
  };
}
