// The stats overlay's line for a version-2 scene: nodes and bytes loaded, DPs drawn, the budget.
import { fmt, fmtBytes } from '../app/ui.js';

/** s: LodScene.stats() (web/lod/lod_scene.js). */
export function lodStatsLine(s) {
  const budget = Number.isFinite(s.budget) ? `budget ${fmt(s.budget)}${s.limited ? ' (reached)' : ''}` : 'no budget';
  return `nodes ${fmt(s.nodesLoaded)} / ${fmt(s.nodes)} · ${fmtBytes(s.bytesLoaded)} / ${fmtBytes(s.bytes)} · ` +
    `${fmt(s.drawn)} DPs drawn · levels ${s.levels.join(',') || '–'} · ${budget}`;
}
