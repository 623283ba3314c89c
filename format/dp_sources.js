// A chunk's source indices (docs/FORMAT.md "Chunk"): a coding byte, then LEB128 steps or
// a bitmask over their span. Indices increase inside a chunk and stay below sample_count.
import { SOURCE_BITMASK, SOURCE_STEPS } from './dp_constants.js';

/** [least, most] bytes the source indices of a chunk of `count` DPs can take. */
export function sourceBytesBounds(count, firstSrc, sampleCount) {
  // steps: the coding byte and count − 1 varints of 1 … 5 bytes; bitmask: the coding byte,
  // a span varint of 1 … 5 bytes and ceil(span / 8) bytes, span ≥ count, or ≤ what is left.
  const least = count > 1 ? 1 + Math.min(count - 1, 1 + Math.ceil(count / 8)) : 1;
  const most = 1 + 5 + Math.max((count - 1) * 5, Math.ceil((sampleCount - firstSrc) / 8));
  return [least, most];
}

/** Reads a chunk's source indices into src (its length the chunk's count); the caller checked firstSrc. */
export function readSources(r, src, firstSrc, sampleCount) {
  const count = src.length;
  src[0] = firstSrc;
  if (r.p >= r.end) throw r.error('chunk ends before its source coding byte');
  const coding = r.view.getUint8(r.p++);
  if (coding === SOURCE_STEPS) {
    let cur = firstSrc;
    for (let k = 1; k < count; k++) {
      const at = r.p;
      const step = r.varint('source-index steps');
      if (step < 1) throw r.error('source-index step 0 (indices must increase)', at);
      cur += step;
      if (cur >= sampleCount) throw r.error(`source index ${cur} >= sample_count ${sampleCount}`, at);
      src[k] = cur;
    }
  } else if (coding === SOURCE_BITMASK) {
    const at = r.p;
    const span = r.varint('source bitmask span');
    if (span < 1 || firstSrc + span > sampleCount) throw r.error(`source bitmask span ${span} out of range`, at);
    const bytes = Math.ceil(span / 8);
    if (r.p + bytes > r.end) throw r.error('chunk ends inside its source bitmask');
    const view = r.view, p = r.p;
    if ((view.getUint8(p) & 1) === 0) throw r.error('source bitmask does not start at the first source');
    let k = 1;
    for (let bit = 1; bit < span; bit++) {
      if (((view.getUint8(p + (bit >> 3)) >> (bit & 7)) & 1) === 0) continue;
      if (k === count) throw r.error('source bitmask holds more DPs than the chunk');
      src[k++] = firstSrc + bit;
    }
    if (k !== count) throw r.error(`source bitmask holds ${k} DPs, the chunk ${count}`);
    r.p += bytes;
  } else {
    throw r.error(`unknown source coding ${coding}`, r.p - 1);
  }
}
