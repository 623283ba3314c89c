// The DP hierarchy (dp_hierarchy.h, issue 14) on exact surfaces: every level hole-free on its
// own, levels nested, rectangles that only grow, and the neighbour sets it simplifies with.
#include "dp_hierarchy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "analytic_meshes.h"
#include "build_pipeline.h"
#include "coverage.h"
#include "dp_neighbours.h"
#include "dp_overlap.h"
#include "mesh_curvature.h"
#include "mesh_reader.h"
#include "mesh_text.h"
#include "patch_readers.h"
#include "rectangle_size.h"
#include "test_files.h"

namespace dp {
namespace {

struct Case {
  const char* name;
  analytic::AnalyticMesh mesh;
  double eps, delta;
};

// Exact surfaces fine enough that the build starts below delta (start_doublings >= 1).
std::vector<Case> cases() {
  std::vector<Case> out;
  out.push_back({"sphere", analytic::sphere(1.0, 12000, true, 3), 0.1, 0.2});
  out.push_back({"torus", analytic::torus(1.0, 0.4, 12000, true, 5), 0.1, 0.2});
  return out;
}

BuildOptions case_options(const Case& c, int levels) {
  BuildOptions options;
  options.eps = c.eps;
  options.delta = c.delta;
  options.levels = levels;
  return options;
}

TEST(DpHierarchy, EveryLevelIsHoleFreeNestedAndGrowing) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const std::string bytes = obj_text(c.mesh.mesh);
    const BuildOptions options = case_options(c, 3);
    const BuildResult r = build_differential_points(bytes, std::string(c.name) + ".obj", options);
    ASSERT_EQ(r.levels.size(), 3u);
    EXPECT_GE(r.start_doublings, 1);
    ASSERT_EQ(r.steps.size(), size_t(r.start_doublings) + 3);
    EXPECT_EQ(r.dps.size(), r.levels[0].dps.size());

    MeshReadReport report;
    TriMesh mesh = read_mesh(bytes, "m.obj", &report);
    orient_outward(mesh);
    const std::vector<OrientedPoint> dense = dense_mesh_samples(mesh);
    for (size_t k = 0; k < r.levels.size(); ++k) {
      const DpLevel& level = r.levels[k];
      SCOPED_TRACE("level " + std::to_string(k));
      EXPECT_DOUBLE_EQ(level.delta, c.delta * double(1 << k));
      EXPECT_EQ(uncovered_samples(level.dps, dense).size(), 0u);
      for (const auto& d : level.dps) {
        // No rectangle exceeds its level's bound except where the vertex's cell made it so.
        const Eigen::Vector2d bound = error_bound_extents(d.frame.ku, d.frame.kv, c.eps, level.delta);
        if (!d.explicit_size) {
          EXPECT_EQ(d.a, bound[0]);
          EXPECT_EQ(d.b, bound[1]);
        }
      }
      if (k == 0) continue;
      const DpLevel& finer = r.levels[k - 1];
      EXPECT_LT(level.dps.size(), finer.dps.size());
      const std::set<int> fine = vertex_sources(finer.dps);
      std::map<int, const DifferentialPoint*> by_src;
      for (const auto& d : finer.dps) by_src[d.src.i] = &d;
      for (const auto& d : level.dps) {
        ASSERT_TRUE(fine.count(d.src.i)) << "DP " << d.src.i << " is not in the finer level";
        EXPECT_GE(d.a, by_src[d.src.i]->a);
        EXPECT_GE(d.b, by_src[d.src.i]->b);
      }
    }
  }
}

TEST(DpHierarchy, AutomaticLevelsFollowTheRuleAndFitKeepsEachHoleFree) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const std::string bytes = obj_text(c.mesh.mesh);
    BuildOptions options = case_options(c, 0);
    options.fit = true;
    const BuildResult r = build_differential_points(bytes, std::string(c.name) + ".obj", options);
    const size_t n = r.levels.size();
    ASSERT_GE(n, 2u);
    ASSERT_EQ(r.level_fit_dropped.size(), n);
    EXPECT_EQ(r.dps.size(), r.levels[0].dps.size());
    // The unfitted counts decide the levels (dp_hierarchy.h): a step kept at most 80% of the
    // one below it, and only the last level is at most 1/32 of level 0.
    const size_t steps = r.steps.size(), first = size_t(r.start_doublings);
    for (size_t k = 1; k < n; ++k) EXPECT_LE(double(r.steps[first + k].dps), kStalledShare * double(r.steps[first + k - 1].dps));
    for (size_t k = 1; k + 1 < n; ++k) EXPECT_GT(double(r.steps[first + k].dps) * kCoarsestShare, double(r.steps[first].dps));
    EXPECT_TRUE(steps == first + n + 1 || double(r.steps[first + n - 1].dps) * kCoarsestShare <= double(r.steps[first].dps));

    MeshReadReport report;
    TriMesh mesh = read_mesh(bytes, "m.obj", &report);
    orient_outward(mesh);
    const std::vector<OrientedPoint> dense = dense_mesh_samples(mesh);
    for (size_t k = 0; k < n; ++k) {
      SCOPED_TRACE("level " + std::to_string(k));
      EXPECT_EQ(uncovered_samples(r.levels[k].dps, dense).size(), 0u);
      EXPECT_EQ(r.levels[k].dps.size() + r.level_fit_dropped[k], r.steps[first + k].dps);
      for (const auto& d : r.levels[k].dps) {
        // Fitted rectangles stay within level k's error bound at eps_k (never beyond the
        // vertex's cell where that made them larger).
        const Eigen::Vector2d bound = error_bound_extents(d.frame.ku, d.frame.kv, level_eps(c.eps, int(k)), r.levels[k].delta);
        EXPECT_GT(d.a, 0.0);
        EXPECT_GT(d.b, 0.0);
        if (!d.explicit_size) {
          EXPECT_LE(d.a, bound[0]);
          EXPECT_LE(d.b, bound[1]);
        }
      }
    }
  }
}

