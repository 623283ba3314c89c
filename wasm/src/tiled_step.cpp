#include "tiled_step.h"

#include <algorithm>
#include <iterator>
#include <limits>
#include <utility>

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

// Mends one tile's border: for each uncovered sample (in order), unless a DP taken back
// already covers it, the nearest of `candidates` (its tile's kept DPs that the union lacks)
// that covers it. Returns the positions in `candidates` taken; counts the samples none covers.
std::vector<size_t> mend_tile(const std::vector<const DifferentialPoint*>& candidates,
                              const std::vector<OrientedPoint>& uncovered, size_t& still_uncovered) {
  std::vector<size_t> taken;
  for (const OrientedPoint& y : uncovered) {
    if (std::any_of(taken.begin(), taken.end(), [&](size_t k) { return covers(*candidates[k], y); })) continue;
    size_t best = SIZE_MAX;
    double best_sq = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < candidates.size(); ++k) {
      const double d_sq = (candidates[k]->x - y.x).squaredNorm();
      if (d_sq < best_sq && covers(*candidates[k], y)) {
        best = k;
        best_sq = d_sq;
      }
    }
    if (best == SIZE_MAX) ++still_uncovered;
    else taken.push_back(best);
  }
  return taken;
}

}  // namespace

TileKept stitch_tiles(const TileGrid& grid, double ring, std::vector<TileKept>& kept, const CheckSamples& checks,
                      TiledStepFacts& facts) {
  // The union: each DP as the tile holding its centre decided.
  std::vector<std::pair<uint32_t, const DifferentialPoint*>> chosen;
  size_t busy = 0;
  for (size_t t = 0; t < kept.size(); ++t) {
    busy += !kept[t].ids.empty();
    for (size_t k = 0; k < kept[t].ids.size(); ++k)
      if (grid.tile_of(kept[t].dps[k].x) == t) chosen.push_back({kept[t].ids[k], &kept[t].dps[k]});
  }
  std::sort(chosen.begin(), chosen.end());
  const auto in_union = [&](uint32_t id) {
    const auto it = std::lower_bound(chosen.begin(), chosen.end(), std::make_pair(id, (const DifferentialPoint*)nullptr));
    return it != chosen.end() && it->first == id;
  };
  facts = TiledStepFacts{};
  facts.tiles = busy;
  std::vector<std::pair<uint32_t, const DifferentialPoint*>> taken;
  if (busy > 1 && checks) {
    std::vector<DifferentialPoint> union_dps;
    union_dps.reserve(chosen.size());
    for (const auto& c : chosen) union_dps.push_back(*c.second);
    // Only the uncovered border samples are held: a model's border bands hold millions.
    const CoverTest test(union_dps);
    std::vector<std::vector<OrientedPoint>> uncovered(kept.size());
    for (const OrientedPoint& y : checks([&](const OrientedPoint& y) {
           return near_inner_border(grid, grid.tile_of(y.x), y.x, ring) && !test.covered(y); }))
      uncovered[grid.tile_of(y.x)].push_back(y);
    // Every tile is mended against the union alone, so the order of the tiles does not matter.
    for (size_t t = 0; t < kept.size(); ++t) {
      if (uncovered[t].empty()) continue;
      std::vector<uint32_t> ids;
      std::vector<const DifferentialPoint*> candidates;
      for (size_t k = 0; k < kept[t].ids.size(); ++k)
        if (!in_union(kept[t].ids[k])) {
          ids.push_back(kept[t].ids[k]);
          candidates.push_back(&kept[t].dps[k]);
        }
      for (size_t k : mend_tile(candidates, uncovered[t], facts.seam_uncovered)) taken.push_back({ids[k], candidates[k]});
    }
    // A DP two tiles took back counts once, as the first tile (in tile order) sized it.
    std::stable_sort(taken.begin(), taken.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    taken.erase(std::unique(taken.begin(), taken.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
                taken.end());
    facts.seam_added = taken.size();
  }
  std::vector<std::pair<uint32_t, const DifferentialPoint*>> all;
  all.reserve(chosen.size() + taken.size());
  std::merge(chosen.begin(), chosen.end(), taken.begin(), taken.end(), std::back_inserter(all),
             [](const auto& a, const auto& b) { return a.first < b.first; });
  TileKept out;
  out.ids.reserve(all.size());
  out.dps.reserve(all.size());
  for (const auto& a : all) {
    out.ids.push_back(a.first);
    out.dps.push_back(*a.second);
  }
  std::vector<TileKept>().swap(kept);
  return out;
}

std::vector<uint32_t> tiled_step(const std::vector<DifferentialPoint>& dps, const TileGrid& grid, double ring,
                                 const TileSimplify& simplify_tile, const CheckSamples& checks,
                                 int workers, const std::function<void(size_t done, size_t total)>& progress,
                                 TiledStepFacts* facts) {
  std::vector<std::vector<uint32_t>> members = tile_members(grid, dps, ring);
  std::vector<size_t> busy;  // the tiles with DPs
  for (size_t t = 0; t < members.size(); ++t)
    if (!members[t].empty()) busy.push_back(t);
  std::vector<TileKept> kept(members.size());
  run_jobs(busy.size(), workers, [&](size_t job) {
    const size_t t = busy[job];
    std::vector<uint32_t>& ids = members[t];
    for (uint32_t k : simplify_tile(subset(dps, ids), ids)) {
      kept[t].ids.push_back(ids[k]);
      kept[t].dps.push_back(dps[ids[k]]);
    }
    std::vector<uint32_t>().swap(ids);  // the tile's state goes as soon as it is done
  }, progress);
  TiledStepFacts local_facts;
  TileKept out = stitch_tiles(grid, ring, kept, checks, local_facts);
  if (facts) *facts = local_facts;
  return out.ids;
}

}  // namespace dp
