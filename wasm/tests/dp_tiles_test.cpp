// Tiles (dp_tiles.h, tiled_step.h, issue 14): a hierarchy built in tiles far smaller than the
// model, on exact surfaces the tile grid cuts, has every level hole-free across the borders,
// its levels nested, and the same bytes whatever the number of workers.
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <stdexcept>

#include "analytic_meshes.h"
#include "build_pipeline.h"
#include "coverage.h"
#include "dp_file_v2.h"
#include "dp_tiles.h"
#include "mesh_curvature.h"
#include "mesh_reader.h"
#include "mesh_text.h"
#include "tile_pool.h"

namespace dp {
namespace {

BuildResult tiled_build(const std::string& bytes, const std::string& name, int workers) {
  BuildOptions options;
  options.eps = 0.1;
  options.delta = 0.2;
  options.levels = 3;
  options.tile_size = 0.6;  // 4 × 4 × 4 tiles over the unit sphere at the first step
  options.workers = workers;
  return build_differential_points(bytes, name, options);
}

TEST(DpTiles, LevelsAreHoleFreeAcrossTileBordersAndNested) {
  const std::vector<std::pair<const char*, analytic::AnalyticMesh>> cases = {
      {"sphere.obj", analytic::sphere(1.0, 12000, true, 3)},
      {"torus.obj", analytic::torus(1.0, 0.4, 12000, true, 5)}};
  size_t mended = 0;
  for (const auto& [name, exact] : cases) {
    SCOPED_TRACE(name);
    const std::string bytes = obj_text(exact.mesh);
    BuildResult r = tiled_build(bytes, name, 1);
    ASSERT_EQ(r.levels.size(), 3u);
    ASSERT_GE(r.start_doublings, 1);
    EXPECT_GE(r.steps[0].tiles.tiles, 8u) << "the tile grid must cut the model";
    for (const HierarchyStep& step : r.steps) mended += step.tiles.seam_added;

    MeshReadReport report;
    TriMesh mesh = read_mesh(bytes, name, &report);
    orient_outward(mesh);
    const std::vector<OrientedPoint> dense = dense_mesh_samples(mesh);
    for (size_t k = 0; k < r.levels.size(); ++k) {
      SCOPED_TRACE("level " + std::to_string(k));
      EXPECT_EQ(uncovered_samples(r.levels[k].dps, dense).size(), 0u);
      if (k == 0) continue;
      std::set<int> finer;
      for (const auto& d : r.levels[k - 1].dps) finer.insert(d.src.i);
      EXPECT_LT(r.levels[k].dps.size(), r.levels[k - 1].dps.size());
      for (const auto& d : r.levels[k].dps) EXPECT_TRUE(finer.count(d.src.i)) << "DP " << d.src.i;
    }

    BuildResult two = tiled_build(bytes, name, 2);
    EXPECT_EQ(two.workers, 2);
    EXPECT_EQ(encode_build_file(two, DpEncoding::Packed), encode_build_file(r, DpEncoding::Packed));
  }
  // The tiles alone leave holes along their borders here (3 dense samples on the sphere's level
  // 0 when the borders are checked at the vertices only): the mending is what closes them.
  EXPECT_GT(mended, 0u);
}

TEST(DpTiles, EveryDpBelongsToOneTileAndRingsReachAcross) {
  std::vector<DifferentialPoint> dps;
  for (int j = 0; j <= 40; ++j)
    for (int i = 0; i <= 40; ++i) {
      DifferentialPoint d;
      d.x = Vec3(0.025 * i, 0.025 * j, 0.0);
      dps.push_back(d);
    }
  const TileGrid grid = tile_grid(Vec3::Zero(), Vec3(1.0, 1.0, 0.0), 0.3);
  EXPECT_EQ(grid.cells[0], 4);
  EXPECT_EQ(grid.cells[2], 1);
  const auto none = tile_members(grid, dps, 0.0), ringed = tile_members(grid, dps, 0.1);
  std::vector<int> owners(dps.size(), 0);
  for (size_t t = 0; t < none.size(); ++t)
    for (uint32_t i : none[t]) {
      ++owners[i];
      EXPECT_EQ(grid.tile_of(dps[i].x), t);
    }
  for (int n : owners) EXPECT_EQ(n, 1);
  // Tile 0 is [0, 0.3)²: its ring reaches to 0.4 (inclusive) in x and y.
  std::set<uint32_t> first(ringed[0].begin(), ringed[0].end());
  for (uint32_t i = 0; i < dps.size(); ++i) {
    const bool inside = dps[i].x[0] <= 0.4 + 1e-12 && dps[i].x[1] <= 0.4 + 1e-12;
    EXPECT_EQ(first.count(i) == 1, inside) << i;
  }
  EXPECT_EQ(tile_grid(Vec3::Zero(), Vec3::Ones(), 0.0).count(), 1u);
  EXPECT_LE(tile_grid(Vec3::Zero(), Vec3::Ones(), 1e-9).count(), size_t(1) << 20);
}

TEST(DpTiles, JobsRunOnceEachAndErrorsReachTheCaller) {
  for (int workers : {1, 3}) {
    std::vector<std::atomic<int>> runs(50);
    size_t reports = 0, last = 0;
    run_jobs(runs.size(), workers, [&](size_t i) { ++runs[i]; }, [&](size_t done, size_t total) {
      EXPECT_EQ(total, runs.size());
      EXPECT_EQ(done, last + 1);
      last = done;
      ++reports;
    });
    for (const auto& n : runs) EXPECT_EQ(n.load(), 1);
    EXPECT_EQ(reports, runs.size());
    EXPECT_THROW(run_jobs(20, workers, [](size_t i) { if (i == 7) throw std::runtime_error("seven"); }),
                 std::runtime_error);
  }
}

}  // namespace
}  // namespace dp
