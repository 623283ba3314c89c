#!/usr/bin/env node
// Seeded mutation fuzzer for the app's glTF path (web/app/gltf_to_mesh.js: three's
// GLTFLoader and flattening into the triangle arrays the core takes). Each converted mesh
// is written to stdout framed as u32 length + bytes (u32 n, n float32 positions, the u32
// indices), for `reader_fuzz arrays --stdin` (the core's read_mesh_arrays, welding and
// repair under ASan + UBSan); the counts go to stderr:
//   node bench/fuzz_gltf.js <iterations> <seed.gltf|seed.glb>... | build/native-asan/reader_fuzz arrays --stdin
// (FUZZ_FROM=i in the environment starts at input i.)
// Mutations: the byte edits of wasm/tools/reader_fuzz.cpp, and edits of the JSON (a number
// replaced by an extreme one, a key dropped, an array emptied), the GLB rebuilt around it.
// A crash is an error other than loadGLTF's own refusal, or a rejection it never settles;
// a hang, an input over 5 s.
import { readFileSync, writeSync } from 'node:fs';

// node lacks the browser's ProgressEvent, which three's FileLoader raises.
globalThis.ProgressEvent ??= class extends Event {
  constructor(type, init = {}) { super(type); Object.assign(this, init); }
};
// A page resolves a relative uri against its own address; node's Request throws on it, and
// three's FileLoader then leaves the URL pending for every later load of it. Resolve as a
// page on a loopback port nothing listens on would (the fetch is refused at once).
const NodeRequest = globalThis.Request;
globalThis.Request = class extends NodeRequest {
  constructor(input, init) { super(typeof input === 'string' ? new URL(input, 'http://127.0.0.1:9/') : input, init); }
};
const { loadGLTF } = await import('../web/app/gltf_to_mesh.js');

const HANG_MS = 5000;
console.warn = () => {}; // three's loader warns about every odd accessor
// A rejection nobody awaits (a loader callback that threw) is a crash of its input.
let current = -1, crashes = 0;
process.on('unhandledRejection', (e) => {
  crashes++;
  console.error(`crash at input ${current} (unhandled rejection): ${e?.stack ?? e}`);
});
const [iterations, ...files] = process.argv.slice(2);
if (!iterations || !files.length) {
  console.error('usage: node bench/fuzz_gltf.js <iterations> <seed.gltf|seed.glb>...');
  process.exit(2);
}
const seeds = files.map((f) => new Uint8Array(readFileSync(f)));

// SplitMix64 seeded with the input's number, as reader_fuzz: input i is reproducible.
function rngFor(i) {
  let s = BigInt(i) * 2654435761n + 13n;
  return (n) => {
    s = (s + 0x9e3779b97f4a7c15n) & 0xffffffffffffffffn;
    let z = s;
    z = ((z ^ (z >> 30n)) * 0xbf58476d1ce4e5b9n) & 0xffffffffffffffffn;
    z = ((z ^ (z >> 27n)) * 0x94d049bb133111ebn) & 0xffffffffffffffffn;
    return n ? Number((z ^ (z >> 31n)) % BigInt(n)) : 0;
  };
}

const EXTREMES = [0, -1, 1, 3, 255, 4294967295, 2 ** 31, 1e9, 1e308, -1e308, 5e-324, NaN, 1.5, 5120, 5125, 5126];

// Every [container, key] of the JSON's numbers and members, to pick one to edit.
function slots(value, out = []) {
  if (value && typeof value === 'object') {
    for (const k of Object.keys(value)) {
      out.push([value, k]);
      slots(value[k], out);
    }
  }
  return out;
}

function editJson(json, rnd) {
  const all = slots(json);
  if (!all.length) return;
  const [obj, key] = all[rnd(all.length)];
  switch (rnd(4)) {
    case 0: if (Array.isArray(obj)) obj.splice(Number(key), 1); else delete obj[key]; break;
    case 1: if (Array.isArray(obj[key])) obj[key] = []; else obj[key] = EXTREMES[rnd(EXTREMES.length)]; break;
    default: obj[key] = EXTREMES[rnd(EXTREMES.length)];
  }
}

function editBytes(b, rnd) {
  const s = Array.from(b);
  const at = rnd(s.length);
  switch (rnd(5)) {
    case 0: s[at] ^= 1 << rnd(8); break;
    case 1: s[at] = rnd(256); break;
    case 2: s.length = at; break;
    case 3: s.splice(at, 1 + rnd(16)); break;
    default: {
      const v = rnd(2) ? 0xffffffff : rnd(70000);
      for (let k = 0; k < 4 && at + k < s.length; k++) s[at + k] = (v >>> (8 * k)) & 0xff;
    }
  }
  return Uint8Array.from(s);
}

