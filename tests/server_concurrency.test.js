// 50 uploads at once on a local store, half of them the same file and half all
// different (server_checks.js): each distinct file is stored once, exactly one of the
// identical uploads creates it, and nothing is left in .incoming.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync } from 'node:fs';
import { startServer } from './server_helpers.js';
import { assertConcurrentUploads } from './server_checks.js';

let srv;
before(async () => { srv = await startServer(); });
after(() => srv?.close());

test('50 concurrent uploads: stored once each, all intact', async () => {
  const ids = await assertConcurrentUploads([srv.port]);
  assert.deepEqual(readdirSync(srv.dir).filter((n) => n.endsWith('.dp')).sort(), ids.map((id) => `${id}.dp`).sort());
  assert.deepEqual(readdirSync(`${srv.dir}/.incoming`), []);
});
