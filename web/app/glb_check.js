// The container of a binary glTF (glTF 2.0 §4.4: a 12-byte header — magic "glTF",
// version 2, total length — then a JSON chunk and an optional BIN chunk), checked before
// three.js's loader sees it, so that a cut-off or damaged file is named for what is
// wrong with it rather than by whatever the loader trips over.
const MAGIC = 0x46546c67; // "glTF"
const JSON_CHUNK = 0x4e4f534a;
const BIN_CHUNK = 0x004e4942;
const fmt = (n) => Number(n).toLocaleString('en-US');

/** True when the bytes start as a GLB does. */
export function isGLB(bytes) {
  bytes = new Uint8Array(bytes.buffer ?? bytes, bytes.byteOffset ?? 0, bytes.byteLength);
  return bytes.length >= 4 && new DataView(bytes.buffer, bytes.byteOffset, 4).getUint32(0, true) === MAGIC;
}

/** Throws an Error saying what is wrong with a GLB's container; returns { json, bin } (the
 *  binary chunk's bytes, or null). */
export function checkGLB(bytes) {
  bytes = new Uint8Array(bytes.buffer ?? bytes, bytes.byteOffset ?? 0, bytes.byteLength);
  const v = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes.length < 12) throw new Error(`the GLB is truncated: ${fmt(bytes.length)} bytes, shorter than its 12-byte header`);
  if (v.getUint32(0, true) !== MAGIC) throw new Error('not a GLB file (no "glTF" magic)');
  const version = v.getUint32(4, true);
  if (version !== 2) throw new Error(`GLB version ${version}: only glTF 2.0 files open`);
  const length = v.getUint32(8, true);
  if (length > bytes.length) throw new Error(`the GLB is truncated: its header says ${fmt(length)} bytes, the file has ${fmt(bytes.length)}`);
  let at = 12, json = null, bin = null;
  while (at < length) {
    if (at + 8 > length) throw new Error(`the GLB is damaged: a chunk header at byte ${fmt(at)} runs past its ${fmt(length)} bytes`);
    const size = v.getUint32(at, true), type = v.getUint32(at + 4, true);
    if (at + 8 + size > length) throw new Error(`the GLB is truncated: a chunk at byte ${fmt(at)} says ${fmt(size)} bytes, ${fmt(length - at - 8)} are there`);
    const data = bytes.subarray(at + 8, at + 8 + size);
    if (json === null && type !== JSON_CHUNK) throw new Error('the GLB is damaged: its first chunk is not JSON');
    if (json === null) {
      try {
        json = JSON.parse(new TextDecoder().decode(data));
      } catch (e) {
        throw new Error(`the GLB's JSON chunk is not valid JSON (${e.message})`);
      }
    } else if (type === BIN_CHUNK && bin === null) bin = data;
    at += 8 + size;
  }
  if (json === null) throw new Error('the GLB has no JSON chunk');
  const need = json.buffers?.[0] && json.buffers[0].uri === undefined ? json.buffers[0].byteLength : 0;
  if (need > (bin ? bin.length : 0)) {
    throw new Error(`the GLB is truncated: its binary chunk holds ${fmt(bin ? bin.length : 0)} bytes, its buffer needs ${fmt(need)}`);
  }
  return { json, bin };
}
