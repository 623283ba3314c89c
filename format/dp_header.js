// The .dp header (docs/FORMAT.md "Header"): the 64 bytes every version lays out alike,
// and version 1's whole header (those bytes, the material table, the checksum).
import { CHUNK_CODINGS } from './chunk_codings.js';
import {
  DP_HEADER_BYTES, DP_MATERIAL_BYTES, DP_MAX_CHUNK, DP_MAX_MATERIALS, ENCODING_RAW, FLAG_SIZED_RECORDS,
} from './dp_constants.js';
import { DPFormatError } from './dp_format_error.js';
import { headerValueProblem } from './dp_value_checks.js';

/** The fields of the first 64 bytes (view), checked; base is their file offset. */
export function fixedHeader(view, base) {
  const encoding = view.getUint8(6);
  const coding = CHUNK_CODINGS[encoding];
  if (!coding) throw new DPFormatError(`unknown encoding ${encoding}`, base + 6);
  const source = view.getUint8(7);
  if (source > 1) throw new DPFormatError(`unknown source kind ${source}`, base + 7);
  const h = {
    version: view.getUint16(4, true),
    encoding,
    encodingName: coding.name,
    source: source === 0 ? 'mesh' : 'parametric',
    dpCount: view.getUint32(8, true),
    sampleCount: view.getUint32(12, true),
    chunkCount: view.getUint32(16, true),
    grid: view.getUint16(20, true),
    flags: view.getUint16(22, true),
    bboxMin: [view.getFloat32(24, true), view.getFloat32(28, true), view.getFloat32(32, true)],
    bboxMax: [view.getFloat32(36, true), view.getFloat32(40, true), view.getFloat32(44, true)],
    eps: view.getFloat32(48, true),
    delta: view.getFloat32(52, true),
    materialCount: view.getUint32(56, true),
    headerBytes: view.getUint32(60, true),
    materials: [],
  };
  for (let i = 0; i < 3; i++) {
    if (!Number.isFinite(h.bboxMin[i]) || !Number.isFinite(h.bboxMax[i])) {
      throw new DPFormatError('non-finite bounding box', base + 24 + 4 * i);
    }
    if (h.bboxMin[i] > h.bboxMax[i]) throw new DPFormatError('inverted bounding box', base + 24 + 4 * i);
  }
  if (!(h.eps > 0 && h.eps <= 1)) throw new DPFormatError(`eps ${h.eps} outside (0, 1]`, base + 48);
  if (!(h.delta > 0 && Number.isFinite(h.delta))) throw new DPFormatError(`delta ${h.delta} is not a positive number`, base + 52);
  if (!coding.usesMaterials && h.materialCount !== 0) {
    throw new DPFormatError(`material_count ${h.materialCount} must be 0 in the ${coding.name} encoding`, base + 56);
  }
  if ((h.flags & ~FLAG_SIZED_RECORDS) !== 0) throw new DPFormatError(`unknown flags 0x${h.flags.toString(16)}`, base + 22);
  if (h.flags !== 0 && (encoding === ENCODING_RAW || h.source !== 'parametric')) {
    throw new DPFormatError('the sized-records flag is for packed or compressed parametric files', base + 22);
  }
  // Mesh records always carry size bytes; fitted parametric ones when the flag says so.
  h.sizedRecords = h.source === 'mesh' || (h.flags & FLAG_SIZED_RECORDS) !== 0;
  if (h.source === 'parametric' && h.grid < 2) throw new DPFormatError(`parametric file with grid ${h.grid} < 2`, base + 20);
  if (h.chunkCount > h.dpCount) throw new DPFormatError(`chunk_count ${h.chunkCount} exceeds dp_count ${h.dpCount}`, base + 16);
  if (h.dpCount > h.chunkCount * DP_MAX_CHUNK) {
    throw new DPFormatError(`dp_count ${h.dpCount} cannot fit in ${h.chunkCount} chunks of at most ${DP_MAX_CHUNK}`, base + 8);
  }
  const problem = headerValueProblem(h);
  if (problem) throw new DPFormatError(problem, base + 24);
  h.s = Math.sqrt(2 * h.eps - h.eps * h.eps);
  h.diagonal = Math.hypot(h.bboxMax[0] - h.bboxMin[0], h.bboxMax[1] - h.bboxMin[1], h.bboxMax[2] - h.bboxMin[2]);
  return h;
}

/** The material table of `count` entries at view offset `at`. */
export function readMaterials(view, at, count) {
  const materials = [];
  for (let m = 0; m < count; m++) {
    const o = at + DP_MATERIAL_BYTES * m;
    materials.push({
      diffuse: [view.getUint8(o), view.getUint8(o + 1), view.getUint8(o + 2)],
      specular: [view.getUint8(o + 3), view.getUint8(o + 4), view.getUint8(o + 5)],
    });
  }
  return materials;
}

/** material_count from the first 64 bytes, refused above DP_MAX_MATERIALS. */
export function materialCountOf(view, base) {
  const materials = view.getUint32(56, true);
  if (materials > DP_MAX_MATERIALS) {
    throw new DPFormatError(`material_count ${materials} is more than a file may hold (${DP_MAX_MATERIALS})`, base + 56);
  }
  return materials;
}

/** Version 1: 64 bytes, the material table, a CRC-32. */
export const headerV1 = {
  /** header_bytes from the first 64 bytes, checked against material_count. */
  headerBytes(view, base) {
    const materials = materialCountOf(view, base), headerBytes = view.getUint32(60, true);
    if (headerBytes !== DP_HEADER_BYTES + DP_MATERIAL_BYTES * materials + 4) {
      throw new DPFormatError(`header_bytes ${headerBytes} disagrees with material_count ${materials}`, base + 60);
    }
    return headerBytes;
  },
  /** The header from all of its bytes (view; the checksum already checked). */
  parse(view, base) {
    const h = fixedHeader(view, base);
    // (version 2's dp_count counts every level's records, ring copies too: no such bound)
    if (h.dpCount > h.sampleCount) throw new DPFormatError(`dp_count ${h.dpCount} exceeds sample_count ${h.sampleCount}`, base + 8);
    h.materials = readMaterials(view, DP_HEADER_BYTES, h.materialCount);
    return h;
  },
};
