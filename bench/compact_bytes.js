// Bytes a primitive takes in the compact form of renderers that have no file format of
// ours (bench/paper.js, bench/peers.js). The .dp files and Spark's SPZ are measured instead.
//   splats (SP, RP, EP): position 3 × u16, octahedral normal u16, radius u16
//   three.js Points with colours baked: position 3 × u16, RGB 3 × u8
export const SPLAT_BYTES_QUANTISED = 10;
export const POINT_BYTES_QUANTISED = 9;
