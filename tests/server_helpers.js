// Shared by the server tests: scene files, a store in a temporary directory, a server on
// an ephemeral 127.0.0.1 port, and a raw HTTP client (http.request sends a path exactly
// as written, which the traversal tests need).
import http from 'node:http';
import { spawn } from 'node:child_process';
import { createHash } from 'node:crypto';
import { readFileSync, rmSync } from 'node:fs';
import path from 'node:path';
import { encodeDP } from './dp_encoder.js';
import { createAppServer } from '../server/app_server.js';
import { LocalSceneStore } from '../server/local_scene_store.js';
import { cli, run, tempDir, models } from './cli_helpers.js';

export const sha256 = (bytes) => createHash('sha256').update(bytes).digest('hex');

/** A small valid raw .dp file, different for every seed. */
export function syntheticScene(seed, count = 300) {
  const dps = {
    count,
    position: new Float32Array(3 * count),
    u: new Float32Array(3 * count),
    v: new Float32Array(3 * count),
    n: new Float32Array(3 * count),
    ku: new Float32Array(count),
    kv: new Float32Array(count),
  };
  for (let k = 0; k < count; k++) {
    dps.position.set([Math.cos(k + seed), Math.sin(k * seed), k / count], 3 * k);
    dps.u.set([1, 0, 0], 3 * k);
    dps.v.set([0, 1, 0], 3 * k);
    dps.n.set([0, 0, 1], 3 * k);
    dps.ku[k] = 1 + seed;
    dps.kv[k] = 0.5;
  }
  return Buffer.from(encodeDP(dps, { chunkSize: 128 }));
}

/** spot.obj built by the CLI: a real packed file of a few chunks. */
export function spotScene() {
  const dir = tempDir();
  try {
    const out = path.join(dir, 'spot.dp');
    const r = run(['build', path.join(models, 'spot.obj'), '-o', out, '--no-simplify']);
    if (r.code !== 0) throw new Error(`diffpoints build failed: ${r.stderr}`);
    return readFileSync(out);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/**
 * A server on its own store; `close()` stops it and removes the store. `memoryBytes` goes
 * to the store (0: every upload streams to a .part file), the rest to createAppServer.
 */
export async function startServer({ memoryBytes, ...options } = {}) {
  const parent = tempDir();
  const dir = path.join(parent, 'store');
  const store = await LocalSceneStore.open(dir, { memoryBytes });
  const server = createAppServer({ store, ...options });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const { port } = server.address();
  const close = async () => {
    server.closeAllConnections();
    await new Promise((resolve) => server.close(resolve));
    store.close();
    rmSync(parent, { recursive: true, force: true });
  };
  return { server, store, dir, port, close };
}

const servers = new Set();
/** Stops every `diffpoints serve` that spawnServe started and that still runs. */
export function killServers() {
  for (const child of servers) child.kill('SIGKILL');
}

/**
 * `diffpoints serve` as a child process on an ephemeral port; resolves { child, port }
 * once it listens, rejects with its stderr if it exits first.
 */
export function spawnServe(args, env = process.env) {
  const child = spawn(process.execPath, [cli, 'serve', '--port', '0', ...args], { stdio: ['ignore', 'pipe', 'pipe'], env });
  servers.add(child);
  let out = '';
  let err = '';
  child.stderr.on('data', (d) => (err += d));
  child.once('exit', () => servers.delete(child));
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`the server did not start: ${out}${err}`)), 20000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = /serving http:\/\/127\.0\.0\.1:(\d+)\//.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve({ child, port: Number(m[1]), stderr: () => err });
      }
    });
    child.once('exit', (code) => {
      clearTimeout(timer);
      reject(Object.assign(new Error(`the server exited (${code}): ${out}${err}`), { code, stderr: err }));
    });
  });
}

/** Kills a child with SIGKILL; resolves once it is gone. */
export const killed = (child) => new Promise((resolve) => {
  if (child.exitCode !== null || child.signalCode !== null) return resolve();
  child.once('exit', resolve);
  child.kill('SIGKILL');
});

/** Polls `predicate` every 20 ms until it holds, or throws after `ms`. */
export async function until(what, predicate, ms = 10000) {
  for (const deadline = Date.now() + ms; Date.now() < deadline;) {
    if (await predicate()) return;
    await new Promise((resolve) => setTimeout(resolve, 20));
  }
  throw new Error(`timed out waiting for ${what}`);
}

/**
 * One request; resolves { status, headers, body (Buffer) }. `body` is a Buffer, or an
 * array of Buffers sent as separate chunks (chunked transfer encoding, no length).
 */
export function request(port, { method = 'GET', path: urlPath = '/', headers = {}, body } = {}) {
  if (Buffer.isBuffer(body)) headers = { 'Content-Length': body.length, ...headers };
  return new Promise((resolve, reject) => {
    let answered = false;
    const req = http.request({ host: '127.0.0.1', port, method, path: urlPath, headers, agent: false }, (res) => {
      answered = true;
      const parts = [];
      res.on('data', (c) => parts.push(c));
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, body: Buffer.concat(parts) }));
      res.on('error', reject);
    });
    // The server may answer (413, 400) and close before it has read the whole body; the
    // answer is what the tests look at, so a write that loses that race is no error.
    req.on('error', (e) => (e.code === 'EPIPE' || e.code === 'ECONNRESET' ? undefined : reject(e)));
    req.on('close', () => answered || reject(new Error(`${method} ${urlPath}: closed without an answer`)));
    if (Array.isArray(body)) for (const part of body) req.write(part);
    else if (body) req.write(body);
    req.end();
  });
}

export const json = (r) => JSON.parse(r.body.toString('utf8'));