const text = new TextDecoder(), utf8 = new TextEncoder();
const isGlb = (b) => b.length >= 12 && new DataView(b.buffer, b.byteOffset).getUint32(0, true) === 0x46546c67;

// A GLB's JSON chunk and the rest, or null where its layout is not the usual one.
function splitGlb(b) {
  const dv = new DataView(b.buffer, b.byteOffset, b.length);
  const n = dv.getUint32(12, true);
  return { json: JSON.parse(text.decode(b.subarray(20, 20 + n))), rest: b.subarray(20 + n) };
}

function joinGlb(json, rest) {
  const j = utf8.encode(JSON.stringify(json));
  const pad = (4 - (j.length % 4)) % 4;
  const out = new Uint8Array(20 + j.length + pad + rest.length);
  const dv = new DataView(out.buffer);
  dv.setUint32(0, 0x46546c67, true); dv.setUint32(4, 2, true); dv.setUint32(8, out.length, true);
  dv.setUint32(12, j.length + pad, true); dv.setUint32(16, 0x4e4f534a, true);
  out.set(j, 20);
  out.fill(0x20, 20 + j.length, 20 + j.length + pad);
  out.set(rest, 20 + j.length + pad);
  return out;
}

function mutate(i) {
  const rnd = rngFor(i);
  const seed = seeds[i % seeds.length];
  let b = seed;
  for (let e = 1 + rnd(3); e > 0 && b.length; e--) {
    if (rnd(3) === 0) { b = editBytes(b, rnd); continue; }
    try {
      if (isGlb(b)) {
        const { json, rest } = splitGlb(b);
        editJson(json, rnd);
        b = joinGlb(json, rnd(4) ? rest : editBytes(rest, rnd));
      } else {
        const json = JSON.parse(text.decode(b));
        editJson(json, rnd);
        b = utf8.encode(JSON.stringify(json));
      }
    } catch {
      b = editBytes(b, rnd); // no longer JSON: bytes only
    }
  }
  return b;
}

// The mesh as the core's arrays reader takes it in reader_fuzz: u32 n, positions, indices.
function arraysBytes({ position, index }) {
  const out = new Uint8Array(4 + position.byteLength + index.byteLength);
  new DataView(out.buffer).setUint32(0, position.length, true);
  out.set(new Uint8Array(position.buffer, position.byteOffset, position.byteLength), 4);
  out.set(new Uint8Array(index.buffer, index.byteOffset, index.byteLength), 4 + position.byteLength);
  return out;
}

function frame(bytes) {
  const head = new Uint8Array(4);
  new DataView(head.buffer).setUint32(0, bytes.length, true);
  writeSync(1, head);
  for (let at = 0; at < bytes.length;) at += writeSync(1, bytes, at);
}

let refused = 0, converted = 0, hangs = 0, slowest = 0, peakRss = 0;
const started = performance.now();
const from = Number(process.env.FUZZ_FROM ?? 0); // FUZZ_FROM=i: start at input i (to rerun a report)
for (let i = from; i < from + Number(iterations); i++) {
  current = i;
  const input = mutate(i);
  const t0 = performance.now();
  let timer;
  const timeout = new Promise((resolve) => { timer = setTimeout(() => resolve('hang'), HANG_MS); });
  let outcome;
  try {
    outcome = await Promise.race([loadGLTF(input, `fuzz-${i}.gltf`), timeout]);
  } catch (e) {
    outcome = e;
  }
  clearTimeout(timer);
  const ms = performance.now() - t0;
  slowest = Math.max(slowest, ms);
  if (outcome === 'hang') {
    hangs++;
    console.error(`hang at input ${i}`);
  } else if (outcome instanceof Error) {
    if (/not a readable glTF file/.test(outcome.message)) refused++;
    else { crashes++; console.error(`crash at input ${i}: ${outcome.stack}`); }
  } else {
    try {
      frame(arraysBytes(outcome));
      converted++;
    } catch (e) {
      crashes++;
      console.error(`crash at input ${i}: ${e.stack}`);
    }
  }
  if (i % 256 === 0) peakRss = Math.max(peakRss, process.memoryUsage().rss);
}
peakRss = Math.max(peakRss, process.memoryUsage().rss);
console.error(`gltf (JS): ${iterations} inputs, refused ${refused}, converted ${converted}, crashes ${crashes}, hangs ${hangs}, ` +
  `slowest ${slowest.toFixed(0)} ms, max RSS ${(peakRss / 2 ** 20).toFixed(0)} MiB, ${((performance.now() - started) / 1000).toFixed(0)} s`);
process.exitCode = crashes || hangs ? 1 : 0;
