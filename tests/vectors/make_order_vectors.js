// Cuts teapot_grid3_packed.dp (one chunk, one material, 13-byte records) into the chunk
// orders that pin docs/FORMAT.md's source-order rule, for make_vectors.sh:
//   teapot_grid3_material_return.dp  material 0, then material 1, then material 0 again with
//     lower source indices (valid: only consecutive chunks of one material must increase),
//     the last chunk two DPs (the smallest payload a chunk of more than one DP can take)
//   refused/teapot_grid3_source_order.dp  two chunks of material 0, the second's sources
//     below the first's (refused)
//   refused/material_count_cap.dp  a header of 2^24 + 1 materials (refused before the
//     reader buffers what it declares)
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { crc32 } from '../../format/crc32.js';
import { DP_CHUNK_HEADER_BYTES, DP_HEADER_BYTES, DP_MATERIAL_BYTES, DP_MAX_MATERIALS, DP_PACKED_BYTES } from '../../format/dp_constants.js';
import { decodeDP } from '../../format/dp_decoder.js';

const dir = path.dirname(fileURLToPath(import.meta.url));
const source = readFileSync(path.join(dir, 'teapot_grid3_packed.dp'));
const { header, dps } = decodeDP(source);
if (header.chunkCount !== 1 || header.sizedRecords) throw new Error('expected one chunk of unsized packed records');
const recordsAt = source.length - dps.count * DP_PACKED_BYTES;
const record = (k) => source.subarray(recordsAt + k * DP_PACKED_BYTES, recordsAt + (k + 1) * DP_PACKED_BYTES);

function varint(x) {
  const out = [];
  while (x >= 128) { out.push((x & 0x7f) | 0x80); x = Math.floor(x / 128); }
  out.push(x);
  return out;
}

// DPs [lo, hi) of the source file as one chunk of `material`, its sources as steps.
function chunk(lo, hi, material) {
  const sources = [0]; // coding byte: steps
  for (let k = lo + 1; k < hi; k++) sources.push(...varint(dps.src[k] - dps.src[k - 1]));
  const payload = sources.length + (hi - lo) * DP_PACKED_BYTES;
  const out = new Uint8Array(DP_CHUNK_HEADER_BYTES + payload);
  const dv = new DataView(out.buffer);
  dv.setUint32(0, payload, true);
  dv.setUint32(4, hi - lo, true);
  dv.setUint32(8, material, true);
  dv.setUint32(12, dps.src[lo], true);
  out.set(sources, DP_CHUNK_HEADER_BYTES);
  for (let k = lo; k < hi; k++) out.set(record(k), DP_CHUNK_HEADER_BYTES + sources.length + (k - lo) * DP_PACKED_BYTES);
  dv.setUint32(16, crc32(out, DP_CHUNK_HEADER_BYTES, out.length, crc32(out, 0, 16)), true);
  return out;
}

// The source header with `materials` (rgb diffuse + rgb specular each) and `chunks` chunks.
function headerWith(materials, chunks) {
  const bytes = DP_HEADER_BYTES + DP_MATERIAL_BYTES * materials.length + 4;
  const out = new Uint8Array(bytes);
  out.set(source.subarray(0, DP_HEADER_BYTES));
  const dv = new DataView(out.buffer);
  dv.setUint32(16, chunks, true);
  dv.setUint32(56, materials.length, true);
  dv.setUint32(60, bytes, true);
  materials.forEach((m, i) => out.set(m, DP_HEADER_BYTES + DP_MATERIAL_BYTES * i));
  dv.setUint32(bytes - 4, crc32(out, 0, bytes - 4), true);
  return out;
}

const join = (...parts) => Buffer.concat(parts.map((p) => Buffer.from(p.buffer, p.byteOffset, p.length)));
const material0 = source.subarray(DP_HEADER_BYTES, DP_HEADER_BYTES + DP_MATERIAL_BYTES);
const material1 = [200, 60, 40, 255, 255, 255];
const n = dps.count, third = Math.floor(n / 3);

writeFileSync(path.join(dir, 'teapot_grid3_material_return.dp'),
  join(headerWith([material0, material1], 3), chunk(third, n, 0), chunk(2, third, 1), chunk(0, 2, 0)));
writeFileSync(path.join(dir, 'refused', 'teapot_grid3_source_order.dp'),
  join(headerWith([material0], 2), chunk(third, n, 0), chunk(0, third, 0)));

// Only the 64 bytes: material_count and header_bytes agree, the rest is never reached.
const cap = new Uint8Array(source.subarray(0, DP_HEADER_BYTES));
new DataView(cap.buffer).setUint32(56, DP_MAX_MATERIALS + 1, true);
new DataView(cap.buffer).setUint32(60, DP_HEADER_BYTES + DP_MATERIAL_BYTES * (DP_MAX_MATERIALS + 1) + 4, true);
writeFileSync(path.join(dir, 'refused', 'material_count_cap.dp'), cap);
