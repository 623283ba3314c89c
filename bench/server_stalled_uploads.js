#!/usr/bin/env node
// The server's memory (RSS, from /proc) under stalled uploads: N clients each send all but
// the last kilobyte of a valid 7.7 MB scene, then nothing. Sampled every 5 s for 45 s (past
// the default pace window of 10 s, twice), then after the clients hang up; then a second
// wave the same (memory given back is reused: the peak does not add up); on a local
// store, or with --s3 on an S3 store (moto, which the S3 store holds uploads in memory
// for); for this checkout and, with --baseline, another one (e.g. main), in this one run.
//   node bench/server_stalled_uploads.js [--uploads 200] [--s3] [--baseline /path/to/checkout]
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { encodeDP } from '../tests/dp_encoder.js';
import { startMoto } from '../tests/server_moto.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const { values } = parseArgs({ options: { uploads: { type: 'string', default: '200' }, baseline: { type: 'string' }, s3: { type: 'boolean' } } });
const uploads = Number(values.uploads);
const STALL_S = 45;
const moto = values.s3 ? await startMoto() : null;

function fullScene(count) {
  const dps = { count, position: new Float32Array(3 * count), u: new Float32Array(3 * count), v: new Float32Array(3 * count), n: new Float32Array(3 * count), ku: new Float32Array(count), kv: new Float32Array(count) };
  for (let k = 0; k < count; k++) {
    dps.position.set([Math.cos(k), Math.sin(k), k / count], 3 * k);
    dps.u.set([1, 0, 0], 3 * k);
    dps.v.set([0, 1, 0], 3 * k);
    dps.n.set([0, 0, 1], 3 * k);
    dps.ku[k] = 1;
    dps.kv[k] = 0.5;
  }
  return Buffer.from(encodeDP(dps, { chunkSize: 4096 }));
}

const rssMb = (pid) => Number(/VmRSS:\s+(\d+)/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'))[1]) / 1024;
const sleep = (s) => new Promise((resolve) => setTimeout(resolve, s * 1000));

function serve(checkout, store) {
  const env = { ...process.env, ...moto?.env };
  const child = spawn(process.execPath, [path.join(checkout, 'bin', 'diffpoints.js'), 'serve', '--port', '0', '--store', store, '--max-upload-mb', '8'], { stdio: ['ignore', 'pipe', 'ignore'], env });
  return new Promise((resolve) => {
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = /:(\d+)\/ /.exec(out);
      if (m) resolve({ child, port: Number(m[1]) });
    });
  });
}

// One wave: `uploads` stalled clients, RSS every 5 s, then they hang up.
async function stall(port, pid, scene) {
  const answers = {};
  const requests = Array.from({ length: uploads }, () => {
    const req = http.request({ host: '127.0.0.1', port, method: 'POST', path: '/api/scenes', headers: { 'Content-Length': scene.length }, agent: false });
    req.on('response', (res) => {
      answers[res.statusCode] = (answers[res.statusCode] ?? 0) + 1;
      res.resume();
    });
    req.on('error', () => {});
    req.write(scene.subarray(0, scene.length - 1024));
    return req;
  });
  const samples = [];
  for (let t = 5; t <= STALL_S; t += 5) {
    await sleep(5);
    samples.push(rssMb(pid));
  }
  for (const req of requests) req.destroy();
  await sleep(3);
  return { samples, answers, closed: rssMb(pid) };
}

let buckets = 0;
async function measure(checkout, scene) {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'dp-bench-store-'));
  let store = dir;
  if (moto) {
    store = `s3://dp-bench-${++buckets}/scenes`;
    await moto.createBucket(`dp-bench-${buckets}`);
  }
  const { child, port } = await serve(checkout, store);
  await sleep(1);
  const idle = rssMb(child.pid);
  const waves = [];
  for (let wave = 0; wave < 2; wave++) waves.push(await stall(port, child.pid, scene));
  child.kill('SIGKILL');
  rmSync(dir, { recursive: true, force: true });
  return { idle, waves };
}

const scene = fullScene(120_000);
const fmt = (o) => Object.entries(o).map(([s, n]) => `${n}×${s}`).join(' ') || 'none';
console.log(`${uploads} stalled uploads of a ${(scene.length / 1e6).toFixed(1)} MB scene (all but 1 KiB sent) to a ${moto ? 'S3 (moto)' : 'local'} store, --max-upload-mb 8, defaults otherwise`);
console.log(`| checkout | idle MB | wave | RSS every 5 s for ${STALL_S} s, MB | peak MB | answered by ${STALL_S} s | 3 s after hang-up MB |`);
console.log('|---|---:|---:|---|---:|---|---:|');
for (const checkout of [root, values.baseline].filter(Boolean)) {
  const r = await measure(checkout, scene);
  r.waves.forEach((w, k) => {
    console.log(`| ${checkout} | ${r.idle.toFixed(0)} | ${k + 1} | ${w.samples.map((x) => x.toFixed(0)).join(' ')} | ${Math.max(...w.samples).toFixed(0)} | ${fmt(w.answers)} | ${w.closed.toFixed(0)} |`);
  });
}
moto?.close();
