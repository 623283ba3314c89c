// The header reader of each .dp version (docs/FORMAT.md). A reader is
//   { headerBytes(view, base)  the header's length from its first 64 bytes, checked,
//     parse(view, base)        the header from all of its bytes, once their CRC-32 checked }
// Another version is one module and one entry here.
import { DP_MAGIC } from './dp_constants.js';
import { DPFormatError } from './dp_format_error.js';
import { headerV1 } from './dp_header.js';
import { headerV2 } from './dp_header_v2.js';

export const DP_VERSIONS = {
  1: headerV1,
  2: headerV2,
};

/** The header reader for the file whose first 64 bytes are `view` (magic and version checked). */
export function headerReaderOf(view, base) {
  const magic = String.fromCharCode(view.getUint8(0), view.getUint8(1), view.getUint8(2), view.getUint8(3));
  if (magic !== DP_MAGIC) throw new DPFormatError(`not a .dp file (bad magic '${magic.replace(/[^\x20-\x7e]/g, '?')}')`, base);
  const version = view.getUint16(4, true);
  const reader = DP_VERSIONS[version];
  if (!reader) throw new DPFormatError(`unknown .dp version ${version}`, base + 4);
  return reader;
}
