// fit_extents: rectangles shrink to what they must cover, the surface stays covered, and
// the file keeps the fitted sizes.
#include "fit_extents.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "analytic_meshes.h"
#include "build_pipeline.h"
#include "coverage.h"
#include "dp_file.h"
#include "mesh_curvature.h"
#include "mesh_reader.h"
#include "patch_readers.h"
#include "test_files.h"

namespace dp {
namespace {

// n × n flat DPs at spacing h on z = 0, each with the half-extent `half`.
std::vector<DifferentialPoint> plane(int n, double h, double half) {
  std::vector<DifferentialPoint> out;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      DifferentialPoint d;
      d.x = Vec3(i * h, j * h, 0);
      d.a = d.b = half;
      d.src = {0, i, j};
      out.push_back(d);
    }
  return out;
}

// m × m pieces over [0, side]² at the cell centres, r half the cell diagonal.
std::vector<OrientedPoint> plane_pieces(int m, double side) {
  std::vector<OrientedPoint> out;
  const double c = side / m;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) out.push_back({Vec3((i + 0.5) * c, (j + 0.5) * c, 0), Vec3::UnitZ(), c / std::sqrt(2.0)});
  return out;
}

double total_area(const std::vector<DifferentialPoint>& dps) {
  double s = 0;
  for (const auto& d : dps) s += 4 * d.a * d.b;
  return s;
}

TEST(FitExtents, PlaneShrinksToAboutTheSpacing) {
  std::vector<DifferentialPoint> dps = plane(11, 0.1, 0.5);
  const std::vector<OrientedPoint> pieces = plane_pieces(40, 1.0);
  ASSERT_TRUE(uncovered_samples(dps, pieces).empty());
  const FitReport r = fit_extents(dps, pieces, plane_pieces(57, 1.0));
  EXPECT_EQ(r.pieces, pieces.size());
  EXPECT_EQ(r.uncovered, 0u);
  EXPECT_EQ(r.unused, 0u);
  // A piece counts with twice its radius (fit_extents.cpp): its disc reaches 0.0354.
  const double reach = 2.0 * 0.025 / std::sqrt(2.0);
  for (const auto& d : dps) {
    EXPECT_LE(d.a, 0.1);  // half a spacing plus a piece's disc, far below 0.5
    EXPECT_LE(d.b, 0.1);
    EXPECT_GT(d.a, 0.045);
    EXPECT_TRUE(d.explicit_size);
    EXPECT_EQ(d.frame.n, Vec3::UnitZ());
    EXPECT_EQ(d.x.z(), 0.0);
    // On the border the rectangle covers the inner side only: the DP moved inward, and
    // it reaches over the border by a piece's disc at most (0.05 + 0.0354 before).
    for (int k : {0, 1}) {
      EXPECT_GE(d.x[k] - (k ? d.b : d.a), 0.0125 - reach - 1e-12);
      EXPECT_LE(d.x[k] + (k ? d.b : d.a), 1.0 - 0.0125 + reach + 1e-12);
    }
  }
  EXPECT_GT(dps[0].x.x(), 0.01);  // the corner DP moved inward along both axes
  EXPECT_GT(dps[0].x.y(), 0.01);
  EXPECT_TRUE(uncovered_samples(dps, pieces).empty());
  EXPECT_TRUE(uncovered_samples(dps, plane_pieces(97, 1.0)).empty());  // a finer check set
}

TEST(FitExtents, NeverGrowsAndLeavesUncoveredPiecesAlone) {
  std::vector<DifferentialPoint> dps = plane(3, 1.0, 0.2);  // tiny rectangles, gaps between
  const std::vector<DifferentialPoint> before = dps;
  const FitReport r = fit_extents(dps, plane_pieces(30, 2.0), plane_pieces(41, 2.0));
  EXPECT_GT(r.uncovered, 0u);
  for (size_t i = 0; i < dps.size(); ++i) {
    EXPECT_LE(dps[i].a, before[i].a);
    EXPECT_LE(dps[i].b, before[i].b);
  }
}

TEST(FitExtents, AnUnneededDpIsReportedUnused) {
  std::vector<DifferentialPoint> dps = plane(2, 0.5, 1.0);  // four rectangles over one square
  DifferentialPoint big;
  big.x = Vec3(0.25, 0.25, 0);
  big.a = big.b = 2.0;  // covers everything, but never most deeply... except near (0.25, 0.25)
  dps.push_back(big);
  // Pieces only near the corners: the four small DPs hold each piece deeper than `big`.
  std::vector<OrientedPoint> pieces;
  for (const Vec3& c : {Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(0, 0.5, 0), Vec3(0.5, 0.5, 0)})
    pieces.push_back({c + Vec3(0.01, 0.01, 0), Vec3::UnitZ(), 0.01});
  const FitReport r = fit_extents(dps, pieces, pieces);
  EXPECT_EQ(r.uncovered, 0u);
  EXPECT_EQ(r.unused, 1u);
  EXPECT_FALSE(r.used.back());
  EXPECT_EQ(dps.back().a, 0.0);  // emptied
  EXPECT_EQ(dps.back().b, 0.0);
}

