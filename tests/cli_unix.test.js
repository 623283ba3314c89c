// The CLI as a Unix tool: --help and -h for the tool and each command, a reader that stops
// early (`| head`) ends it quietly, no error path prints the core's Emscripten glue, and
// every command that prints results takes --json.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { once } from 'node:events';
import { readFileSync, writeFileSync } from 'node:fs';
import { PNG } from 'pngjs';
import path from 'node:path';
import { run, cli, models, tempDir } from './cli_helpers.js';
import { createCoreInstance, coreModulePath } from '../cli/core_node.js';

const COMMANDS = ['build', 'inspect', 'serve', 'render', 'compare'];
const dir = tempDir();

test('--help and -h print the usage on stdout and exit 0', () => {
  for (const args of [['--help'], ['-h'], ['help']]) {
    const r = run(args);
    assert.equal(r.code, 0, r.stderr);
    assert.equal(r.stderr, '');
    assert.match(r.stdout, /^usage: diffpoints <command>/);
    for (const c of COMMANDS) assert.match(r.stdout, new RegExp(`^  ${c} `, 'm'), c);
  }
  for (const c of COMMANDS) {
    // with other arguments, even bad ones: help wins
    for (const args of [[c, '--help'], [c, '-h'], [c, 'x', '--bogus', '-h'], ['help', c]]) {
      const r = run(args);
      assert.equal(r.code, 0, `${args.join(' ')}: ${r.stderr}`);
      assert.equal(r.stderr, '');
      assert.match(r.stdout, new RegExp(`^usage: diffpoints ${c} `), args.join(' '));
    }
  }
});

test('no command, an unknown one or a bad option is a usage error (exit 2, stderr)', () => {
  for (const args of [[], ['frobnicate'], ['inspect', '--bogus', 'x.dp']]) {
    const r = run(args);
    assert.equal(r.code, 2, args.join(' '));
    assert.equal(r.stdout, '');
    assert.match(r.stderr, /usage|unknown/i);
  }
});

test('the core installs no process handlers of its own', async () => {
  // Emscripten's glue would rethrow every uncaught error from its one minified line, and
  // node would print that line: wasm/CMakeLists.txt links the node flavour without them.
  const before = ['uncaughtException', 'unhandledRejection'].map((e) => process.listenerCount(e));
  await createCoreInstance();
  assert.deepEqual(['uncaughtException', 'unhandledRejection'].map((e) => process.listenerCount(e)), before);
  assert.doesNotMatch(readFileSync(coreModulePath, 'utf8'), /process\["on"\]\("(uncaughtException|unhandledRejection)"/);
});

test('`inspect --points | head` exits quietly', async () => {
  const dp = path.join(dir, 'suzanne.dp');
  assert.equal(run(['build', path.join(models, 'suzanne.obj'), '--no-simplify', '-o', dp]).code, 0);
  const all = run(['inspect', dp, '--points']);
  assert.equal(all.code, 0, all.stderr);
  // more than a pipe's buffer, so the writer is still writing when the reader goes
  assert.ok(all.stdout.length > 1 << 17, String(all.stdout.length));
  const child = spawn(process.execPath, [cli, 'inspect', dp, '--points'], { stdio: ['ignore', 'pipe', 'pipe'] });
  let stderr = '';
  child.stderr.on('data', (d) => { stderr += d; });
  const [first] = await once(child.stdout, 'data');
  assert.match(String(first), /^\{/);
  child.stdout.destroy(); // what head does after its lines
  const [code, signal] = await once(child, 'exit');
  assert.equal(signal, null);
  assert.equal(code, 0);
  assert.equal(stderr, '');
  // and through a shell, as typed
  const sh = spawnSync('bash', ['-c', `set -o pipefail; "${process.execPath}" "${cli}" inspect "${dp}" --points | head -n 3`], { encoding: 'utf8' });
  assert.equal(sh.status, 0, sh.stderr);
  assert.equal(sh.stderr, '');
  assert.equal(sh.stdout.trim().split('\n').length, 3);
});

test('every error is one line naming the command, never a stack or the glue', () => {
  const text = path.join(dir, 'text.dp');
  const cases = [['inspect', text], ['build', text, '-o', path.join(dir, 'o.dp')], ['render', text, '-o', path.join(dir, 'o.png')],
    ['compare', text, text], ['inspect', path.join(dir, 'missing.dp')]];
  spawnSync('bash', ['-c', `printf 'not a model, not a scene\\n' > "${text}"`]);
  for (const args of cases) {
    const r = run(args);
    assert.equal(r.code, 1, args.join(' '));
    const lines = r.stderr.trim().split('\n');
    assert.equal(lines.length, 1, r.stderr.slice(0, 400));
    assert.match(lines[0], new RegExp(`^diffpoints ${args[0]}: `));
    assert.ok(r.stderr.length < 400, r.stderr.slice(0, 400));
  }
});

test('every command says --json in its usage', () => {
  for (const c of COMMANDS) assert.match(run([c, '--help']).stdout, /\[--json\]/, c);
});

test('compare takes --json: one JSON object with the numbers the plain line prints', () => {
  // a 16×8 square of grey on black, and the same with one pixel missing
  const image = (hole) => {
    const png = new PNG({ width: 16, height: 8 });
    for (let p = 0; p < 16 * 8; p++) {
      const x = p % 16, y = Math.floor(p / 16);
      const on = x >= 4 && x < 12 && y >= 2 && y < 6 && !(hole && x === 7 && y === 3);
      png.data.set(on ? [128, 128, 128, 255] : [0, 0, 0, 255], 4 * p);
    }
    return PNG.sync.write(png);
  };
  const a = path.join(dir, 'holed.png'), b = path.join(dir, 'whole.png');
  writeFileSync(a, image(true));
  writeFileSync(b, image(false));
  const plain = run(['compare', a, b]), json = run(['compare', a, b, '--json']);
  assert.equal(json.code, 0, json.stderr);
  const lines = json.stdout.trim().split('\n');
  assert.equal(lines.length, 1);
  const r = JSON.parse(lines[0]);
  assert.equal(r.image, a);
  assert.equal(r.reference, b);
  assert.equal(r.holes, 1);
  assert.equal(r.unionPixels, 32);
  assert.match(plain.stdout, new RegExp(`^PSNR ${r.psnr.toFixed(2)} dB, SSIM ${r.ssim.toFixed(4)}, holes 1 `));
});

test('inspect and serve take --json', async () => {
  const dp = path.join(dir, 'suzanne.dp');
  assert.equal(run(['build', path.join(models, 'suzanne.obj'), '--no-simplify', '-o', dp]).code, 0);
  const plain = run(['inspect', dp]), json = run(['inspect', dp, '--json']);
  assert.equal(json.code, 0, json.stderr);
  assert.equal(json.stdout, plain.stdout);
  assert.equal(JSON.parse(json.stdout).dps, 510);

  const child = spawn(process.execPath, [cli, 'serve', '--port', '0', '--store', path.join(dir, 'store'), '--json'], { stdio: ['ignore', 'pipe', 'pipe'] });
  try {
    const [line] = await once(child.stdout, 'data');
    const info = JSON.parse(String(line));
    assert.equal(info.host, '127.0.0.1');
    assert.ok(info.port > 0);
    assert.equal(info.url, `http://127.0.0.1:${info.port}/`);
    assert.equal(info.store, path.join(dir, 'store'));
    const res = await fetch(info.url);
    assert.equal(res.status, 200);
  } finally {
    child.kill('SIGTERM');
    await once(child, 'exit');
  }
});
