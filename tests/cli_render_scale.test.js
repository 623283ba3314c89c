// `diffpoints render --scale N`: N times the pixels of --size with the same framing — the
// very image --size (N·W)x(N·H) draws — and tEXt chunks saying what was rendered; a scale
// that is not a whole number >= 1, or one past 8192 px a side, is a usage error.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import { readTextChunks } from '../format/png_chunks.js';
import { run, root, tempDir } from './cli_helpers.js';

const scene = path.join(root, 'public', 'scenes', 'teapot.dp');

test('--scale 4 of 160x120 is the 640x480 render, with its text chunks', () => {
  const dir = tempDir();
  const scaled = path.join(dir, 'scaled.png'), direct = path.join(dir, 'direct.png');
  let r = run(['render', scene, '-o', scaled, '--size', '160x120', '--scale', '4', '--up', 'z', '--frames', '0', '--json']);
  assert.equal(r.code, 0, r.stderr);
  const report = JSON.parse(r.stdout.trim().split('\n').pop());
  assert.deepEqual([report.width, report.height, report.scale], [640, 480, 4]);
  r = run(['render', scene, '-o', direct, '--size', '640x480', '--up', 'z', '--frames', '0']);
  assert.equal(r.code, 0, r.stderr);
  const a = PNG.sync.read(readFileSync(scaled)), b = PNG.sync.read(readFileSync(direct));
  assert.deepEqual([a.width, a.height], [640, 480]);
  assert.ok(a.data.equals(b.data), 'the same pixels');
  const text = readTextChunks(readFileSync(scaled));
  assert.deepEqual(JSON.parse(text['diffpoints:render']), { input: 'teapot.dp', mode: 'dp', size: '160x120', scale: 4, view: null, up: 'z', primitives: report.primitives });
});

test('--scale must be a whole number >= 1 and keep the image within 8192 px', () => {
  for (const [scale, message] of [['0', /--scale must be a whole number >= 1/], ['1.5', /--scale needs an integer/], ['11', /over 8192 px a side/]]) {
    const r = run(['render', scene, '-o', path.join(tempDir(), 'x.png'), '--size', '800x600', '--scale', scale]);
    assert.equal(r.code, 2, `--scale ${scale}: exit ${r.code} ${r.stderr}`);
    assert.match(r.stderr, message);
  }
});
