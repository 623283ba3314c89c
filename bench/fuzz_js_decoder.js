#!/usr/bin/env node
// Seeded mutation fuzzer for the JS .dp decoder (format/dp_file_decoder.js: version 1's
// chunk stream and version 2's node table and nodes), the same mutations as
// wasm/tools/dp_fuzz.cpp: crashes (any error other than DPFormatError), hangs (a decode over
// 1 s) and wrong accepts (a file that differs from its seed but decodes whole; a version-2
// file that stops at a bad node is refused there, as a partial download opens).
// With --reseal every checksum is rewritten after mutating (wasm/tests/dp_mutations.h), so
// the damage reaches the record decoders; a file that then decodes counts as decoded.
//   node bench/fuzz_js_decoder.js [--reseal] <iterations> <seed.dp>...
import { readFileSync } from 'node:fs';
import { crc32 } from '../format/crc32.js';
import { DPFileDecoder } from '../format/dp_file_decoder.js';
import { DPFormatError } from '../format/dp_format_error.js';

const args = process.argv.slice(2);
const reseal = args[0] === '--reseal';
const [iterations, ...files] = reseal ? args.slice(1) : args;
if (!iterations || !files.length) {
  console.error('usage: node bench/fuzz_js_decoder.js [--reseal] <iterations> <seed.dp>...');
  process.exit(2);
}
// The whole file, either version; a version-2 file must also have every node (endWhole).
function decodeWhole(bytes) {
  const dec = new DPFileDecoder({ totalBytes: bytes.length });
  dec.feed(bytes);
  dec.endWhole();
}

const seeds = files.map((f) => new Uint8Array(readFileSync(f)));
for (const s of seeds) decodeWhole(s);

// xorshift64*: reproducible runs.
let state = 20031n;
function random() {
  state ^= state >> 12n; state ^= (state << 25n) & 0xffffffffffffffffn; state ^= state >> 27n;
  return Number(((state * 2685821657736338717n) & 0xffffffffffffffffn) >> 32n);
}

function mutate(seed) {
  let s = Array.from(seed);
  for (let e = 1 + (random() % 4); e > 0 && s.length; e--) {
    const at = random() % s.length;
    switch (random() % 6) {
      case 0: s[at] ^= 1 << (random() % 8); break;
      case 1: s[at] = random() & 0xff; break;
      case 2: s.length = at; break;
      case 3: s.splice(at, 0, ...Array.from({ length: 1 + (random() % 8) }, () => random() & 0xff)); break;
      case 4: s.splice(at, 1 + (random() % 16)); break;
      default: {
        const v = random() % 2 ? 0xffffffff : random() % 70000;
        for (let k = 0; k < 4 && at + k < s.length; k++) s[at + k] = (v >>> (8 * k)) & 0xff;
      }
    }
  }
  return Uint8Array.from(s);
}

// The header's checksum and each chunk's, as far as the sizes still lead from chunk to chunk.
function resealChecksums(s) {
  if (s.length < 64) return;
  const view = new DataView(s.buffer, s.byteOffset, s.length);
  const header = view.getUint32(60, true);
  if (header < 8 || header > s.length) return;
  view.setUint32(header - 4, crc32(s, 0, header - 4), true);
  for (let at = header; at + 20 <= s.length;) {
    const payload = view.getUint32(at, true);
    if (at + 20 + payload > s.length) return;
    view.setUint32(at + 16, crc32(s, at + 20, at + 20 + payload, crc32(s, at, at + 16)), true);
    at += 20 + payload;
  }
}

const same = (a, b) => a.length === b.length && a.every((x, i) => x === b[i]);
let crashes = 0, hangs = 0, wrongAccepts = 0, decoded = 0, refused = 0, unchanged = 0, slowest = 0;
for (let i = 0; i < Number(iterations); i++) {
  const seed = seeds[i % seeds.length];
  const file = mutate(seed);
  if (reseal) resealChecksums(file);
  if (same(file, seed)) { unchanged++; continue; }
  const t0 = performance.now();
  try {
    decodeWhole(file);
    if (reseal) decoded++;
    else wrongAccepts++;
  } catch (e) {
    if (e instanceof DPFormatError) refused++;
    else { crashes++; console.error(`iteration ${i}: ${e.stack}`); }
  }
  const ms = performance.now() - t0;
  slowest = Math.max(slowest, ms);
  if (ms > 1000) hangs++;
}
console.log(`JS decoder${reseal ? ' (checksums resealed)' : ''}: ${Number(iterations) - unchanged} mutated files (${unchanged} mutations left a seed unchanged): refused ${refused}, decoded ${decoded}, crashes ${crashes}, hangs ${hangs}, wrong accepts ${wrongAccepts}, slowest ${slowest.toFixed(1)} ms`);
process.exitCode = crashes || hangs || wrongAccepts ? 1 : 0;
