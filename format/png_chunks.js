// PNG files as chunks (PNG spec, 3rd edition, §5): read and check the chunk structure,
// and add or read tEXt chunks — how a snapshot carries the scene, the view and the build
// parameters, and how the server checks a thumbnail is a PNG before storing it. No
// decompression here (server/scene_thumbnail.js inflates the image data). Browser and node.
import { crc32 } from './crc32.js';

export const PNG_SIGNATURE = [137, 80, 78, 71, 13, 10, 26, 10];

export class PNGFormatError extends Error {
  constructor(message) {
    super(message);
    this.name = 'PNGFormatError';
  }
}

const typeOf = (b, at) => String.fromCharCode(b[at], b[at + 1], b[at + 2], b[at + 3]);
const u32 = (b, at) => ((b[at] << 24) | (b[at + 1] << 16) | (b[at + 2] << 8) | b[at + 3]) >>> 0;

/**
 * The chunks of a PNG file, [{ type, start, data }] (start: the chunk's offset in the
 * file), checked: the signature, every length inside the file, every CRC, IHDR first and
 * 13 bytes long, IEND last and empty with nothing after it. Throws PNGFormatError saying
 * what is wrong.
 */
export function readChunks(bytes) {
  const b = bytes;
  if (b.length < 8 || PNG_SIGNATURE.some((x, i) => b[i] !== x)) throw new PNGFormatError('not a PNG file (no PNG signature)');
  const chunks = [];
  let at = 8;
  while (at < b.length) {
    if (at + 12 > b.length) throw new PNGFormatError(`the PNG is truncated: a chunk header at byte ${at} is cut off`);
    const length = u32(b, at), type = typeOf(b, at + 4);
    if (!/^[A-Za-z]{4}$/.test(type)) throw new PNGFormatError(`not a PNG chunk type at byte ${at + 4}`);
    if (length > 0x7fffffff || at + 12 + length > b.length) {
      throw new PNGFormatError(`the PNG is truncated: chunk ${type} at byte ${at} says ${length} bytes, ${Math.max(0, b.length - at - 12)} are there`);
    }
    if (crc32(b, at + 4, at + 8 + length) !== u32(b, at + 8 + length)) throw new PNGFormatError(`chunk ${type} at byte ${at} fails its CRC (corrupted file)`);
    chunks.push({ type, start: at, data: b.subarray(at + 8, at + 8 + length) });
    at += 12 + length;
    if (type === 'IEND') break;
  }
  if (!chunks.length || chunks[0].type !== 'IHDR' || chunks[0].data.length !== 13) throw new PNGFormatError('the PNG does not start with a 13-byte IHDR chunk');
  const last = chunks[chunks.length - 1];
  if (last.type !== 'IEND') throw new PNGFormatError('the PNG is truncated: it has no IEND chunk');
  if (last.data.length !== 0) throw new PNGFormatError('the IEND chunk is not empty');
  if (at !== b.length) throw new PNGFormatError(`${b.length - at} bytes follow the IEND chunk`);
  return chunks;
}

/** The IHDR fields of a checked chunk list. */
export function imageHeader(chunks) {
  const d = chunks[0].data;
  return { width: u32(d, 0), height: u32(d, 4), bitDepth: d[8], colorType: d[9], compression: d[10], filter: d[11], interlace: d[12] };
}

function chunk(type, data) {
  const out = new Uint8Array(12 + data.length);
  const v = new DataView(out.buffer);
  v.setUint32(0, data.length);
  for (let i = 0; i < 4; i++) out[4 + i] = type.charCodeAt(i);
  out.set(data, 8);
  v.setUint32(8 + data.length, crc32(out, 4, 8 + data.length));
  return out;
}

// tEXt holds Latin-1; JSON text stays ASCII with \u escapes, so nothing is lost.
const latin1 = (s) => Uint8Array.from(s.replace(/[^\x20-\x7e\n]/g, (c) => `\\u${c.charCodeAt(0).toString(16).padStart(4, '0')}`), (c) => c.charCodeAt(0));

/**
 * The PNG with tEXt chunks added after IHDR, one for each [keyword, text] of `entries`
 * (keywords: 1–79 Latin-1 letters, digits, spaces and ':'; text: any string, written as
 * ASCII with \uXXXX escapes for the rest).
 */
export function addTextChunks(png, entries) {
  const chunks = readChunks(png);
  const ihdrEnd = chunks[0].start + 12 + 13;
  const extra = Object.entries(entries).map(([key, text]) => {
    if (!/^[A-Za-z0-9 :._-]{1,79}$/.test(key)) throw new Error(`not a PNG text keyword: '${key}'`);
    const k = latin1(key), t = latin1(String(text));
    const data = new Uint8Array(k.length + 1 + t.length);
    data.set(k, 0);
    data.set(t, k.length + 1);
    return chunk('tEXt', data);
  });
  const size = png.length + extra.reduce((s, c) => s + c.length, 0);
  const out = new Uint8Array(size);
  out.set(png.subarray(0, ihdrEnd), 0);
  let at = ihdrEnd;
  for (const c of extra) {
    out.set(c, at);
    at += c.length;
  }
  out.set(png.subarray(ihdrEnd), at);
  return out;
}

/** The tEXt chunks of a PNG as { keyword: text }. */
export function readTextChunks(png) {
  const out = {};
  for (const c of readChunks(png)) {
    if (c.type !== 'tEXt') continue;
    const zero = c.data.indexOf(0);
    if (zero < 1) continue;
    const str = (a) => String.fromCharCode(...a);
    out[str(c.data.subarray(0, zero))] = str(c.data.subarray(zero + 1));
  }
  return out;
}
