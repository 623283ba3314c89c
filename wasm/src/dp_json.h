// JSON views of build results and .dp files, for `diffpoints build --json` and `inspect`.
#pragma once
#include <nlohmann/json.hpp>

#include "build_pipeline.h"
#include "dp_file.h"
#include "dp_file_v2.h"

namespace dp {

// samples, dps, bytes, encoding (raw, packed or compressed), bytes_per_dp, eps, delta,
// timings_ms{stage: ms}, and the input's facts;
// levels (1 for a flat build), nodes (of the file's node table; 0 in a version-1 file),
// peak_memory_bytes, workers, and for a hierarchy "hierarchy": its levels' deltas and DP
// counts and the steps of its build.
nlohmann::json build_report_json(const BuildResult& build, DpEncoding encoding, size_t file_bytes, size_t nodes = 0);

nlohmann::json dp_header_json(const DpFileHeader& header, size_t file_bytes);

// A version-2 file: dp_header_json's fields, then "levels" [{delta, dps}], "nodes" [{level,
// parent (null for a root), offset, bytes, dps, chunks, box [min, max], present}], "complete" and
// where it is not, "incomplete" (why).
nlohmann::json dp_hierarchy_header_json(const DpHierarchyFile& file, size_t file_bytes);

// {"src", "x", "u", "v", "n", "ku", "kv", "a", "b", "diffuse", "specular"}, world units.
nlohmann::json dp_point_json(const DifferentialPoint& d);

}  // namespace dp
