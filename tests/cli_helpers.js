// Runs the CLI as a user would and gives back exit code, stdout and stderr.
import { spawnSync } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const models = path.join(root, 'tests', 'fixtures', 'models');
export const cli = path.join(root, 'bin', 'diffpoints.js');

export function run(args, options = {}) {
  const r = spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8', timeout: 120000, maxBuffer: 1 << 30, ...options });
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

export function tempDir() {
  return mkdtempSync(path.join(os.tmpdir(), 'diffpoints-test-'));
}

export function lastJsonLine(stdout) {
  const lines = stdout.trim().split('\n');
  return JSON.parse(lines[lines.length - 1]);
}