class TeapotFit : public ::testing::TestWithParam<bool> {};

// Simplified or not, the fitted teapot stays covered on a check set other than the pieces.
TEST_P(TeapotFit, StaysHoleFreeWithFarLessArea) {
  const std::string bytes = read_test_model("teapot.bpt");
  BuildOptions options;
  options.grid = 24;
  options.simplify = GetParam();
  const BuildResult plain = build_differential_points(bytes, "teapot.bpt", options);
  options.fit = true;
  const BuildResult fitted = build_differential_points(bytes, "teapot.bpt", options);
  const std::vector<OrientedPoint> check = dense_patch_samples(read_bpt(bytes, "teapot.bpt"), 5 * options.grid);
  ASSERT_TRUE(uncovered_samples(plain.dps, check).empty());
  EXPECT_TRUE(uncovered_samples(fitted.dps, check).empty());
  EXPECT_LE(fitted.dps.size(), plain.dps.size());
  if (!options.simplify) EXPECT_EQ(fitted.dps.size(), plain.dps.size());
  // Unsimplified rectangles overlap many neighbours; simplified ones were already chosen to
  // cover, so less is left to cut.
  EXPECT_LT(total_area(fitted.dps), (options.simplify ? 0.8 : 0.5) * total_area(plain.dps));
}

INSTANTIATE_TEST_SUITE_P(SimplifiedOrNot, TeapotFit, ::testing::Bool());

// A mesh with sharp creases: fitted DPs stay covered on a finer check than the fit's own.
TEST(FitExtents, FandiskMeshStaysCovered) {
  const std::string bytes = read_test_model("fandisk.obj");
  BuildOptions options;
  const BuildResult plain = build_differential_points(bytes, "fandisk.obj", options);
  options.fit = true;
  const BuildResult fitted = build_differential_points(bytes, "fandisk.obj", options);
  TriMesh mesh = read_mesh(bytes, "fandisk.obj", nullptr);
  orient_outward(mesh);
  const std::vector<OrientedPoint> dense = dense_mesh_samples(mesh);
  ASSERT_TRUE(uncovered_samples(plain.dps, dense).empty());
  EXPECT_TRUE(uncovered_samples(fitted.dps, dense).empty());
  // On 25 points a face the paper's rectangles already miss a few: the fit adds none.
  const std::vector<OrientedPoint> fine = mesh_pieces(mesh, 5);
  const std::vector<size_t> before = uncovered_samples(plain.dps, fine), after = uncovered_samples(fitted.dps, fine);
  EXPECT_TRUE(std::includes(before.begin(), before.end(), after.begin(), after.end()))
      << before.size() << " uncovered before, " << after.size() << " after";
  EXPECT_LT(total_area(fitted.dps), total_area(plain.dps));
}

// Open borders in flat directions: delta-sized rectangles centred on border DPs reach over
// the border by up to delta (√2·delta at a corner); fitted ones, moved to the middle of
// what they cover, by a piece's disc (and, on a curved border, the corner of a square
// set against a circle). Measured as the farthest any rectangle corner lies outside, on
// these 10k-vertex meshes: disk 1.41 → 0.63 delta, annulus 1.41 → 0.50, open cylinder
// 1.00 → 0.47 (centred fitted rectangles kept 1.40, 1.41 and 1.00; at 20k vertices the
// moved ones reach 0.50, 0.33 and 0.31: the pieces are smaller).
TEST(FitExtents, RectanglesStayInsideOpenBorders) {
  struct Case {
    analytic::AnalyticMesh m;
    std::function<double(const Vec3&)> outside;  // distance beyond the border, 0 inside
  };
  const double R = 1.0, r = 0.5, h = 2.0;
  std::vector<Case> cases;
  cases.push_back({analytic::flat_disk(R, 10000, true),
                   [&](const Vec3& c) { return std::max(0.0, std::hypot(c.x(), c.y()) - R); }});
  cases.push_back({analytic::annulus(r, R, 10000, true), [&](const Vec3& c) {
                     const double rho = std::hypot(c.x(), c.y());
                     return std::max({0.0, rho - R, r - rho});
                   }});
  cases.push_back({analytic::cylinder(R, h, 10000, true),
                   [&](const Vec3& c) { return std::max(0.0, std::abs(c.z()) - 0.5 * h); }});
  for (const Case& c : cases) {
    const std::string bytes = analytic::obj_text(c.m.mesh);
    const std::string name = c.m.shape + ".obj";
    {
      BuildOptions options;
      const BuildResult plain = build_differential_points(bytes, name, options);
      options.fit = true;
      const BuildResult fitted = build_differential_points(bytes, name, options);
      auto worst = [&](const BuildResult& b) {
        double w = 0.0;
        for (const DifferentialPoint& d : b.dps)
          for (double su : {-d.a, d.a})
            for (double sv : {-d.b, d.b}) w = std::max(w, c.outside(d.x + su * d.frame.u + sv * d.frame.v));
        return w / b.delta;
      };
      const double before = worst(plain), after = worst(fitted);
      EXPECT_GT(before, 0.95) << c.m.shape;  // about delta, √2·delta at 45° on a circle
      EXPECT_LT(after, 0.5 * before) << c.m.shape;
      TriMesh mesh = read_mesh(bytes, name, nullptr);
      orient_outward(mesh);
      EXPECT_TRUE(uncovered_samples(fitted.dps, dense_mesh_samples(mesh)).empty()) << c.m.shape;
    }
  }
}

