// The numbers of the .dp file (docs/FORMAT.md), as wasm/src/dp_file.h has them.

export const DP_MAGIC = 'DPTS';
export const DP_HEADER_BYTES = 64; // fixed part; then 6 bytes a material, then a CRC-32
export const DP_MATERIAL_BYTES = 6; // diffuse r g b, specular r g b
// At most this many materials (kDpMaxMaterials): bounds what a reader buffers before the
// header's checksum can be checked.
export const DP_MAX_MATERIALS = 1 << 24;
export const DP_CHUNK_HEADER_BYTES = 20; // 16 bytes of fields + CRC-32 of them and the payload
export const DP_MAX_CHUNK = 4096;
export const ENCODING_RAW = 0;
export const ENCODING_PACKED = 1;
export const ENCODING_COMPRESSED = 2;
export const DP_RECORD_BYTES = 63; // raw: 62 bytes + size tag
export const DP_RECORD_BYTES_SIZED = 71; // raw: + two f32 half-extents
export const DP_PACKED_BYTES = 13; // packed record (+ 1 or 2 size bytes on meshes and fitted files)
export const FLAG_SIZED_RECORDS = 1; // header flag: parametric packed records carry size bytes
export const SOURCE_STEPS = 0;
export const SOURCE_BITMASK = 1;
export const NO_MATERIAL = 0xffffffff; // a raw chunk's material field
// Bounds on decoded values (docs/FORMAT.md "Validation"): delta is at most
// MAX_EXTENT_SCALE bounding-box diagonals, a half-extent at most MAX_EXTENT_SCALE times the
// larger of delta and the diagonal; frames are orthonormal to FRAME_TOLERANCE.
export const MAX_EXTENT_SCALE = 256;
export const FRAME_TOLERANCE = 1e-3;
export const F32_MAX = 3.4028234663852886e38;
