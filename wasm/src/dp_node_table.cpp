#include "dp_node_table.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "coverage.h"

namespace dp {

namespace {

// Interleaves the bits of (x, y, z), z highest: cells of one parent are contiguous.
uint64_t morton(uint32_t x, uint32_t y, uint32_t z, int depth) {
  uint64_t code = 0;
  for (int b = depth - 1; b >= 0; --b)
    code = code << 3 | uint64_t((z >> b & 1) << 2 | (y >> b & 1) << 1 | (x >> b & 1));
  return code;
}

constexpr int kMaxDepth = 21;

}  // namespace

double dp_reach(const DifferentialPoint& d) {
  const double h = kCoverageDepth * std::max(d.a, d.b);
  return std::sqrt(d.a * d.a + d.b * d.b + h * h);
}

void build_node_table(const std::vector<std::vector<DifferentialPoint>>& levels, const Vec3& bbox_min,
                      const Vec3& bbox_max, std::vector<DpNode>& nodes,
                      std::vector<std::vector<uint32_t>>& members, size_t node_dps) {
  nodes.clear();
  members.clear();
  const int count = int(levels.size());
  const double side = std::max((bbox_max - bbox_min).maxCoeff(), 1e-30);
  // A level's depth: the shallowest (and no shallower than the coarser level's) whose cells
  // hold about node_dps of its DPs each, a surface's DPs spreading over about 4^d of
  // the 8^d cells of depth d. One deeper per level whatever its size made nodes of a few DPs
  // on small models, each copied into the cells its reach meets: 3.3 records a DP on spot.
  // Never cells narrower than twice the reach of the level's 90th-percentile DP (where
  // rectangles stop shrinking, at curvature or a mesh's cells, the ring would copy a DP into
  // ever more cells), nor deeper than 21 (63-bit codes).
  const auto enough = [&](size_t dps, int from) {
    int d = from;
    while (d < 10 && double(dps) / std::pow(4.0, d) > double(node_dps)) ++d;
    return d;
  };
  std::vector<int> depth(count);
  for (int k = count - 1; k >= 0; --k) {
    std::vector<double> reach;
    for (const DifferentialPoint& d : levels[k]) reach.push_back(dp_reach(d));
    int cap = kMaxDepth;
    if (!reach.empty()) {
      std::nth_element(reach.begin(), reach.begin() + reach.size() * 9 / 10, reach.end());
      const double r90 = reach[reach.size() * 9 / 10];
      if (r90 > 0.0) cap = std::clamp(int(std::floor(std::log2(side / (2.0 * r90)))), 0, kMaxDepth);
    }
    const int coarser = k == count - 1 ? 0 : depth[k + 1];
    depth[k] = std::max(coarser, std::min(enough(levels[k].size(), coarser), cap));
  }
  // (level, cell code) → node, coarsest level first; std::map keeps each level in Morton order.
  std::vector<std::map<uint64_t, std::vector<uint32_t>>> cells(count);
  for (int k = 0; k < count; ++k) {
    const uint32_t n = 1u << depth[k];
    const auto cell_of = [&](double x, int a) { return uint32_t(std::clamp((x - bbox_min[a]) / side * n, 0.0, double(n - 1))); };
    for (uint32_t i = 0; i < levels[k].size(); ++i) {
      const DifferentialPoint& d = levels[k][i];
      const double reach = dp_reach(d);
      uint32_t lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        lo[a] = cell_of(d.x[a] - reach, a);
        hi[a] = cell_of(d.x[a] + reach, a);
      }
      for (uint32_t z = lo[2]; z <= hi[2]; ++z)
        for (uint32_t y = lo[1]; y <= hi[1]; ++y)
          for (uint32_t x = lo[0]; x <= hi[0]; ++x) cells[k][morton(x, y, z, depth[k])].push_back(i);
    }
  }
  // The parent's cell: the code with the extra depths' bits dropped (none where two levels
  // share a depth, and then a node has one child).
  const auto parent_code = [&](int k, uint64_t code) { return code >> (3 * (depth[k] - depth[k + 1])); };
  // Cells of coarser levels that hold no DPs but contain finer ones: empty parents.
  for (int k = 0; k + 1 < count; ++k)
    for (const auto& entry : cells[k]) cells[k + 1].try_emplace(parent_code(k, entry.first));
  // Cells of finer levels that hold none of their DPs under a coarser cell that does (only its
  // ring reached in, the finer rectangles reach less): empty children, so that a complete
  // file's cut is level 0 everywhere.
  for (int k = count - 1; k > 0; --k) {
    std::set<uint64_t> parents;
    for (const auto& entry : cells[k - 1]) parents.insert(parent_code(k - 1, entry.first));
    for (const auto& entry : cells[k])
      if (!parents.count(entry.first)) cells[k - 1].try_emplace(entry.first << (3 * (depth[k - 1] - depth[k])));
  }
  std::vector<std::map<uint64_t, uint32_t>> index(count);
  for (int k = count - 1; k >= 0; --k) {
    const double cell = side / double(1u << depth[k]);
    for (auto& [code, list] : cells[k]) {
      DpNode node;
      node.level = uint8_t(k);
      node.dp_count = uint32_t(list.size());
      node.parent = k + 1 < count ? index[k + 1].at(parent_code(k, code)) : kNoParent;
      uint32_t c[3] = {0, 0, 0};
      for (int b = 0; b < depth[k]; ++b)
        for (int a = 0; a < 3; ++a) c[a] |= uint32_t(code >> (3 * b + a) & 1) << b;
      for (int a = 0; a < 3; ++a) {
        node.box_min[a] = float(bbox_min[a] + c[a] * cell);
        node.box_max[a] = float(bbox_min[a] + (c[a] + 1) * cell);
      }
      index[k][code] = uint32_t(nodes.size());
      nodes.push_back(node);
      members.push_back(std::move(list));
    }
  }
}

std::vector<std::vector<uint32_t>> node_children(const std::vector<DpNode>& nodes) {
  std::vector<std::vector<uint32_t>> children(nodes.size());
  for (uint32_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].parent != kNoParent) children[nodes[i].parent].push_back(i);
  return children;
}

std::vector<uint32_t> drawn_cut(const std::vector<DpNode>& nodes, const std::vector<bool>& present) {
  const std::vector<std::vector<uint32_t>> children = node_children(nodes);
  std::vector<uint32_t> cut;
  const std::function<void(uint32_t)> visit = [&](uint32_t i) {
    if (!present[i]) return;
    const auto& kids = children[i];
    const bool refine = !kids.empty() && std::all_of(kids.begin(), kids.end(), [&](uint32_t c) { return bool(present[c]); });
    if (!refine) {
      cut.push_back(i);
      return;
    }
    for (uint32_t c : kids) visit(c);
  };
  for (uint32_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].parent == kNoParent) visit(i);
  std::sort(cut.begin(), cut.end());
  return cut;
}

}  // namespace dp
