#include "tiled_step.h"

#include <algorithm>
#include <limits>
#include <utility>

#include "dp_centre_tree.h"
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

// Both menders' rule: for each sample (in order), unless a DP taken back already covers it,
// the nearest of `candidates` that covers it (the first of equally near ones). Returns the
// positions in `candidates` taken; counts the samples none covers.
std::vector<size_t> take_back(const std::vector<DifferentialPoint>& candidates,
                              const std::vector<OrientedPoint>& samples, size_t& none_covers) {
  std::vector<size_t> taken;
  if (candidates.empty()) {
    none_covers += samples.size();
    return taken;
  }
  const double radius_sq = cover_radius_sq(candidates);
  const DpCentreCloud cloud{candidates};
  DpCentreTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  std::vector<std::pair<size_t, double>> near;
  for (const OrientedPoint& y : samples) {
    if (std::any_of(taken.begin(), taken.end(), [&](size_t k) { return covers(candidates[k], y); })) continue;
    tree.radiusSearch(y.x.data(), radius_sq, near, nanoflann::SearchParams());
    size_t best = SIZE_MAX;
    double best_sq = std::numeric_limits<double>::infinity();
    for (const auto& n : near) {
      const double d_sq = (candidates[n.first].x - y.x).squaredNorm();
      if ((d_sq < best_sq || (d_sq == best_sq && n.first < best)) && covers(candidates[n.first], y)) {
        best = n.first;
        best_sq = d_sq;
      }
    }
    if (best == SIZE_MAX) ++none_covers;
    else taken.push_back(best);
  }
  return taken;
}

}  // namespace

TileKept stitch_tiles(const TileGrid& grid, double ring, std::vector<TileKept>& kept, const CheckSamples& checks,
                      TiledStepFacts& facts, const BeforeUnion& before_union) {
  facts = TiledStepFacts{};
  // The union: each DP as the tile holding its centre decided. Each tile then keeps only its
  // candidates for mending (the ring DPs it kept that their own tile did not), so the DPs are
  // held about once, not once per copy: a big model's first steps hold millions.
  TileKept out;
  bool mend = false;
  {
    auto own = [&](size_t t, size_t k) { return grid.tile_of(kept[t].dps[k].x) == t; };
    size_t n_own = 0;
    for (size_t t = 0; t < kept.size(); ++t) {
      facts.tiles += !kept[t].ids.empty();
      for (size_t k = 0; k < kept[t].ids.size(); ++k) n_own += own(t, k);
    }
    std::vector<std::pair<uint32_t, std::pair<uint32_t, uint32_t>>> chosen;  // id, (tile, k)
    chosen.reserve(n_own);
    for (size_t t = 0; t < kept.size(); ++t)
      for (size_t k = 0; k < kept[t].ids.size(); ++k)
        if (own(t, k)) chosen.push_back({kept[t].ids[k], {uint32_t(t), uint32_t(k)}});
    std::sort(chosen.begin(), chosen.end());
    mend = facts.tiles > 1 && bool(checks);
    // Room for a few seams' worth of DPs taken back, so that they are merged in place below:
    // a second copy of the union, or room for every candidate, was a big model's peak.
    const size_t room = chosen.size() + chosen.size() / 64 + 64;
    if (before_union) before_union();
    out.ids.reserve(room);
    out.dps.reserve(room);
    for (const auto& [id, at] : chosen) {
      out.ids.push_back(id);
      out.dps.push_back(kept[at.first].dps[at.second]);
    }
    // The candidates, moved to the front of their tile's lists, the rest freed tile by tile
    // (never every tile's candidates copied beside every tile's DPs).
    for (size_t t = 0; t < kept.size(); ++t) {
      if (!mend) {
        kept[t] = TileKept{};
        continue;
      }
      size_t w = 0;
      for (size_t k = 0; k < kept[t].ids.size(); ++k)
        if (!std::binary_search(out.ids.begin(), out.ids.end(), kept[t].ids[k])) {
          kept[t].ids[w] = kept[t].ids[k];
          kept[t].dps[w] = kept[t].dps[k];
          ++w;
        }
      kept[t].ids.resize(w);
      kept[t].dps.resize(w);
      kept[t].ids.shrink_to_fit();
      kept[t].dps.shrink_to_fit();
    }
  }
  if (mend) {
    // Only the uncovered border samples are held: a model's border bands hold millions.
    std::vector<std::vector<OrientedPoint>> uncovered(kept.size());
    {
      const CoverTest test(out.dps);
      for (const OrientedPoint& y : checks([&](const OrientedPoint& y) {
             return near_inner_border(grid, grid.tile_of(y.x), y.x, ring) && !test.covered(y); }))
        uncovered[grid.tile_of(y.x)].push_back(y);
    }
    // Every tile is mended against the union alone, so the order of the tiles does not matter.
    std::vector<std::pair<uint32_t, const DifferentialPoint*>> taken;
    for (size_t t = 0; t < kept.size(); ++t) {
      if (uncovered[t].empty()) continue;
      for (size_t k : take_back(kept[t].dps, uncovered[t], facts.seam_uncovered))
        taken.push_back({kept[t].ids[k], &kept[t].dps[k]});
    }
    // A DP two tiles took back counts once, as the first tile (in tile order) sized it.
    std::stable_sort(taken.begin(), taken.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    taken.erase(std::unique(taken.begin(), taken.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
                taken.end());
    facts.seam_added = taken.size();
    // Merged from the back, in the room reserved above (taken are candidates: never in out).
    size_t i = out.ids.size(), w = out.ids.size() + taken.size(), t = taken.size();
    out.ids.reserve(w);  // more than the room: a copy, once
    out.dps.reserve(w);
    out.ids.resize(w);
    out.dps.resize(w);
    while (t > 0) {
      --w;
      if (i > 0 && out.ids[i - 1] > taken[t - 1].first) {
        --i;
        out.ids[w] = out.ids[i];
        out.dps[w] = out.dps[i];
      } else {
        --t;
        out.ids[w] = taken[t].first;
        out.dps[w] = *taken[t].second;
      }
    }
  }
  std::vector<TileKept>().swap(kept);
  return out;
}

std::vector<uint32_t> mend_holes(const std::vector<DifferentialPoint>& dps, const std::vector<uint32_t>& kept,
                                 const CheckSamples& checks, size_t& mended, size_t& unmended) {
  mended = unmended = 0;
  std::vector<DifferentialPoint> kept_dps = subset(dps, kept);
  std::vector<OrientedPoint> holes;
  {
    const CoverTest test(kept_dps);
    holes = checks([&](const OrientedPoint& y) { return !test.covered(y); });
  }
  if (holes.empty()) return kept;
  std::vector<uint32_t> rest;  // the candidates: the step's DPs it did not keep
  std::vector<DifferentialPoint> rest_dps;
  for (uint32_t i = 0, k = 0; i < dps.size(); ++i) {
    if (k < kept.size() && kept[k] == i) {
      ++k;
      continue;
    }
    rest.push_back(i);
    rest_dps.push_back(dps[i]);
  }
  const std::vector<size_t> taken = take_back(rest_dps, holes, unmended);
  std::vector<uint32_t> out = kept;
  for (size_t r : taken) out.push_back(rest[r]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  mended = out.size() - kept.size();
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
