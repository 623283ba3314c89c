// GPU resources for decoded DPs: one RGBA32F data texture (4 texels a DP, layout in
// shaders/dp_fetch.glsl) and an attribute-less geometry whose vertices find their DP and
// corner from gl_VertexID / gl_InstanceID (vertex pulling). Chunks can be appended as they
// stream in. The drawing paths (docs/RENDERING.md §3 has the measurements):
//   'indexed'      one draw, 6 indices a DP, 4 vertices a DP (default)
//   'nonindexed'   one draw, 6 vertices a DP, no index buffer
//   'instanced:K'  K DPs an instance (one shared index buffer of 6K)
//   'attributes'   the same four texels as per-vertex attributes (4 copies a DP): the
//                  classic expanded mesh, kept to measure the others against
import * as THREE from 'three';
import { layerOf } from './normal_maps.js';
import { rhoOf } from '../../format/dp_rectangle.js';

export const DP_TEX_SHIFT = 12;
export const DP_TEX_WIDTH = 1 << DP_TEX_SHIFT;
export const DP_TEXELS = 4;

export function packColor(rgb, k) {
  return rgb[3 * k] + 256 * rgb[3 * k + 1] + 65536 * rgb[3 * k + 2];
}

/** Writes DPs first..first+count-1 of `dps` into `out` (Float32Array, 16 floats a DP) at DP `at`. */
export function packDPs(dps, out, at = 0, first = 0, count = dps.count) {
  for (let j = 0; j < count; j++) {
    const k = first + j;
    const o = 16 * (at + j);
    out[o] = dps.position[3 * k]; out[o + 1] = dps.position[3 * k + 1]; out[o + 2] = dps.position[3 * k + 2];
    out[o + 3] = dps.a[k];
    out[o + 4] = dps.u[3 * k]; out[o + 5] = dps.u[3 * k + 1]; out[o + 6] = dps.u[3 * k + 2];
    out[o + 7] = dps.b[k];
    out[o + 8] = dps.n[3 * k]; out[o + 9] = dps.n[3 * k + 1]; out[o + 10] = dps.n[3 * k + 2];
    out[o + 11] = dps.ku[k];
    out[o + 12] = packColor(dps.diffuse, k);
    out[o + 13] = packColor(dps.specular, k);
    out[o + 14] = dps.kv[k];
    out[o + 15] = layerOf(rhoOf(dps.ku[k], dps.kv[k]));
  }
}

export function parsePath(path = 'indexed') {
  if (path === 'indexed' || path === 'nonindexed' || path === 'attributes') return { kind: path };
  const m = /^instanced:(\d+)$/.exec(path);
  if (m && Number(m[1]) >= 1) return { kind: 'instanced', k: Number(m[1]) };
  throw new Error(`unknown drawing path '${path}' (indexed, nonindexed, instanced:K, attributes)`);
}

/** The shader defines a path needs (merged into the material's). */
export function pathDefines(path) {
  const p = parsePath(path);
  const d = { DP_TEX_SHIFT };
  if (p.kind === 'nonindexed') d.DP_NON_INDEXED = 1;
  if (p.kind === 'instanced') d.DP_QUADS_PER_INSTANCE = p.k;
  if (p.kind === 'attributes') d.DP_ATTRIBUTES = 1;
  return d;
}

export class DPMesh {
  /**
   * @param {number} capacity  DPs the buffers hold (the header's dp_count when streaming)
   * @param {{path?: string}} options
   */
  constructor(capacity, { path = 'indexed' } = {}) {
    this.capacity = Math.max(1, capacity);
    this.count = 0;
    this.path = parsePath(path);
    this.pathName = path;
    const rows = Math.max(1, Math.ceil((DP_TEXELS * this.capacity) / DP_TEX_WIDTH));
    this.data = new Float32Array(DP_TEX_WIDTH * rows * 4);
    this.texture = new THREE.DataTexture(this.data, DP_TEX_WIDTH, rows, THREE.RGBAFormat, THREE.FloatType);
    this.texture.minFilter = this.texture.magFilter = THREE.NearestFilter;
    this.texture.generateMipmaps = false;
    this.texture.colorSpace = THREE.NoColorSpace;
    this.texture.needsUpdate = true;
    this.geometry = this._makeGeometry();
    this._uniforms = { dpData: { value: this.texture }, dpCount: { value: 0 } };
    this.mesh = new THREE.Mesh(this.geometry);
    this.mesh.frustumCulled = false;
  }

  _makeGeometry() {
    const p = this.path, cap = this.capacity;
    if (p.kind === 'indexed') {
      const g = new THREE.BufferGeometry();
      g.setIndex(new THREE.BufferAttribute(quadIndices(cap), 1));
      g.setDrawRange(0, 0);
      return g;
    }
    if (p.kind === 'nonindexed') {
      const g = new THREE.BufferGeometry();
      g.setDrawRange(0, 0);
      return g;
    }
    if (p.kind === 'instanced') {
      const g = new THREE.InstancedBufferGeometry();
      g.setIndex(new THREE.BufferAttribute(quadIndices(p.k), 1));
      g.instanceCount = 0;
      return g;
    }
    // attributes: four copies of the DP's texels, one per corner, plus the corner number
    const g = new THREE.BufferGeometry();
    this.attrData = [0, 1, 2, 3].map(() => new Float32Array(16 * cap));
    for (let t = 0; t < 4; t++) g.setAttribute(`aT${t}`, new THREE.BufferAttribute(this.attrData[t], 4));
    const corner = new Float32Array(4 * cap);
    for (let i = 0; i < 4 * cap; i++) corner[i] = i & 3;
    g.setAttribute('aCorner', new THREE.BufferAttribute(corner, 1));
    g.setIndex(new THREE.BufferAttribute(quadIndices(cap), 1));
    g.setDrawRange(0, 0);
    return g;
  }

