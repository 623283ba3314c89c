#include "tiled_step.h"

#include <algorithm>
#include <limits>

#include "tile_pool.h"

namespace dp {

namespace {

std::vector<DifferentialPoint> subset(const std::vector<DifferentialPoint>& dps, const std::vector<uint32_t>& ids) {
  std::vector<DifferentialPoint> out;
  out.reserve(ids.size());
  for (uint32_t i : ids) out.push_back(dps[i]);
  return out;
}

// Whether x lies within `ring` of a face of its tile's cube that another tile lies beyond.
bool near_inner_border(const TileGrid& grid, size_t tile, const Vec3& x, double ring) {
  const Vec3 lo = grid.box_min(tile), hi = grid.box_max(tile);
  const int64_t at[3] = {int64_t(tile) % grid.cells[0], int64_t(tile) / grid.cells[0] % grid.cells[1],
                         int64_t(tile) / (grid.cells[0] * grid.cells[1])};
  for (int a = 0; a < 3; ++a) {
    if (at[a] > 0 && x[a] - lo[a] < ring) return true;
    if (at[a] + 1 < grid.cells[a] && hi[a] - x[a] < ring) return true;
  }
  return false;
}

// Mends one tile's border: for each uncovered sample (in order), unless a DP taken
// back already covers it, the nearest of `candidates` (its tile's kept DPs that the union
// lacks) that covers it. Returns the indices taken; counts the samples none covers.
std::vector<uint32_t> mend_tile(const std::vector<DifferentialPoint>& dps, const std::vector<uint32_t>& candidates,
                                const std::vector<OrientedPoint>& uncovered, size_t& still_uncovered) {
  std::vector<uint32_t> taken;
  for (const OrientedPoint& y : uncovered) {
    if (std::any_of(taken.begin(), taken.end(), [&](uint32_t i) { return covers(dps[i], y); })) continue;
    uint32_t best = UINT32_MAX;
    double best_sq = std::numeric_limits<double>::infinity();
    for (uint32_t i : candidates) {
      const double d_sq = (dps[i].x - y.x).squaredNorm();
      if (d_sq < best_sq && covers(dps[i], y)) {
        best = i;
        best_sq = d_sq;
      }
    }
    if (best == UINT32_MAX) ++still_uncovered;
    else taken.push_back(best);
  }
  return taken;
}

}  // namespace

std::vector<uint32_t> tiled_step(const std::vector<DifferentialPoint>& dps, const TileGrid& grid, double ring,
                                 const TileSimplify& simplify_tile, const CheckSamples& checks,
                                 int workers, const std::function<void(size_t done, size_t total)>& progress,
                                 TiledStepFacts* facts) {
  std::vector<std::vector<uint32_t>> members = tile_members(grid, dps, ring);
  std::vector<size_t> busy;  // the tiles with DPs
  for (size_t t = 0; t < members.size(); ++t)
    if (!members[t].empty()) busy.push_back(t);
  std::vector<std::vector<uint32_t>> kept(members.size());
  run_jobs(busy.size(), workers, [&](size_t job) {
    const size_t t = busy[job];
    std::vector<uint32_t>& ids = members[t];
    const std::vector<uint32_t> local = simplify_tile(subset(dps, ids), ids);
    for (uint32_t k : local) kept[t].push_back(ids[k]);
    std::vector<uint32_t>().swap(ids);  // the tile's state goes as soon as it is done
  }, progress);

  // The union: each DP as the tile holding its centre decided.
  std::vector<char> keep(dps.size(), 0);
  for (size_t t : busy)
    for (uint32_t i : kept[t])
      if (grid.tile_of(dps[i].x) == t) keep[i] = 1;
  TiledStepFacts local_facts;
  local_facts.tiles = busy.size();
  if (busy.size() > 1 && checks) {
    const std::vector<OrientedPoint> border =
        checks([&](const Vec3& x) { return near_inner_border(grid, grid.tile_of(x), x, ring); });
    std::vector<uint32_t> in_union;
    for (uint32_t i = 0; i < dps.size(); ++i)
      if (keep[i]) in_union.push_back(i);
    std::vector<std::vector<OrientedPoint>> uncovered(members.size());
    for (size_t k : uncovered_samples(subset(dps, in_union), border))
      uncovered[grid.tile_of(border[k].x)].push_back(border[k]);
    // Every tile is mended against the union alone, so the order of the tiles does not matter.
    std::vector<uint32_t> taken;
    for (size_t t : busy) {
      if (uncovered[t].empty()) continue;
      std::vector<uint32_t> candidates;
      for (uint32_t i : kept[t])
        if (!keep[i]) candidates.push_back(i);
      const std::vector<uint32_t> more = mend_tile(dps, candidates, uncovered[t], local_facts.seam_uncovered);
      taken.insert(taken.end(), more.begin(), more.end());
    }
    for (uint32_t i : taken)
      if (!keep[i]) {
        keep[i] = 1;
        ++local_facts.seam_added;
      }
  }
  if (facts) *facts = local_facts;
  std::vector<uint32_t> out;
  for (uint32_t i = 0; i < dps.size(); ++i)
    if (keep[i]) out.push_back(i);
  return out;
}

}  // namespace dp
