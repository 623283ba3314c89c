// Version 2's header (docs/FORMAT.md "Version 2"): the 64 bytes of version 1, the material
// table, the levels (delta, distinct DPs), the node table of an octree over the levels, a
// CRC-32. The node table is checked for consistency here, before any node is awaited:
// contiguous byte ranges from header_bytes, parents before children one level up, roots
// only at the coarsest level, records per level at least its DPs, totals as the header says.
import { DP_HEADER_BYTES, DP_MATERIAL_BYTES, DP_CHUNK_HEADER_BYTES } from './dp_constants.js';
import { DPFormatError } from './dp_format_error.js';
import { fixedHeader, materialCountOf, readMaterials } from './dp_header.js';

export const DP_LEVEL_BYTES = 8;
export const DP_NODE_BYTES = 44;
export const DP_MAX_LEVELS = 16;
export const NO_PARENT = 0xffffffff;

/** header_bytes for m materials, L levels and N nodes. */
export function headerBytesV2(materials, levels, nodes) {
  return DP_HEADER_BYTES + DP_MATERIAL_BYTES * materials + 4 + DP_LEVEL_BYTES * levels + 4 + DP_NODE_BYTES * nodes + 4;
}

function readLevels(view, at, count, base) {
  const levels = [];
  for (let k = 0; k < count; k++) {
    const o = at + DP_LEVEL_BYTES * k;
    const delta = view.getFloat32(o, true), dpCount = view.getUint32(o + 4, true);
    if (!(delta > 0 && Number.isFinite(delta)) || (k > 0 && !(delta >= levels[k - 1].delta))) {
      throw new DPFormatError(`level ${k}: bad delta ${delta} (positive, non-decreasing)`, base + o);
    }
    levels.push({ delta, dpCount });
  }
  return levels;
}

function readNodes(view, at, count, levels, headerBytes, base) {
  const nodes = [];
  let end = headerBytes;
  for (let i = 0; i < count; i++) {
    const o = at + DP_NODE_BYTES * i;
    const n = {
      index: i,
      parent: view.getUint32(o, true),
      offset: view.getUint32(o + 4, true),
      bytes: view.getUint32(o + 8, true),
      dpCount: view.getUint32(o + 12, true),
      chunkCount: view.getUint16(o + 16, true),
      level: view.getUint8(o + 18),
      boxMin: [0, 1, 2].map((a) => view.getFloat32(o + 20 + 4 * a, true)),
      boxMax: [0, 1, 2].map((a) => view.getFloat32(o + 32 + 4 * a, true)),
    };
    if (n.level >= levels.length || view.getUint8(o + 19) !== 0) throw new DPFormatError(`node ${i}: bad level ${n.level}`, base + o + 18);
    const root = n.level === levels.length - 1;
    if (root ? n.parent !== NO_PARENT : n.parent >= i || nodes[n.parent].level !== n.level + 1) {
      throw new DPFormatError(`node ${i}: bad parent ${n.parent}`, base + o);
    }
    if (n.offset !== end || (n.dpCount === 0) !== (n.bytes === 0) || (n.dpCount === 0) !== (n.chunkCount === 0) ||
        n.chunkCount > n.dpCount || n.bytes < n.chunkCount * DP_CHUNK_HEADER_BYTES) {
      throw new DPFormatError(`node ${i}: bad byte range or counts`, base + o + 4);
    }
    if (![...n.boxMin, ...n.boxMax].every(Number.isFinite)) throw new DPFormatError(`node ${i}: non-finite cell`, base + o + 20);
    end += n.bytes;
    nodes.push(n);
  }
  return { nodes, end };
}

/** Version 2: 64 bytes, the material table, the levels, the node table, a CRC-32. */
export const headerV2 = {
  /** header_bytes from the first 64 bytes; checked against the counts in parse(). */
  headerBytes(view, base) {
    const materials = materialCountOf(view, base), headerBytes = view.getUint32(60, true);
    if (headerBytes < headerBytesV2(materials, 1, 0)) {
      throw new DPFormatError(`header_bytes ${headerBytes} too small for material_count ${materials}`, base + 60);
    }
    return headerBytes;
  },
  /** The header from all of its bytes (view; the checksum already checked). */
  parse(view, base) {
    const h = fixedHeader(view, base);
    h.materials = readMaterials(view, DP_HEADER_BYTES, h.materialCount);
    const levelsAt = DP_HEADER_BYTES + DP_MATERIAL_BYTES * h.materialCount;
    const levelCount = view.getUint32(levelsAt, true);
    if (levelCount < 1 || levelCount > DP_MAX_LEVELS) throw new DPFormatError(`bad level count ${levelCount}`, base + levelsAt);
    const nodesAt = levelsAt + 4 + DP_LEVEL_BYTES * levelCount;
    if (nodesAt + 4 > h.headerBytes) throw new DPFormatError('header_bytes disagrees with the level count', base + 60);
    const nodeCount = view.getUint32(nodesAt, true);
    if (h.headerBytes !== headerBytesV2(h.materialCount, levelCount, nodeCount)) {
      throw new DPFormatError(`header_bytes ${h.headerBytes} disagrees with ${levelCount} levels and ${nodeCount} nodes`, base + 60);
    }
    h.levels = readLevels(view, levelsAt + 4, levelCount, base);
    const { nodes, end } = readNodes(view, nodesAt + 4, nodeCount, h.levels, h.headerBytes, base);
    const perLevel = h.levels.map(() => 0);
    let records = 0, chunks = 0;
    for (const n of nodes) {
      perLevel[n.level] += n.dpCount;
      records += n.dpCount;
      chunks += n.chunkCount;
    }
    // Ring copies: a level's nodes hold each of its DPs at least once.
    h.levels.forEach((l, k) => {
      if (perLevel[k] < l.dpCount || (perLevel[k] === 0) !== (l.dpCount === 0)) {
        throw new DPFormatError(`node counts disagree with level ${k}`, base + nodesAt);
      }
    });
    if (records !== h.dpCount) throw new DPFormatError(`the nodes hold ${records} records, the header says ${h.dpCount}`, base + 8);
    if (chunks !== h.chunkCount) throw new DPFormatError(`the nodes hold ${chunks} chunks, the header says ${h.chunkCount}`, base + 16);
    h.nodes = nodes;
    h.dataEnd = end;
    return h;
  },
};
