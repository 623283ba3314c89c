// How a chunk's payload (the bytes after its 20-byte header) is coded, by the header's
// encoding byte. A coding is
//   { name,
//     usesMaterials                      chunks name a material of the table (else none),
//     minRecordBytes(h)                  least bytes a DP takes (bounds counts by file size),
//     payloadBounds(count, firstSrc, h)  [least, most] payload bytes of a chunk of count DPs,
//     decode(r, out, h, chunk, checked)  reads the payload (r: a PayloadReader) into out
//                                        (dp_records.js), calling checked(k, offset) once
//                                        DP k is whole }
// chunk = { payload, count, material, firstSrc } from the chunk's header. Another coding
// is one module and one entry here; the header refuses encodings that have none.
import { ENCODING_COMPRESSED, ENCODING_PACKED, ENCODING_RAW } from './dp_constants.js';
import { compressedCoding } from './compressed_records.js';
import { packedCoding } from './packed_records.js';
import { rawCoding } from './raw_records.js';

export const CHUNK_CODINGS = {
  [ENCODING_RAW]: rawCoding,
  [ENCODING_PACKED]: packedCoding,
  [ENCODING_COMPRESSED]: compressedCoding,
};
