// A scene as it streams in: its .dp header first, then chunk after chunk appended to the
// GPU's DP data (DPMesh) in the colours the app's material says, and once the last chunk is
// in, every DP joined in one set of arrays for what needs them all (the splat radii, the
// reference's colours, the up axis, the debug views' ranges). A version-2 file's scene
// grows node by node instead and draws the cut its view asks for (web/lod/lod_scene.js).
import { concatChunks } from '../../format/dp_records.js';
import { DPMesh } from '../render/dp_mesh.js';
import { boundsSphere } from '../render/view.js';
import { LodScene } from '../lod/lod_scene.js';

/** The DPs in the material's colours where it overrides the file's, else as they are. */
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

let scenes = 0, meshes = 0; // ids: a drawable made for one scene or mesh is never reused for another

export class StreamedScene {
  /** reference: async () => mesh for the reference mode, or null */
  constructor(header, { name = 'scene', reference = null, budget = Infinity } = {}) {
    const { center, radius } = boundsSphere(header.bboxMin, header.bboxMax);
    Object.assign(this, {
      id: ++scenes, header, name,
      mesh: new DPMesh(header.dpCount), meshId: ++meshes,
      chunks: [], loaded: 0, dps: null, effective: null, complete: false,
      center, radius, reference, referenceMesh: null, radii: null,
    });
    this.lod = header.version === 2 ? new LodScene(header, this.mesh, { budget }) : null;
  }

  /** Nodes of a version-2 file (format/dp_hierarchy_decoder.js: { index, node, dps }). */
  appendNodes(nodes, material) {
    this.lod.add(nodes, (dps) => recolor(dps, material));
    this.loaded = this.mesh.count;
  }

  append(chunks, material) {
    for (const c of chunks) {
      this.mesh.append(recolor(c, material));
      this.chunks.push(c);
      this.loaded += c.count;
    }
  }

  /** All chunks are in (or no more will come). */
  end() {
    if (this.complete) return;
    if (this.lod) this.lod.ended = true;
    this.dps = this.lod ? this.lod.cutDps() : concatChunks(this.chunks);
    this.chunks = [];
    this.complete = true;
  }

  /** The DPs repacked in the material's colours: a new mesh, and a new meshId. */
  recolor(material) {
    const old = this.mesh;
    this.mesh = new DPMesh(this.header.dpCount);
    if (this.lod) this.lod.remesh(this.mesh, (dps) => recolor(dps, material));
    else if (this.complete) this.mesh.append(recolor(this.dps, material));
    else for (const c of this.chunks) this.mesh.append(recolor(c, material));
    this.meshId = ++meshes;
    this.effective = null;
    old.dispose();
  }

  /** Every DP in the colours drawn (complete scenes). */
  effectiveDPs(material) {
    this.effective ??= recolor(this.dps, material);
    return this.effective;
  }

  /** { count, ku, kv } of the DPs in so far. */
  curvatures() {
    if (this.complete) return this.dps;
    const ku = new Float32Array(this.loaded), kv = new Float32Array(this.loaded);
    let at = 0;
    for (const c of this.chunks) {
      ku.set(c.ku, at);
      kv.set(c.kv, at);
      at += c.count;
    }
    return { count: this.loaded, ku, kv };
  }

  dispose() {
    this.lod?.fetcher?.stop();
    this.mesh.dispose();
  }
}
