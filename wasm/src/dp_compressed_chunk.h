// The compressed chunk coding of the .dp file (encoding 2, docs/FORMAT.md "Compressed
// chunk"): a chunk's DPs, in the order of their source indices, each predicted from a
// reference (the nearest of the 128 DPs before it, SPEC §1's second-order surface of that
// DP) and the residuals entropy coded (rans.h) with one table a field. Positions stay on the
// packed encoding's 16-bit grid, frames are quaternion steps from the reference's frame
// within 0.6°, |ku| on a log scale within 0.1%, rho and sizes as the packed codes.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dp_codec.h"
#include "differential_point.h"

namespace dp {

// A decoded DP before its size is resolved: position, frame, curvatures and the packed size
// bytes (w = 0: the rectangle follows from eps/delta; else w, h as encode_extent writes).
struct CompressedRecord {
  DifferentialPoint d;
  uint8_t w = 0, h = 0;
};

// The bounds the coding keeps (FORMAT.md): u (as an axis) and n within this angle, in
// degrees, of the written frame; |ku| within this relative error.
constexpr double kCompressedAngleBound = 0.6;
constexpr double kCompressedCurvatureBound = 1e-3;

// The payload after the chunk header: `dps` with increasing sources `src`, sizes written
// when `sized` (w, h from explicit sizes as encode_extent rounds them).
std::vector<uint8_t> encode_compressed_chunk(const std::vector<const DifferentialPoint*>& dps,
                                             const std::vector<uint32_t>& src, const CodecFrame& f, bool sized);

// Decodes `count` DPs from the payload [data, data + size) whose first source is first_src;
// sources must stay below sample_count. Calls fail(offset in the payload, why) on a damaged
// payload; fail must throw.
using ChunkFail = std::function<void(size_t, const std::string&)>;
void decode_compressed_chunk(const uint8_t* data, size_t size, uint32_t count, uint32_t first_src,
                             uint32_t sample_count, const CodecFrame& f, bool sized, std::vector<uint32_t>& src,
                             std::vector<CompressedRecord>& out, const ChunkFail& fail);

}  // namespace dp
