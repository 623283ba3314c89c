// The version-1 chunk payload (docs/FORMAT.md "Chunk"): the source indices, then `count`
// fixed-layout records. Raw and packed differ only in their records.
import { readSources, sourceBytesBounds } from './dp_sources.js';

/**
 * A chunk coding (chunk_codings.js) from one encoding's records:
 *   usesMaterials: whether chunks name a material of the header's table (else the records
 *     carry their colours)
 *   recordBytes(h) → [least, most] bytes of one record under header h
 *   readRecord(r, out, k, h, material) reads record k at r.p into out and moves r.p past it
 */
export function recordCoding({ name, usesMaterials, recordBytes, readRecord }) {
  return {
    name,
    usesMaterials,
    minRecordBytes: (h) => recordBytes(h)[0],
    payloadBounds(count, firstSrc, h) {
      const [least, most] = sourceBytesBounds(count, firstSrc, h.sampleCount);
      const [minRec, maxRec] = recordBytes(h);
      return [least + count * minRec, most + count * maxRec];
    },
    decode(r, out, h, chunk, checked) {
      readSources(r, out.src, chunk.firstSrc, h.sampleCount);
      for (let k = 0; k < out.count; k++) {
        const start = r.p;
        readRecord(r, out, k, h, chunk.material);
        checked(k, start);
      }
    },
  };
}