TEST(DpHierarchy, PatchesJoinAcrossTheirBordersAndStayHoleFree) {
  // The teapot's 32 patches at grid 24: past step 0 a DP's neighbours may come from another
  // patch (so patches need not each keep their borders), and every level stays hole-free.
  const std::string bytes = read_test_model("teapot.bpt");
  BuildOptions options;
  options.grid = 24;
  options.delta = 0.3;
  options.levels = 3;
  const BuildResult r = build_differential_points(bytes, "teapot.bpt", options);
  ASSERT_EQ(r.levels.size(), 3u);
  EXPECT_GE(r.start_doublings, 1);
  const std::vector<OrientedPoint> dense = dense_patch_samples(read_bpt(bytes, "teapot.bpt"), 3 * options.grid);
  for (size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE("level " + std::to_string(k));
    EXPECT_EQ(uncovered_samples(r.levels[k].dps, dense).size(), 0u);
    if (k > 0) EXPECT_LT(r.levels[k].dps.size(), r.levels[k - 1].dps.size());
  }
  const auto n = overlap_neighbours(r.levels[1].dps);
  size_t across = 0;
  for (size_t p = 0; p < n.size(); ++p)
    for (uint32_t q : n[p]) across += r.levels[1].dps[q].src.patch != r.levels[1].dps[p].src.patch;
  EXPECT_GT(across, 0u);
}

TEST(DpHierarchy, OneLevelIsTheFlatBuild) {
  const std::string bytes = obj_text(analytic::torus(1.0, 0.4, 3000, true, 2).mesh);
  BuildOptions options;
  const BuildResult flat = build_differential_points(bytes, "t.obj", options);
  options.levels = 1;
  const BuildResult one = build_differential_points(bytes, "t.obj", options);
  EXPECT_TRUE(one.levels.empty());
  ASSERT_EQ(one.dps.size(), flat.dps.size());
  for (size_t k = 0; k < flat.dps.size(); ++k) {
    EXPECT_EQ(one.dps[k].src.i, flat.dps[k].src.i);
    EXPECT_EQ(one.dps[k].a, flat.dps[k].a);
  }
}

TEST(DpHierarchy, StartsAFewSpacingsWide) {
  // A regular 200 × 200 grid of spacing 0.01: the estimate is the spacing itself, near enough.
  std::vector<Vec3> grid;
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 200; ++i) grid.push_back(Vec3(0.01 * i, 0.01 * j, 0.0));
  const double h = median_spacing(grid);
  EXPECT_GT(h, 0.007);
  EXPECT_LT(h, 0.014);
  EXPECT_EQ(start_doublings(0.01, 0.01), 0);
  EXPECT_EQ(start_doublings(0.04, 0.01), 2);  // 0.04 / 4 = one spacing
  EXPECT_EQ(start_doublings(0.039, 0.01), 1);
  EXPECT_EQ(start_doublings(1.0, 0.0), 0);
}

TEST(DpHierarchy, OverlapNeighboursAreTheOverlappingPairs) {
  // Random tangent rectangles on a wavy sheet: every pair that overlaps, faces the same side
  // and lies within reach, and nothing else; symmetric.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<DifferentialPoint> dps(400);
  for (auto& d : dps) {
    const double x = u(rng), y = u(rng);
    d.x = Vec3(x, y, 0.05 * std::sin(6 * x));
    d.frame.n = Vec3(-0.3 * std::cos(6 * x), 0.0, 1.0).normalized();
    d.frame.u = Vec3::UnitX().cross(d.frame.n).cross(d.frame.n).normalized() * -1.0;
    d.frame.v = d.frame.n.cross(d.frame.u);
    d.a = 0.02 + 0.04 * u(rng);
    d.b = 0.02 + 0.04 * u(rng);
  }
  dps[5].frame.n *= -1.0;  // faces away: never a neighbour
  dps[5].frame.v *= -1.0;
  const auto n = overlap_neighbours(dps);
  size_t pairs = 0;
  for (uint32_t p = 0; p < dps.size(); ++p) {
    for (uint32_t q = 0; q < dps.size(); ++q) {
      if (p == q) continue;
      const bool expected = dps[p].frame.n.dot(dps[q].frame.n) > 0 &&
                            (dps[p].x - dps[q].x).norm() <= std::hypot(dps[p].a, dps[p].b) + std::hypot(dps[q].a, dps[q].b) &&
                            overlaps(TangentRect(dps[p]), TangentRect(dps[q]));
      const bool found = std::binary_search(n[p].begin(), n[p].end(), q);
      EXPECT_EQ(found, expected) << p << " " << q;
      pairs += found;
    }
  }
  EXPECT_GT(pairs, 1000u);
  EXPECT_TRUE(n[5].empty());
}

}  // namespace
}  // namespace dp
