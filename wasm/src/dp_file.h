// The .dp container (docs/FORMAT.md): a header, then self-delimiting chunks of DPs that
// decode as the bytes arrive. Version 1 defines the raw 62-byte record, the packed 13-byte
// record (SPEC §6, dp_codec.h) and the compressed chunk (dp_compressed_chunk.h).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "build_pipeline.h"
#include "differential_point.h"

namespace dp {

// Raw: 62-byte records; Packed: 13-byte records (dp_codec.h); Compressed: the packed values
// predicted and entropy coded a chunk at a time (dp_compressed_chunk.h).
enum class DpEncoding : uint8_t { Raw = 0, Packed = 1, Compressed = 2 };

struct DpFileHeader {
  uint16_t version = 1;
  DpEncoding encoding = DpEncoding::Raw;
  SourceKind source = SourceKind::Mesh;
  uint32_t dp_count = 0;
  uint32_t sample_count = 0;
  uint32_t chunk_count = 0;
  uint16_t grid = 0;
  uint16_t flags = 0;  // kDpFlagSizedRecords or 0
  Eigen::Vector3f bbox_min = Eigen::Vector3f::Zero();
  Eigen::Vector3f bbox_max = Eigen::Vector3f::Zero();
  float eps = 0.0f;
  float delta = 0.0f;
  std::vector<Material> materials;
};

struct DpFile {
  DpFileHeader header;
  std::vector<DifferentialPoint> dps;  // sizes resolved: (a, b) from eps/delta or stored
};

constexpr size_t kDpHeaderBytes = 64;
// At most this many materials (docs/FORMAT.md "Header"; DP_MAX_MATERIALS in format/): a
// streaming reader learns the header's length from its first 64 bytes and must buffer it
// all before its checksum can be checked, so the length is bounded (about 100 MB).
constexpr uint32_t kDpMaxMaterials = 1u << 24;
// The refusal of a material count above kDpMaxMaterials, as both decoders word it.
std::string dp_material_count_problem(uint32_t materials);
// Header flag: parametric packed records carry the size byte(s) as mesh records always do
// (written when fit_extents shrank rectangles below their eps/delta size).
constexpr uint16_t kDpFlagSizedRecords = 1;

// Whether packed (or compressed) records of this file carry size bytes.
inline bool sized_records(const DpFileHeader& h) {
  return h.source == SourceKind::Mesh || (h.flags & kDpFlagSizedRecords);
}
constexpr size_t kDpChunkHeaderBytes = 20;
constexpr uint32_t kDpMaxChunk = 4096;
// A compressed chunk's payload holds at least a bit a DP (the writer pads), so a header's
// DP count is bounded by the file's size in every encoding.
constexpr size_t kDpCompressedDpsPerByte = 8;

// Bounds on decoded values (docs/FORMAT.md, "Validation"): a reader checks them besides
// the raw fields, since finite fields can still decode to Infinity or to nothing drawable.
// delta is at most this many bounding-box diagonals, and a half-extent at most this many
// times the larger of delta and the diagonal (the largest packed size is 245 deltas).
constexpr double kDpMaxExtentScale = 256.0;
// How far a unit vector's length, a dot product of two frame axes, and n · (u × v) may
// stray from 1, 0 and 1 (written frames are orthonormal to about 1e-7).
constexpr double kDpFrameTolerance = 1e-3;

// Why the header's values describe no drawable box (a zero or overflowing diagonal, delta
// beyond kDpMaxExtentScale diagonals), or nullptr.
const char* dp_header_value_problem(const DpFileHeader& h);

// Why a decoded DP breaks the header's bounds (non-finite or outside the box, a frame
// that is not orthonormal, a half-extent not in (0, bound]), or nullptr.
const char* dp_value_problem(const DifferentialPoint& d, const DpFileHeader& h);

// `sized`: a parametric packed or compressed file carries sizes (flag bit 0) even where no
// DP of `build` has one (a node of a hierarchy whose other nodes do).
std::vector<uint8_t> write_dp_file(const BuildResult& build, DpEncoding encoding, bool sized = false);

// write_dp_file, with its time appended to build.timings_ms as "encode".
std::vector<uint8_t> encode_build(BuildResult& build, DpEncoding encoding);

// Validates everything and never reads out of bounds; throws InputError naming `name`.
DpFile read_dp_file(std::string_view bytes, const std::string& name);

// Only the header (for `inspect` without --points).
DpFileHeader read_dp_header(std::string_view bytes, const std::string& name);

}  // namespace dp
