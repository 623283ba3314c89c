// Decoded DPs as arrays, one per field (what every chunk decodes to and what the renderer
// uploads): position, u, v, n (3 floats a DP), ku, kv, a, b, src, sized (1 a DP) and
// diffuse, specular (3 bytes a DP).

const FIELDS3 = ['diffuse', 'specular', 'position', 'u', 'v', 'n'];
const FIELDS1 = ['src', 'ku', 'kv', 'a', 'b', 'sized'];
const TYPES = { diffuse: Uint8Array, specular: Uint8Array, sized: Uint8Array, src: Uint32Array };

/** Zeroed arrays for `count` DPs, as { count, position, …, sized }. */
export function newRecords(count) {
  const out = { count };
  for (const name of [...FIELDS3, ...FIELDS1]) out[name] = new (TYPES[name] ?? Float32Array)((FIELDS3.includes(name) ? 3 : 1) * count);
  return out;
}

/** Joins decoded chunks into one set of arrays of the same layout. */
export function concatChunks(chunks) {
  const out = newRecords(chunks.reduce((s, c) => s + c.count, 0));
  for (const name of [...FIELDS3, ...FIELDS1]) {
    let at = 0;
    for (const c of chunks) {
      out[name].set(c[name], at);
      at += c[name].length;
    }
  }
  return out;
}

/** Records [records, k] of `picks`, in that order, as one set of arrays. */
export function pickRecords(picks) {
  const out = newRecords(picks.length);
  picks.forEach(([c, k], i) => {
    for (const name of FIELDS3) for (let j = 0; j < 3; j++) out[name][3 * i + j] = c[name][3 * k + j];
    for (const name of FIELDS1) out[name][i] = c[name][k];
  });
  return out;
}
