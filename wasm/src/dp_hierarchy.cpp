#include "dp_hierarchy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nanoflann.hpp>

#include "dp_neighbours.h"
#include "rectangle_size.h"
#include "simplify.h"

namespace dp {

namespace {

constexpr size_t kSpacingSample = 4096;
// Step 0's delta in median sample spacings, at least (start_doublings).
constexpr double kStartSpacings = 1.0;

struct PointCloud {
  const std::vector<Vec3>& points;
  size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return points[i][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using PointTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>,
                                                      PointCloud, 3, size_t>;

double median(std::vector<double> xs) {
  std::nth_element(xs.begin(), xs.begin() + xs.size() / 2, xs.end());
  return xs[xs.size() / 2];
}

// Two of the largest reaches hypot(a, b) an error-bound rectangle has (a, b <= delta).
constexpr double kRingReaches = 2.0;

// The DPs at `kept` (ascending).
std::vector<DifferentialPoint> subset(const std::vector<DifferentialPoint>& dps, const std::vector<uint32_t>& kept) {
  std::vector<DifferentialPoint> out;
  out.reserve(kept.size());
  for (uint32_t k : kept) out.push_back(dps[k]);
  return out;
}

void bounding_box(const std::vector<DifferentialPoint>& dps, Vec3& lo, Vec3& hi) {
  lo = Vec3::Constant(INFINITY);
  hi = Vec3::Constant(-INFINITY);
  for (const DifferentialPoint& d : dps) {
    lo = lo.cwiseMin(d.x);
    hi = hi.cwiseMax(d.x);
  }
}

}  // namespace

// A surface sampled at density 1/h² has, in a random subsample of m of its n points, a median
// nearest-neighbour distance of sqrt(ln 2 / π) · h · sqrt(n / m) (Poisson points in the
// plane): so h follows from m points alone, in O(m log m) rather than a tree over all n.
double median_spacing(const std::vector<Vec3>& points) {
  return median_spacing(points.size(), [&](size_t i) { return points[i]; });
}

double median_spacing(size_t n_points, const std::function<Vec3(size_t)>& point) {
  if (n_points < 2) return 0.0;
  std::vector<Vec3> sample;
  if (n_points <= kSpacingSample) {
    for (size_t i = 0; i < n_points; ++i) sample.push_back(point(i));
  } else {
    // A fixed pseudo-random pick (64-bit LCG): a stride could follow a grid's rows.
    uint64_t state = 0x9E3779B97F4A7C15ull;
    sample.reserve(kSpacingSample);
    for (size_t k = 0; k < kSpacingSample; ++k) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      sample.push_back(point(size_t((state >> 11) % n_points)));
    }
  }
  const PointCloud cloud{sample};
  PointTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  std::vector<double> nearest;
  nearest.reserve(sample.size());
  for (const Vec3& p : sample) {
    size_t index[2];
    double dist_sq[2];
    nanoflann::KNNResultSet<double, size_t> result(2);
    result.init(index, dist_sq);
    tree.findNeighbors(result, p.data(), {});
    if (result.size() == 2 && dist_sq[1] > 0.0) nearest.push_back(std::sqrt(dist_sq[1]));
  }
  if (nearest.empty()) return 0.0;
  const double m = double(sample.size()), n = double(n_points);
  const double scale = n_points <= kSpacingSample ? 1.0 : std::sqrt(m / n) / std::sqrt(std::log(2.0) / M_PI);
  return median(std::move(nearest)) * scale;
}

int start_doublings(double delta, double spacing) {
  if (!(spacing > 0.0) || !(delta > kStartSpacings * spacing)) return 0;
  return int(std::floor(std::log2(delta / (kStartSpacings * spacing))));
}

double level_eps(double eps, int level) { return std::min(1.0, std::ldexp(eps, 2 * level)); }

void grow_rectangles(std::vector<DifferentialPoint>& dps, double eps, double grow_eps, double delta) {
  for (DifferentialPoint& d : dps) {
    const Eigen::Vector2d grown = error_bound_extents(d.frame.ku, d.frame.kv, grow_eps, delta);
    const Eigen::Vector2d bound = grow_eps == eps ? grown : error_bound_extents(d.frame.ku, d.frame.kv, eps, delta);
    d.a = std::max(d.a, grown[0]);
    d.b = std::max(d.b, grown[1]);
    d.explicit_size = d.a > bound[0] || d.b > bound[1];
  }
}

std::vector<uint32_t> simplify_level(const std::vector<DifferentialPoint>& dps, double shrink) {
  const std::vector<DifferentialPoint> small = shrink_rectangles(dps, shrink);
  return simplify(small, overlap_neighbours(small));
}

double tile_ring(double delta) { return kRingReaches * std::sqrt(2.0) * delta; }

std::vector<DpLevel> build_hierarchy(
    std::vector<DifferentialPoint> dps, double eps, double delta, int start, int levels,
    const TileSimplify& first_step, double shrink, const TileOptions& tiles, const CheckSamples& checks,
    const LevelProgress& progress, std::vector<HierarchyStep>* steps) {
  using Clock = std::chrono::steady_clock;
  const TileSimplify later_step = [shrink](const std::vector<DifferentialPoint>& part, const std::vector<uint32_t>&) {
    return simplify_level(part, shrink);
  };
  std::vector<DpLevel> out;
  const bool automatic = levels <= 0;
  const size_t total = size_t(start) + size_t(automatic ? kMaxLevels : levels), first_dps = dps.size();
  for (size_t step = 0; step < total; ++step) {
    const auto t0 = Clock::now();
    DpLevel level;
    const int k = int(step) - start;  // the level, negative below delta
    level.delta = std::ldexp(delta, k);
    if (step > 0) grow_rectangles(dps, eps, level_eps(eps, std::max(k, 0)), level.delta);
    HierarchyStep facts;
    facts.delta = level.delta;
    facts.tile_size = tiles.size > 0.0 ? step_tile_size(tiles.size, first_dps, dps.size(), tile_ring(level.delta)) : 0.0;
    Vec3 lo, hi;
    bounding_box(dps, lo, hi);
    const TileGrid grid = tile_grid(lo, hi, facts.tile_size);
    const auto tile_progress = [&](size_t done, size_t n) { if (progress) progress(step, total, done, n); };
    if (step == 0 && !first_step) {
      level.dps = dps;  // step 0 was built by the caller
    } else {
      std::vector<uint32_t> kept = tiled_step(dps, grid, tile_ring(level.delta), step == 0 ? first_step : later_step,
                                              checks, tiles.workers, tile_progress, &facts.tiles);
      if (checks)  // every step: a hole left below delta would stay in every level above it
        kept = mend_holes(dps, kept, checks, facts.tiles.holes_mended, facts.tiles.holes_unmended);
      level.dps = subset(dps, kept);
      dps = level.dps;
    }
    facts.dps = level.dps.size();
    facts.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (steps) steps->push_back(facts);
    if (k < 0) continue;
    if (automatic && k > 0 && double(level.dps.size()) > kStalledShare * double(out.back().dps.size())) break;
    out.push_back(std::move(level));
    if (automatic && k > 0 && double(out.back().dps.size()) * kCoarsestShare <= double(out.front().dps.size())) break;
  }
  return out;
}

}  // namespace dp
