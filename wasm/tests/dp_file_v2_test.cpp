// Version-2 .dp files (dp_file_v2.h): a hierarchy's levels and node table round trip, and a
// file cut short anywhere, at a node boundary or inside a node, opens up to its last whole node.
#include "dp_file_v2.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "analytic_meshes.h"
#include "coverage.h"
#include "input_error.h"
#include "mesh_curvature.h"
#include "mesh_reader.h"
#include "mesh_text.h"

namespace dp {
namespace {

struct Built {
  std::string obj;
  BuildResult build;
  std::vector<uint8_t> file;
  size_t nodes = 0;
};

// A torus fine enough for three levels and several nodes.
const Built& torus_file() {
  static const Built b = [] {
    Built out;
    out.obj = obj_text(analytic::torus(1.0, 0.4, 12000, true, 9).mesh);
    BuildOptions options;
    options.eps = 0.05;
    options.delta = 0.06;
    options.levels = 3;
    out.build = build_differential_points(out.obj, "torus.obj", options);
    out.file = write_dp_hierarchy_file(out.build, DpEncoding::Packed, &out.nodes);
    return out;
  }();
  return b;
}

std::string_view view(const std::vector<uint8_t>& bytes, size_t size) {
  return std::string_view(reinterpret_cast<const char*>(bytes.data()), size);
}

TEST(DpFileV2, RoundTripsLevelsAndNodes) {
  const Built& b = torus_file();
  ASSERT_EQ(dp_file_version(view(b.file, b.file.size())), 2);
  const DpHierarchyFile f = read_dp_hierarchy_file(view(b.file, b.file.size()), "t.dp");
  EXPECT_TRUE(f.incomplete.empty()) << f.incomplete;
  ASSERT_EQ(f.levels.size(), 3u);
  ASSERT_EQ(f.nodes.size(), b.nodes);
  EXPECT_GT(b.nodes, f.levels.size()) << "some level is more than one node: ring copies and partial cuts are exercised";
  std::vector<std::vector<DifferentialPoint>> levels(3);
  for (size_t i = 0; i < f.nodes.size(); ++i) {
    ASSERT_TRUE(f.present[i]);
    if (i > 0) EXPECT_LE(f.nodes[i].level, f.nodes[i - 1].level) << "coarsest nodes first";
    for (const auto& d : f.node_dps[i]) {
      levels[f.nodes[i].level].push_back(d);
      // Every DP reaches into its node's cell (decoded sizes are at most 4.4% larger).
      const float reach = float(dp_reach(d)) + 1e-4f;
      EXPECT_TRUE((d.x.cast<float>().array() + reach >= f.nodes[i].box_min.array()).all());
      EXPECT_TRUE((d.x.cast<float>().array() - reach <= f.nodes[i].box_max.array()).all());
    }
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(f.levels[k].dp_count, b.build.levels[k].dps.size());
    EXPECT_FLOAT_EQ(f.levels[k].delta, float(b.build.levels[k].delta));
    ASSERT_EQ(vertex_sources(levels[k]), vertex_sources(b.build.levels[k].dps));
    // Sizes decode against the level's delta: never smaller than built, at most 4.4% larger.
    std::map<int, const DifferentialPoint*> built;
    for (const auto& d : b.build.levels[k].dps) built[d.src.i] = &d;
    for (const auto& d : levels[k]) {
      const DifferentialPoint& w = *built[d.src.i];
      EXPECT_NEAR(d.a, w.a, 0.045 * w.a + 1e-3 * w.a);
      EXPECT_NEAR(d.b, w.b, 0.045 * w.b + 1e-3 * w.b);
    }
  }
  // Complete: the cut is level 0.
  std::vector<DifferentialPoint> cut;
  for (uint32_t i : drawn_cut(f.nodes, f.present)) {
    EXPECT_EQ(f.nodes[i].level, 0);
    cut.insert(cut.end(), f.node_dps[i].begin(), f.node_dps[i].end());
  }
  EXPECT_EQ(vertex_sources(cut), vertex_sources(b.build.levels[0].dps));
}

TEST(DpFileV2, PartialDownloadsOpenUpToTheLastWholeNode) {
  const Built& b = torus_file();
  const DpHierarchyFile full = read_dp_hierarchy_file(view(b.file, b.file.size()), "t.dp");
  MeshReadReport report;
  TriMesh mesh = read_mesh(b.obj, "t.obj", &report);
  orient_outward(mesh);
  const std::vector<OrientedPoint> dense = dense_mesh_samples(mesh);
  const size_t header = full.nodes.front().offset;
  EXPECT_THROW(read_dp_hierarchy_file(view(b.file, header - 1), "t.dp"), InputError);
  // Every node boundary and a cut inside every node.
  std::vector<size_t> cuts;
  for (const DpNode& n : full.nodes) {
    cuts.push_back(n.offset);
    if (n.bytes > 1) cuts.push_back(n.offset + n.bytes / 2);
  }
  cuts.push_back(b.file.size());
  size_t whole_model_at = 0;
  for (size_t size : cuts) {
    SCOPED_TRACE("first " + std::to_string(size) + " bytes");
    const DpHierarchyFile f = read_dp_hierarchy_file(view(b.file, size), "t.dp");
    EXPECT_EQ(f.incomplete.empty(), size == b.file.size());
    for (size_t i = 0; i < f.nodes.size(); ++i) {
      const bool whole = f.nodes[i].offset + f.nodes[i].bytes <= size;
      EXPECT_EQ(bool(f.present[i]), whole) << "node " << i;
      if (whole) EXPECT_EQ(f.node_dps[i].size(), f.nodes[i].dp_count);
    }
    // Once the coarsest level has arrived the cut covers the whole model.
    std::vector<DifferentialPoint> drawn;
    for (uint32_t i : drawn_cut(f.nodes, f.present)) drawn.insert(drawn.end(), f.node_dps[i].begin(), f.node_dps[i].end());
    const bool coarsest = std::all_of(f.nodes.begin(), f.nodes.end(), [&](const DpNode& n) {
      return n.level != 2 || n.offset + n.bytes <= size;
    });
    if (coarsest) {
      if (!whole_model_at) whole_model_at = size;
      EXPECT_EQ(uncovered_samples(drawn, dense).size(), 0u);
    }
  }
  EXPECT_GT(whole_model_at, 0u);
  EXPECT_LT(whole_model_at, b.file.size() / 2);
}

TEST(DpFileV2, ACorruptNodeEndsTheFileThere) {
  const Built& b = torus_file();
  const DpHierarchyFile full = read_dp_hierarchy_file(view(b.file, b.file.size()), "t.dp");
  const size_t victim = full.nodes.size() / 2;
  ASSERT_GT(full.nodes[victim].bytes, 0u);
  std::vector<uint8_t> bad = b.file;
  bad[full.nodes[victim].offset + full.nodes[victim].bytes - 1] ^= 0x40;
  const DpHierarchyFile f = read_dp_hierarchy_file(view(bad, bad.size()), "t.dp");
  EXPECT_NE(f.incomplete.find("checksum"), std::string::npos) << f.incomplete;
  for (size_t i = 0; i < f.nodes.size(); ++i) EXPECT_EQ(bool(f.present[i]), i < victim);
  // A corrupt header is refused outright.
  std::vector<uint8_t> header = b.file;
  header[70] ^= 1;
  EXPECT_THROW(read_dp_hierarchy_file(view(header, header.size()), "t.dp"), InputError);
  // So are trailing bytes.
  std::vector<uint8_t> longer = b.file;
  longer.push_back(0);
  EXPECT_THROW(read_dp_hierarchy_file(view(longer, longer.size()), "t.dp"), InputError);
}

TEST(DpNodeTable, RectanglesThatStopShrinkingKeepTheRingSmall) {
  // Ten levels of the same 2,000 DPs (a = b = 0.1 on the unit sphere): one depth deeper a level
  // would make level 0's cells 512 times narrower than the coarsest's, and copy each DP into
  // thousands of them.
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  std::vector<DifferentialPoint> dps(2000);
  for (size_t i = 0; i < dps.size(); ++i) {
    dps[i].x = Vec3(g(rng), g(rng), g(rng)).normalized();
    dps[i].frame.n = dps[i].x;
    dps[i].a = dps[i].b = 0.1;
    dps[i].src.i = int(i);
  }
  const std::vector<std::vector<DifferentialPoint>> levels(10, dps);
  std::vector<DpNode> nodes;
  std::vector<std::vector<uint32_t>> members;
  build_node_table(levels, Vec3::Constant(-1), Vec3::Constant(1), nodes, members);
  std::vector<size_t> records(10, 0);
  for (size_t i = 0; i < nodes.size(); ++i) {
    records[nodes[i].level] += members[i].size();
    if (nodes[i].parent != kNoParent) {
      const DpNode& p = nodes[nodes[i].parent];
      EXPECT_EQ(p.level, nodes[i].level + 1);
      EXPECT_TRUE((nodes[i].box_min.array() >= p.box_min.array()).all() && (nodes[i].box_max.array() <= p.box_max.array()).all());
    }
  }
  for (size_t r : records) {
    EXPECT_GE(r, dps.size());
    EXPECT_LE(r, 8 * dps.size());
  }
  const std::vector<uint32_t> cut = drawn_cut(nodes, std::vector<bool>(nodes.size(), true));
  for (uint32_t i : cut) EXPECT_EQ(nodes[i].level, 0);
}

TEST(DpFileV2, VersionOneFilesStayVersionOne) {
  BuildOptions options;
  BuildResult flat = build_differential_points(torus_file().obj, "torus.obj", options);
  size_t nodes = 7;
  const std::vector<uint8_t> file = encode_build_file(flat, DpEncoding::Packed, &nodes);
  EXPECT_EQ(nodes, 0u);
  EXPECT_EQ(file, write_dp_file(flat, DpEncoding::Packed));
  EXPECT_EQ(dp_file_version(view(file, file.size())), 1);
  EXPECT_THROW(read_dp_hierarchy_file(view(file, file.size()), "t.dp"), InputError);
}

}  // namespace
}  // namespace dp
