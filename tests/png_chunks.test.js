// format/png_chunks.js: tEXt chunks added after IHDR keep the file a valid PNG (pngjs
// decodes the same pixels) and read back as written, non-ASCII text as \u escapes; the
// chunk reader names what is wrong with a damaged file.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { PNG } from 'pngjs';
import { addTextChunks, readChunks, readTextChunks } from '../format/png_chunks.js';

const img = new PNG({ width: 7, height: 5 });
for (let i = 0; i < img.data.length; i++) img.data[i] = (i * 37) & 255;
const png = PNG.sync.write(img);

test('text chunks: written after IHDR, read back, the image unchanged', () => {
  const out = addTextChunks(png, { Software: 'diffpoints', 'diffpoints:scene': JSON.stringify({ name: 'thé ☕.dp', dps: 3 }) });
  const chunks = readChunks(out);
  assert.deepEqual(chunks.map((c) => c.type).slice(0, 3), ['IHDR', 'tEXt', 'tEXt']);
  const text = readTextChunks(out);
  assert.equal(text.Software, 'diffpoints');
  assert.deepEqual(JSON.parse(text['diffpoints:scene']), { name: 'thé ☕.dp', dps: 3 });
  assert.ok(/^[\x20-\x7e]*$/.test(text['diffpoints:scene']), 'written as ASCII');
  assert.ok(PNG.sync.read(Buffer.from(out)).data.equals(img.data));
  assert.throws(() => addTextChunks(png, { 'bad\u0000key': 'x' }), /not a PNG text keyword/);
});

test('damaged files are named for what is wrong', () => {
  const cases = [
    [Buffer.from('not a png'), /no PNG signature/],
    [png.subarray(0, 14), /truncated: a chunk header at byte 8/],
    [png.subarray(0, 20), /truncated: chunk IHDR at byte 8 says 13 bytes, 0 are there/],
    [png.subarray(0, png.length - 12), /truncated: it has no IEND chunk/],
    [Buffer.concat([png, Buffer.from([0])]), /1 bytes follow the IEND chunk/],
    [Buffer.from(png).fill(0xff, 29, 33), /chunk IHDR at byte 8 fails its CRC/],
  ];
  for (const [bytes, message] of cases) assert.throws(() => readChunks(bytes), message);
});