  /** Adds decoded DPs (a decoder chunk, or all of them). */
  append(dps) {
    if (this.count + dps.count > this.capacity) throw new Error(`DPMesh: ${this.count + dps.count} DPs exceed the capacity ${this.capacity}`);
    packDPs(dps, this.data, this.count);
    if (this.path.kind === 'attributes') {
      for (let j = 0; j < dps.count; j++) {
        const o = 16 * (this.count + j);
        for (let c = 0; c < 4; c++) {
          for (let t = 0; t < 4; t++) this.attrData[t].set(this.data.subarray(o + 4 * t, o + 4 * t + 4), 4 * (4 * (this.count + j) + c));
        }
      }
      for (const t of [0, 1, 2, 3]) this.geometry.attributes[`aT${t}`].needsUpdate = true;
    }
    this.count += dps.count;
    this._uniforms.dpCount.value = this.count;
    this.texture.needsUpdate = true;
    this._setRange();
    return this;
  }

  _setRange() {
    const p = this.path;
    if (p.kind === 'instanced') this.geometry.instanceCount = Math.ceil(this.count / p.k);
    else this.geometry.setDrawRange(0, 6 * this.drawnCount); // 6 indices, or 6 vertices, a DP
  }

  /** DPs drawn: all of them, or those drawOnly chose. */
  get drawnCount() {
    return this._drawn ?? this.count;
  }

  /**
   * Draws only the DPs at `indices` (Uint32Array, mesh order; the indexed path): a level of
   * detail's cut of what the mesh holds (web/lod/lod_scene.js). null draws them all again.
   */
  drawOnly(indices) {
    if (this.path.kind !== 'indexed') throw new Error(`DPMesh: drawOnly needs the indexed path, not '${this.pathName}'`);
    const idx = this.geometry.index.array;
    if (indices === null) idx.set(quadIndices(this.capacity));
    else {
      for (let q = 0; q < indices.length; q++) writeQuad(idx, q, indices[q]);
    }
    this._drawn = indices === null ? null : indices.length;
    this.geometry.index.needsUpdate = true;
    this._setRange();
  }

  /**
   * Front-to-back order for a viewpoint (indexed and attributes paths): rewrites the index
   * buffer so that nearer DPs draw first and early depth tests reject what they hide.
   */
  sortForView(eye) {
    if (this.path.kind !== 'indexed' && this.path.kind !== 'attributes') return false;
    const n = this.count, d = new Float64Array(n), order = new Uint32Array(n);
    for (let i = 0; i < n; i++) {
      const o = 16 * i;
      const dx = this.data[o] - eye[0], dy = this.data[o + 1] - eye[1], dz = this.data[o + 2] - eye[2];
      d[i] = dx * dx + dy * dy + dz * dz;
      order[i] = i;
    }
    order.sort((a, b) => d[a] - d[b]);
    const idx = this.geometry.index.array;
    for (let q = 0; q < n; q++) writeQuad(idx, q, order[q]);
    this.geometry.index.needsUpdate = true;
    return true;
  }

  /** Uniforms the DP materials read from the mesh. */
  uniforms() {
    return this._uniforms;
  }

  dispose() {
    this.geometry.dispose();
    this.texture.dispose();
  }
}

export function quadIndices(quads) {
  const idx = new Uint32Array(6 * quads);
  for (let q = 0; q < quads; q++) writeQuad(idx, q, q);
  return idx;
}

// Quad q of an index buffer draws DP `dp`: two triangles over its 4 vertices.
function writeQuad(idx, q, dp) {
  const b = 4 * dp, o = 6 * q;
  idx[o] = b; idx[o + 1] = b + 1; idx[o + 2] = b + 2;
  idx[o + 3] = b; idx[o + 4] = b + 2; idx[o + 5] = b + 3;
}

/** World-space corners of every DP rectangle, 4 a DP in corner order (bench baseline). */
export function expandedCorners(dps) {
  const out = new Float32Array(12 * dps.count);
  for (let k = 0; k < dps.count; k++) {
    const x = dps.position, u = dps.u, v = dps.v;
    for (let c = 0; c < 4; c++) {
      const sx = c === 1 || c === 2 ? 1 : -1, sy = c >= 2 ? 1 : -1;
      for (let i = 0; i < 3; i++) {
        out[12 * k + 3 * c + i] = x[3 * k + i] + sx * dps.a[k] * u[3 * k + i] + sy * dps.b[k] * v[3 * k + i];
      }
    }
  }
  return out;
}