TEST(FitExtents, MeshPiecesTileEachTriangle) {
  TriMesh mesh;
  const auto a = mesh.add_vertex({0, 0, 0}), b = mesh.add_vertex({3, 0, 0}), c = mesh.add_vertex({0, 3, 0});
  mesh.add_face(a, b, c);
  const std::vector<OrientedPoint> pieces = mesh_pieces(mesh, 3);
  ASSERT_EQ(pieces.size(), 9u);
  for (const OrientedPoint& p : pieces) {
    EXPECT_NEAR(p.n.z(), 1.0, 1e-12);
    EXPECT_NEAR(p.r, std::sqrt(5.0) / 3.0, 1e-9);  // centroid to the far corner of a unit right triangle
    EXPECT_GT(p.x.x(), 0.0);
    EXPECT_GT(p.x.y(), 0.0);
    EXPECT_LT(p.x.x() + p.x.y(), 3.0);
  }
}

TEST(FitExtents, FileKeepsFittedSizesAndFlagsThem) {
  const std::string bytes = read_test_model("teapot.bpt");
  BuildOptions options;
  options.grid = 16;
  const BuildResult plain = build_differential_points(bytes, "teapot.bpt", options);
  const std::vector<uint8_t> plain_file = write_dp_file(plain, DpEncoding::Packed);
  EXPECT_EQ(read_dp_header({reinterpret_cast<const char*>(plain_file.data()), plain_file.size()}, "p").flags, 0);

  options.fit = true;
  const BuildResult fitted = build_differential_points(bytes, "teapot.bpt", options);
  const std::vector<uint8_t> file = write_dp_file(fitted, DpEncoding::Packed);
  const DpFile back = read_dp_file({reinterpret_cast<const char*>(file.data()), file.size()}, "f");
  EXPECT_EQ(back.header.flags, kDpFlagSizedRecords);
  ASSERT_EQ(back.dps.size(), fitted.dps.size());
  // The file is written in source order; match DPs by source.
  auto key = [](const DifferentialPoint& d) { return std::make_tuple(d.src.patch, d.src.i, d.src.j); };
  std::vector<DifferentialPoint> a = fitted.dps, b = back.dps;
  auto by_src = [&](const DifferentialPoint& x, const DifferentialPoint& y) { return key(x) < key(y); };
  std::sort(a.begin(), a.end(), by_src);
  std::sort(b.begin(), b.end(), by_src);
  size_t stored = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(key(a[i]), key(b[i]));
    EXPECT_EQ(a[i].explicit_size, b[i].explicit_size);
    if (!a[i].explicit_size) {
      // From eps/delta and the decoded curvatures: ku has 16 bits, kv = rho·ku only the 8
      // of rho, so b drifts most where kv is small against ku.
      EXPECT_NEAR(b[i].a, a[i].a, 0.01 * a[i].a);
      EXPECT_NEAR(b[i].b, a[i].b, 0.10 * a[i].b);
      continue;
    }
    ++stored;
    // Stored sizes round up, at most 4.4% (2^(1/16)).
    EXPECT_GE(b[i].a, a[i].a * (1 - 1e-6));
    EXPECT_LE(b[i].a, a[i].a * 1.045 + 1e-9);
    EXPECT_GE(b[i].b, a[i].b * (1 - 1e-6));
    EXPECT_LE(b[i].b, a[i].b * 1.045 + 1e-9);
  }
  EXPECT_GT(stored, a.size() / 2);
}

}  // namespace
}  // namespace dp
