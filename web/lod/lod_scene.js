// A version-2 scene on screen (docs/HIERARCHY.md): the nodes that have arrived live in the
// scene's DPMesh, and each frame draws the cut the view asks for (view_cut.js), so a parent
// stays drawn until all of its children are there. A DP in several nodes of one level (the
// overlap ring) is drawn once.
import * as THREE from 'three';
import { nodeChildren } from '../../format/dp_cut.js';
import { pickRecords } from '../../format/dp_records.js';
import { viewCut } from './view_cut.js';

export const DEFAULT_PIXEL_THRESHOLD = 2;
// The budget slider's range (web/app/panel.js): 0 … this many DPs.
export const MAX_BUDGET = 4000000;

export class LodScene {
  /** header: a version-2 header (format/dp_header_v2.js); mesh: the scene's DPMesh. */
  constructor(header, mesh, { budget = Infinity, threshold = DEFAULT_PIXEL_THRESHOLD } = {}) {
    this.header = header;
    this.nodes = header.nodes;
    this.mesh = mesh;
    this.children = nodeChildren(this.nodes);
    this.present = this.nodes.map(() => false);
    this.first = new Uint32Array(this.nodes.length); // each node's first DP in the mesh
    this.dps = this.nodes.map(() => null);
    this.budget = budget;
    this.threshold = threshold;
    this.bytesLoaded = 0;
    this.nodesLoaded = 0;
    this.last = { cut: [], records: 0, wanted: [], limited: false, drawn: 0 };
    this._key = null; // the cut drawn, as text (null: none chosen yet, so the first is drawn)
    // until the download ends, nothing is drawn before every coarsest node is in: the whole
    // model at once, never a part of it; after, what arrived (a file cut short) is drawn
    this.ended = false;
    this.fetcher = null; // a NodeFetcher (node_fetcher.js), where the scene came from a server
    this._boxes = this.nodes.map((n) => new THREE.Box3(new THREE.Vector3(...n.boxMin), new THREE.Vector3(...n.boxMax)));
    // the coarsest level is always drawn: the least a budget can be
    this.floor = this.nodes.reduce((s, n) => s + (n.level === header.levels.length - 1 ? n.dpCount : 0), 0);
  }

  /** Nodes decoded ({ index, node, dps }); prepare(dps) gives what the mesh takes (colours). */
  add(results, prepare = (dps) => dps) {
    for (const { index, node, dps } of results) {
      if (this.present[index]) continue;
      this.first[index] = this.mesh.count;
      if (dps) this.mesh.append(prepare(dps));
      this.dps[index] = dps;
      this.present[index] = true;
      this.bytesLoaded += node.bytes;
      this.nodesLoaded++;
    }
    this._key = null; // the cut may change
  }

  /** The nodes in, packed anew into `mesh` (new colours): the cut is drawn from it. */
  remesh(mesh, prepare) {
    this.mesh = mesh;
    this.nodes.forEach((n, i) => {
      if (!this.present[i]) return;
      this.first[i] = mesh.count;
      if (this.dps[i]) mesh.append(prepare(this.dps[i]));
    });
    this._key = null;
  }

  /** Picks the cut for `camera` (a THREE.PerspectiveCamera, matrices current) on a view `height` pixels high. */
  update(camera, height) {
    const frustum = new THREE.Frustum().setFromProjectionMatrix(
      new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse));
    const perUnit = height / (2 * Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2));
    const eye = camera.position, levels = this.header.levels, least = 1e-9 * this.header.diagonal;
    const view = {
      budget: this.budget, threshold: this.threshold, wholeRoots: !this.ended,
      visible: (i) => frustum.intersectsBox(this._boxes[i]),
      // a rectangle of the node's level is at most its delta wide (SPEC §1), at the box's nearest point
      pixels: (i) => (levels[this.nodes[i].level].delta * perUnit) / Math.max(this._boxes[i].distanceToPoint(eye), least),
    };
    const r = viewCut(this.nodes, this.present, this.children, view);
    const key = r.cut.join(',');
    if (key !== this._key) {
      this._key = key;
      r.drawn = this._draw(r.cut);
    } else r.drawn = this.last.drawn;
    this.last = r;
    this.fetcher?.want(r.wanted);
    return r;
  }

  // Mesh indices of the cut's DPs, each (level, source) once.
  _draw(cut) {
    const seen = new Set(), out = [];
    this._picks = [];
    for (const i of cut) {
      const src = this.dps[i]?.src;
      if (!src) continue;
      const level = this.nodes[i].level * 2 ** 32;
      for (let k = 0; k < src.length; k++) {
        const key = level + src[k];
        if (seen.has(key)) continue;
        seen.add(key);
        out.push(this.first[i] + k);
        this._picks.push([this.dps[i], k]);
      }
    }
    const indices = Uint32Array.from(out);
    this.drawnIndices = indices;
    this.mesh.drawOnly(indices);
    return indices.length;
  }

  /** The DPs drawn now, as one set of records (for the baselines, which need every sample). */
  cutDps() {
    return pickRecords(this._picks ?? []);
  }

  stats() {
    const levels = [...new Set(this.last.cut.map((i) => this.nodes[i].level))].sort();
    return {
      nodes: this.nodes.length, nodesLoaded: this.nodesLoaded, bytesLoaded: this.bytesLoaded,
      bytes: this.header.dataEnd, drawn: this.last.drawn, budget: this.budget, floor: this.floor,
      levels, wanted: this.last.wanted.length, limited: this.last.limited,
    };
  }
}
