// web/lod/view_cut.js, the cut a view draws from a hierarchy, on a hierarchy built by the core:
// with no budget and no pixel threshold it is the file's cut (format/dp_cut.js), a budget is
// never exceeded past the coarsest level, and refinement goes to what is large on screen.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { makeModel } from '../bench/make_scale_models.js';
import { decodeHierarchy } from '../format/dp_hierarchy_decoder.js';
import { drawnCut, nodeChildren } from '../format/dp_cut.js';
import { viewCut } from '../web/lod/view_cut.js';
import { run, tempDir } from './cli_helpers.js';

const dir = tempDir();
writeFileSync(path.join(dir, 'torus.ply'), makeModel('torus', 20000, 3));
const r = run(['build', path.join(dir, 'torus.ply'), '-o', path.join(dir, 't.dp'), '--levels', '3', '--delta', '0.05', '--eps', '0.05']);
assert.equal(r.code, 0, r.stderr);
const bytes = readFileSync(path.join(dir, 't.dp'));
const whole = decodeHierarchy(bytes);
const { nodes } = whole;
const children = nodeChildren(nodes);
const everywhere = { pixels: () => 1, visible: () => true, threshold: 0 };
const sum = (cut) => cut.reduce((s, i) => s + nodes[i].dpCount, 0);

test('no budget, no threshold: the file cut, at every length of a download', () => {
  for (const f of [0.1, 0.3, 0.5, 0.7, 0.9, 1]) {
    const dec = decodeHierarchy(bytes.subarray(0, Math.floor(bytes.length * f)));
    const got = viewCut(nodes, dec.present, children, everywhere);
    assert.deepEqual(got.cut, drawnCut(nodes, dec.present), `at ${f}`);
    assert.equal(got.records, sum(got.cut));
  }
});

test('a budget caps the records drawn; the coarsest level is the floor', () => {
  const floor = sum(nodes.filter((n) => n.level === 2).map((n) => n.index));
  const full = sum(drawnCut(nodes, whole.present));
  assert.ok(full > floor * 1.5, `${full} vs ${floor}`);
  for (const budget of [0, floor, Math.floor((floor + full) / 2), full]) {
    const got = viewCut(nodes, whole.present, children, { ...everywhere, budget });
    assert.equal(got.records, sum(got.cut));
    assert.ok(got.records <= Math.max(budget, floor), `budget ${budget}: ${got.records}`);
    assert.equal(got.limited, budget < full);
    // never a hole: every coarsest node's region is drawn by it or by all of its descendants in the cut
    const inCut = new Set(got.cut);
    const covered = (i) => inCut.has(i) || (children[i].length > 0 && children[i].every(covered));
    for (const n of nodes) if (n.level === 2) assert.ok(covered(n.index));
  }
});

test('refinement goes where the view is: invisible or small nodes stay coarse, missing children are wanted', () => {
  const mid = nodes.filter((n) => n.level === 2)[0];
  const visible = (i) => {
    let k = i;
    while (nodes[k].level < 2) k = nodes[k].parent;
    return k === mid.index;
  };
  const got = viewCut(nodes, whole.present, children, { pixels: () => 10, visible, threshold: 2 });
  assert.ok(got.cut.every((i) => (visible(i) ? nodes[i].level === 0 || children[i].length === 0 : nodes[i].level === 2)));
  const small = viewCut(nodes, whole.present, children, { pixels: (i) => (nodes[i].level === 2 ? 10 : 1), visible: () => true, threshold: 2 });
  assert.ok(small.cut.every((i) => nodes[i].level === 1 || children[i].length === 0));
  const partial = decodeHierarchy(bytes.subarray(0, nodes.find((n) => n.level === 0).offset));
  const wanted = viewCut(nodes, partial.present, children, everywhere).wanted;
  assert.ok(wanted.length > 0 && wanted.every((i) => nodes[i].level === 0 && !partial.present[i]));
  const bare = viewCut(nodes, nodes.map(() => false), children, everywhere);
  assert.deepEqual(bare.cut, []);
  assert.deepEqual(bare.wanted, nodes.filter((n) => n.level === 2).map((n) => n.index), 'the coarsest nodes first');
});

test('wholeRoots: nothing is drawn until every coarsest node is in, then the whole model', () => {
  // a finer delta: more coarsest DPs than one node holds
  const t = run(['build', path.join(dir, 'torus.ply'), '-o', path.join(dir, 'fine.dp'), '--levels', '3', '--delta', '0.01', '--eps', '0.05']);
  assert.equal(t.code, 0, t.stderr);
  const { nodes } = decodeHierarchy(readFileSync(path.join(dir, 'fine.dp')));
  const children = nodeChildren(nodes);
  const roots = nodes.filter((n) => n.level === 2);
  assert.ok(roots.length > 1, `${roots.length} coarsest nodes`);
  const present = nodes.map((n) => n.index < roots[roots.length - 1].index); // all but the last root
  const partial = viewCut(nodes, present, children, { ...everywhere, wholeRoots: true });
  assert.deepEqual(partial.cut, []);
  assert.deepEqual(partial.wanted, [roots[roots.length - 1].index]);
  assert.ok(viewCut(nodes, present, children, everywhere).cut.length > 0, 'without it, the roots in are drawn');
  const all = nodes.map((n) => n.level === 2);
  assert.deepEqual(viewCut(nodes, all, children, { ...everywhere, wholeRoots: true }).cut, roots.map((n) => n.index));
});
