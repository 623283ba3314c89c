// The cut of a version-2 file (docs/FORMAT.md "Reading, and files cut short"): what a viewer
// draws from the nodes it has. From each coarsest node, a node's children where all of them
// are present (recursively), else the node itself, so a region is never left undrawn while
// any of its finer nodes is missing: no hole at any moment of a download. The same rule as
// drawn_cut in wasm/src/dp_node_table.cpp.
import { NO_PARENT } from './dp_header_v2.js';
import { pickRecords } from './dp_records.js';

/** Children of each node (indices, ascending). */
export function nodeChildren(nodes) {
  const children = nodes.map(() => []);
  for (const n of nodes) if (n.parent !== NO_PARENT) children[n.parent].push(n.index);
  return children;
}

/**
 * The cut's node indices in table order. refine(i), when given, may refuse to descend below
 * node i (a view's level of detail or budget); by default every node refines.
 */
export function drawnCut(nodes, present, children = nodeChildren(nodes), refine = () => true) {
  const cut = [];
  const visit = (i) => {
    if (!present[i]) return;
    const kids = children[i];
    if (kids.length === 0 || !refine(i) || !kids.every((c) => present[c])) {
      cut.push(i);
      return;
    }
    for (const c of kids) visit(c);
  };
  for (const n of nodes) if (n.parent === NO_PARENT) visit(n.index);
  return cut.sort((a, b) => a - b);
}

/**
 * The cut's DPs once each per level (a DP near a cell border sits in every node its reach
 * meets: the same record): [{ level, node, k }] in the order inspect --points prints them,
 * dps the decoded records of each node (dp_hierarchy_decoder.js).
 */
export function cutRecords(nodes, nodeDps, cut) {
  const seen = new Set(), out = [];
  for (const i of cut) {
    const dps = nodeDps[i];
    if (!dps) continue;
    for (let k = 0; k < dps.count; k++) {
      const key = `${nodes[i].level}:${dps.src[k]}`;
      if (seen.has(key)) continue;
      seen.add(key);
      out.push({ level: nodes[i].level, node: i, k });
    }
  }
  return out;
}

/**
 * What a viewer draws of a version-2 file with no budget, as one set of arrays (dp_records.js):
 * the cut's records once each per level. On a complete file that is level 0.
 */
export function cutDps(nodes, present, nodeDps) {
  const cut = drawnCut(nodes, present);
  return pickRecords(cutRecords(nodes, nodeDps, cut).map(({ node, k }) => [nodeDps[node], k]));
}
