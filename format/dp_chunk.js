// One chunk (docs/FORMAT.md "Chunk"): its 20-byte header checked against the file's header
// before the payload is awaited, then, once whole and its CRC-32 checked, decoded by the
// file's chunk coding with every DP's values checked.
import { DP_CHUNK_HEADER_BYTES, DP_MAX_CHUNK, NO_MATERIAL } from './dp_constants.js';
import { DPFormatError } from './dp_format_error.js';
import { crc32 } from './crc32.js';
import { newRecords } from './dp_records.js';
import { dpValueProblem } from './dp_value_checks.js';
import { PayloadReader } from './payload_reader.js';

/**
 * The chunk header's fields (view: its 20 bytes, at file offset base), checked against
 * header h, the file's coding, the DPs before it (dpsBefore) and, when known, the file's
 * length. `index` is the chunk's number in the file.
 */
export function chunkHeader(view, base, { h, coding, index, dpsBefore, totalBytes }) {
  const chunk = {
    payload: view.getUint32(0, true),
    count: view.getUint32(4, true),
    material: view.getUint32(8, true),
    firstSrc: view.getUint32(12, true),
    crc: view.getUint32(16, true),
  };
  const { payload, count, material } = chunk;
  if (count === 0 || count > DP_MAX_CHUNK) throw new DPFormatError(`chunk ${index} holds ${count} DPs (must be 1..${DP_MAX_CHUNK})`, base + 4);
  if (dpsBefore + count > h.dpCount) throw new DPFormatError(`chunk ${index} exceeds dp_count ${h.dpCount}`, base + 4);
  const [least, most] = coding.payloadBounds(count, chunk.firstSrc, h);
  if (payload < least || payload > most) {
    throw new DPFormatError(`chunk ${index}: payload_bytes ${payload} impossible for ${count} DPs`, base);
  }
  if (totalBytes !== undefined && base + DP_CHUNK_HEADER_BYTES + payload > totalBytes) {
    throw new DPFormatError(`chunk ${index} overruns the end of the file`, base);
  }
  if (coding.usesMaterials ? material >= h.materialCount : material !== NO_MATERIAL) {
    throw new DPFormatError(`chunk ${index}: bad material index ${material}`, base + 8);
  }
  return chunk;
}

/**
 * The source-order rule (docs/FORMAT.md "Chunk"): a chunk's first source index is greater
 * than the previous chunk's last where both chunks have the same material; a chunk of
 * another material starts afresh. `previous` is { material, lastSrc } or null.
 */
function checkSourceOrder(previous, chunk, base) {
  if (previous && previous.material === chunk.material && chunk.firstSrc <= previous.lastSrc) {
    throw new DPFormatError(`source index ${chunk.firstSrc} does not increase`, base + 12);
  }
}

/**
 * Decodes a whole chunk (bytes: its header and payload, at file offset base) whose header
 * `chunk` was read by chunkHeader. `first` is the file index of its first DP, `previous`
 * the previous chunk's { material, lastSrc } (null for the first).
 */
export function decodeChunk(bytes, base, chunk, { h, coding, index, first, previous }) {
  const end = DP_CHUNK_HEADER_BYTES + chunk.payload; // exclusive
  const sum = crc32(bytes, DP_CHUNK_HEADER_BYTES, end, crc32(bytes, 0, 16));
  if (sum !== chunk.crc) throw new DPFormatError(`chunk ${index} checksum mismatch (corrupted file)`, base + 16);
  checkSourceOrder(previous, chunk, base);
  if (chunk.firstSrc >= h.sampleCount) {
    throw new DPFormatError(`source index ${chunk.firstSrc} >= sample_count ${h.sampleCount}`, base + 12);
  }
  const out = newRecords(chunk.count);
  out.index = index;
  out.first = first;
  out.material = chunk.material === NO_MATERIAL ? -1 : chunk.material;
  const r = new PayloadReader(new DataView(bytes.buffer, bytes.byteOffset, end), base, DP_CHUNK_HEADER_BYTES, end);
  coding.decode(r, out, h, chunk, (k, at) => {
    const problem = dpValueProblem(out, k, h);
    if (problem) throw new DPFormatError(`chunk ${index}, DP ${k}: ${problem}`, base + at);
  });
  if (r.p !== end) {
    throw new DPFormatError(`chunk payload_bytes ${chunk.payload} disagrees with its contents (${r.p - DP_CHUNK_HEADER_BYTES} bytes used)`, base);
  }
  return out;
}
