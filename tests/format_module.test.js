// format/: the one JS reader of the .dp file (and of PNG chunks), shared by the page, the
// server, the CLI and the tests. It must load anywhere: no DOM, no node built-ins, nothing
// from outside the folder; and the server reads files through it, never through web/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { root } from './cli_helpers.js';

const importsOf = (file) => [...readFileSync(file, 'utf8').matchAll(/(?:^|\n)\s*(?:import|export)\b[^'"]*?from\s*'([^']+)'|import\(\s*'([^']+)'\s*\)/g)]
  .map((m) => m[1] ?? m[2]);
const jsFiles = (dir) => readdirSync(path.join(root, dir)).filter((f) => f.endsWith('.js')).map((f) => path.join(root, dir, f));

test('format/ imports only its own modules and touches no DOM', () => {
  const files = jsFiles('format');
  assert.ok(files.length > 5);
  for (const file of files) {
    for (const spec of importsOf(file)) assert.match(spec, /^\.\/[\w]+\.js$/, `${path.relative(root, file)} imports ${spec}`);
    assert.doesNotMatch(readFileSync(file, 'utf8'), /\b(document|window|self|globalThis)\./, path.relative(root, file));
  }
});

test('the server imports nothing from web/: it reads .dp and PNG files through format/', () => {
  for (const file of jsFiles('server')) {
    for (const spec of importsOf(file)) assert.doesNotMatch(spec, /^\.\.\/web\//, `${path.relative(root, file)} imports ${spec}`);
  }
  const upload = importsOf(path.join(root, 'server', 'scene_upload.js'));
  assert.ok(upload.includes('../format/dp_file_decoder.js'), 'the upload is validated by format/dp_file_decoder.js');
});

test('the test-only encoder is not shipped with the page', () => {
  assert.ok(!readdirSync(path.join(root, 'web', 'render')).includes('dp_encoder.js'));
  for (const file of [...jsFiles('web'), ...jsFiles('web/app'), ...jsFiles('web/render'), ...jsFiles('format')]) {
    for (const spec of importsOf(file)) assert.doesNotMatch(spec, /dp_encoder/, path.relative(root, file));
  }
});
