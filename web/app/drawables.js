// What a pane draws for a mode (the same assembly as render_page.js): the DP modes and
// debug views over the streamed DPMesh, SP/RP/EP from the same samples once the whole scene
// is there (radii from the core), the reference mesh from the core's reference geometry.
// A drawable is { draw(renderer, camera), dispose(), primitives(), unit } or, where there is
// nothing to draw yet, { note } saying why.
import * as THREE from 'three';
import { createDPDrawable } from '../render/dp_material.js';
import { createSplats, SPLAT_NEIGHBOURS } from '../render/splats.js';
import { DP_MODES, SPLAT_MODES, DEBUG_MODES } from '../render/render_modes.js';
import { createReferenceMesh, dominantColors } from '../render/reference_mesh.js';
import { falseColorRange } from '../render/debug_views.js';
import { modeLabel } from './mode_labels.js';

/** Whether the mode draws the DPs themselves (its drawable is quick, and awaited). */
export const isDPMode = (m) => DP_MODES.includes(m) || DEBUG_MODES.includes(m);

/**
 * What a drawable depends on, as a string: a pane redraws with the one it has while the
 * key is the same. target: { width, height }; view: { doubleSided, rigVersion }.
 */
export function drawableKey(sc, mode, target, view) {
  if (!sc) return 'none';
  const base = `${mode}|${view.doubleSided}|${view.rigVersion}|${sc.id}`;
  if (DP_MODES.includes(mode)) return `${base}|${sc.meshId}`;
  if (mode === 'ep') return `${base}|${sc.meshId}|${sc.complete}|${target.width}x${target.height}`;
  return `${base}|${sc.meshId}|${sc.complete}`;
}

/**
 * The drawable of `mode` for scene sc, at target { width, height, renderer }.
 * ctx: { rig, doubleSided, material, normalMaps, shaders (the DP shaders' promise),
 * kthNeighbourDistances (position, k) → Promise<Float32Array>, or none }
 */
export async function buildDrawable(sc, mode, target, ctx) {
  if (!sc) return { note: '' };
  const { rig, doubleSided } = ctx;
  await ctx.shaders;
  if (isDPMode(mode)) {
    const debug = {};
    if (DEBUG_MODES.includes(mode) && mode !== 'wireframe' && mode !== 'rho') {
      const dps = sc.curvatures();
      if (dps.count) debug.range = falseColorRange(dps, mode);
    }
    const mesh = sc.mesh;
    const dr = await createDPDrawable({
      mode, mesh, rig, normalMaps: ctx.normalMaps, doubleSided, debug, width: target.width, height: target.height,
      bbox: [sc.header.bboxMin, sc.header.bboxMax],
    });
    return { draw: (r, c) => dr.draw(r, c), dispose: () => dr.dispose?.(), primitives: () => mesh.drawnCount, unit: 'DPs' };
  }
  if (SPLAT_MODES.includes(mode)) {
    if (!sc.complete) return { note: `${modeLabel(mode)}: waits for the whole scene…` };
    if (!ctx.kthNeighbourDistances) return { note: `${modeLabel(mode)}: needs the core for its radii` };
    sc.radii ??= ctx.kthNeighbourDistances(sc.dps.position, SPLAT_NEIGHBOURS);
    let radii;
    try {
      radii = await sc.radii;
    } catch (e) {
      sc.radii = null; // asked again the next time (a cancelled build restarts the core)
      return { note: `${modeLabel(mode)}: ${e.message}` };
    }
    const dps = sc.effectiveDPs(ctx.material);
    const sp = await createSplats(dps, { mode, rig, doubleSided, renderer: target.renderer, width: target.width, height: target.height, radii });
    return { draw: (r, c) => sp.draw(r, c), dispose: () => sp.dispose(), primitives: () => dps.count, unit: 'splats' };
  }
  if (mode === 'reference') return referenceDrawable(sc, ctx);
  throw new Error(`unknown mode '${mode}'`);
}

async function referenceDrawable(sc, { rig, doubleSided, material }) {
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
  const { kd, ks } = material.override ? { kd: material.diffuse, ks: material.specular } : dominantColors(sc.dps);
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
