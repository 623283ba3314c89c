// The node table of a version-2 .dp file (docs/FORMAT.md): an octree over the levels of a DP
// hierarchy. Each level's nodes are cells of the cube around the bounding box, as deep as
// holds about kNodeTargetDps DPs a cell and never shallower than the coarser level's, so a
// node's children are the nodes of the level below inside its cell. A DP belongs to every cell its reach meets (an overlap
// ring): whatever a level covers inside a cell, that cell's node covers on its own, so a cut
// that draws some regions at one level and their neighbours at another has no seam holes.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "differential_point.h"

namespace dp {

constexpr uint32_t kNoParent = 0xFFFFFFFFu;
constexpr size_t kDpNodeBytes = 44;
// A level's cells are made small enough to hold about this many DPs each (by default).
constexpr size_t kNodeTargetDps = 4096;

struct DpNode {
  uint32_t parent = kNoParent;  // index in the table; parents come before their children
  uint32_t offset = 0;          // byte offset of the node's first chunk in the file
  uint32_t bytes = 0;           // its chunks' bytes (0 for a node without DPs)
  uint32_t dp_count = 0;        // records, ring copies included
  uint16_t chunk_count = 0;
  uint8_t level = 0;            // 0 is the finest
  Eigen::Vector3f box_min = Eigen::Vector3f::Zero();  // the node's cell
  Eigen::Vector3f box_max = Eigen::Vector3f::Zero();
};

// How far from its centre a DP covers anything (coverage.h's test): its rectangle's
// half-diagonal with the covered depth, sqrt(a² + b² + (kCoverageDepth · max(a, b))²).
double dp_reach(const DifferentialPoint& d);

// The nodes of `levels` (finest first) in file order: coarsest level first, within a level by
// cell (Morton order); members[i] holds the indices into levels[nodes[i].level] of node i's
// DPs, ascending: every DP whose reach (a box of half-side dp_reach about its centre) meets
// the cell. A cell of a coarser level without DPs still gets a node (0 DPs) where a finer
// level has DPs inside it, so every node but the coarsest level's has a parent. offset, bytes
// and chunk_count are left for the writer.
void build_node_table(const std::vector<std::vector<DifferentialPoint>>& levels, const Vec3& bbox_min,
                      const Vec3& bbox_max, std::vector<DpNode>& nodes,
                      std::vector<std::vector<uint32_t>>& members, size_t node_dps = kNodeTargetDps);

// Children of each node (indices, ascending): up to 8, or 1 where two levels share a depth.
std::vector<std::vector<uint32_t>> node_children(const std::vector<DpNode>& nodes);

// What a viewer draws from the nodes it has, with no budget: from each root, a node's children
// where all of them are present (recursively), else the node itself. On a complete file that
// is every level-0 node. Returns node indices in table order.
std::vector<uint32_t> drawn_cut(const std::vector<DpNode>& nodes, const std::vector<bool>& present);

}  // namespace dp
