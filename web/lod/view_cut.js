// The cut a view draws from a DP hierarchy (docs/HIERARCHY.md): best-first from the coarsest
// nodes, a node is replaced by its children where its rectangles would cover more than
// `threshold` pixels on screen, it is visible, all of its children have arrived (never a hole)
// and the DP budget allows it. The largest on screen first: coarse and near before fine and
// far. Nodes that would refine but whose children have not all arrived are `wanted` (the
// fetch order). With no budget and threshold 0 this is drawnCut (format/dp_cut.js).
import { NO_PARENT } from '../../format/dp_header_v2.js';

/**
 * nodes, present, children: format/dp_hierarchy_decoder.js and format/dp_cut.js.
 * view: { pixels(i) → on-screen size of node i's rectangles, visible(i) → bool,
 *         budget (records at most; the coarsest level is always drawn), threshold (pixels),
 *         wholeRoots (draw nothing until every coarsest node is in: the whole model at once) }
 * Returns { cut (node indices, table order), records (their DPs, ring copies counted),
 *           wanted (missing nodes, most wanted first), limited (the budget stopped a refinement) }.
 */
export function viewCut(nodes, present, children, view) {
  const { budget = Infinity, threshold = 1, wholeRoots = false } = view;
  const open = []; // [priority, node]: a binary max-heap on priority
  const push = (i) => {
    open.push([view.visible(i) ? view.pixels(i) : -1, i]);
    for (let c = open.length - 1; c > 0;) {
      const p = (c - 1) >> 1;
      if (open[p][0] >= open[c][0]) break;
      [open[p], open[c]] = [open[c], open[p]];
      c = p;
    }
  };
  const pop = () => {
    const top = open[0], last = open.pop();
    if (open.length) {
      open[0] = last;
      for (let p = 0; ;) {
        const l = 2 * p + 1, r = l + 1;
        let m = p;
        if (l < open.length && open[l][0] > open[m][0]) m = l;
        if (r < open.length && open[r][0] > open[m][0]) m = r;
        if (m === p) break;
        [open[p], open[m]] = [open[m], open[p]];
        p = m;
      }
    }
    return top;
  };
  const cut = [], wanted = [];
  let records = 0, limited = false;
  for (const n of nodes) {
    if (n.parent !== NO_PARENT) continue;
    if (!present[n.index]) {
      wanted.push(n.index);
      continue;
    }
    records += n.dpCount;
    push(n.index);
  }
  if (wholeRoots && wanted.length) return { cut: [], records: 0, wanted, limited: false };
  while (open.length) {
    const [priority, i] = pop();
    const kids = children[i];
    if (kids.length === 0 || priority <= threshold) { cut.push(i); continue; }
    const missing = kids.filter((c) => !present[c]);
    if (missing.length) {
      wanted.push(...missing);
      cut.push(i);
      continue;
    }
    const more = kids.reduce((s, c) => s + nodes[c].dpCount, 0) - nodes[i].dpCount;
    if (records + more > budget) {
      limited = true;
      cut.push(i);
      continue;
    }
    records += more;
    for (const c of kids) push(c);
  }
  return { cut: cut.sort((a, b) => a - b), records, wanted, limited };
}
