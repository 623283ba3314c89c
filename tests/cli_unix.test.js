// The CLI as a Unix tool: --help and -h for the tool and each command, and every command
// that prints results takes --json.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { once } from 'node:events';
import path from 'node:path';
import { run, cli, models, tempDir } from './cli_helpers.js';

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
