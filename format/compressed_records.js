// Compressed chunks (encoding 2, docs/FORMAT.md "Compressed chunk"): the payload is one
// entropy-coded stream (compressed_chunk.js) that yields the sources, positions, frames,
// curvatures and the packed size codes; sizes and colours then as for packed records.
import { compressedMaxPayload, compressedMinPayload, decodeCompressedChunk } from './compressed_chunk.js';
import { sizeAndColour } from './packed_records.js';

export const compressedCoding = {
  name: 'compressed',
  usesMaterials: true,
  minRecordBytes: () => 1 / 8, // a bit a DP at least (compressedMinPayload)
  payloadBounds: (count) => [compressedMinPayload(count), compressedMaxPayload(count)],
  decode(r, out, h, chunk, checked) {
    const count = out.count, start = r.p;
    const bytes = new Uint8Array(r.view.buffer, r.view.byteOffset + start, r.end - start);
    const w = new Uint8Array(count), hb = new Uint8Array(count);
    decodeCompressedChunk(bytes, 0, bytes.length, count, chunk.firstSrc, h, out, w, hb, (at, message) => {
      throw r.error(`chunk ${out.index}: ${message}`, start + at);
    });
    const mat = h.materials[chunk.material];
    for (let k = 0; k < count; k++) {
      sizeAndColour(out, k, w[k], hb[k], h, mat);
      checked(k, start);
    }
    r.p = r.end;
  },
};
