// Version 2 of the .dp container (docs/FORMAT.md): a DP hierarchy (dp_hierarchy.h) as a node
// table (dp_node_table.h) in the header, then each node's DPs as version-1 chunks, coarsest
// level first, so a plain sequential download is coarse to fine and any node can be fetched
// by its byte range. Version-1 files are read and written by dp_file.h as before.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "build_pipeline.h"
#include "dp_file.h"
#include "dp_node_table.h"

namespace dp {

struct DpLevelInfo {
  float delta = 0.0f;     // the level's maximum principal width (sizes of its records)
  uint32_t dp_count = 0;  // distinct DPs (its nodes hold ring copies too, dp_node_table.h)
};

struct DpHierarchyFile {
  DpFileHeader header;  // version 2; dp_count (records) and chunk_count over all nodes, delta = level 0's
  std::vector<DpLevelInfo> levels;
  std::vector<DpNode> nodes;
  std::vector<bool> present;                             // the node's bytes arrived and are valid
  std::vector<std::vector<DifferentialPoint>> node_dps;  // decoded (empty where not present)
  std::string incomplete;  // why the file stops before its last node; empty when it does not
};

// 1 or 2 from the version field, 0 when the bytes do not start with a .dp magic.
uint16_t dp_file_version(std::string_view bytes);

// build.levels (options.levels > 1) as a version-2 file; `nodes` receives the node count.
std::vector<uint8_t> write_dp_hierarchy_file(const BuildResult& build, DpEncoding encoding, size_t* nodes = nullptr);

// write_dp_file for a flat build, write_dp_hierarchy_file for a hierarchy, its time appended to
// build.timings_ms as "encode" (as encode_build does); `nodes` receives the node count (0 flat).
std::vector<uint8_t> encode_build_file(BuildResult& build, DpEncoding encoding, size_t* nodes = nullptr);

// The header and node table must be whole and valid (InputError otherwise). Nodes decode in
// file order up to the first one that is cut short or fails its checks: that node and the
// rest are not present, and `incomplete` says where and why. Trailing bytes are an error.
DpHierarchyFile read_dp_hierarchy_file(std::string_view bytes, const std::string& name);

}  // namespace dp
