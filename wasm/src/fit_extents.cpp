#include "fit_extents.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dp_centre_tree.h"
#include "dp_normal_field.h"

namespace dp {

namespace {

constexpr size_t kNearest = 8;  // candidates tried before a search of the full radius
constexpr size_t kNone = std::numeric_limits<size_t>::max();
constexpr int kRepairRounds = 4;
// Pieces count as discs of twice their radius: the radius is first-order, and rendering
// sees the rectangles from the eye, not along their normals. Measured on the rendered
// simplified bunny: 1.5 left 12 background pixels inside the silhouette, 2.0 leaves 1 on
// its border (and the unsimplified teapot none).
constexpr double kRadiusSafety = 2.0;

// How deep y lies in r_p: 0 at the centre, 1 on the border.
double depth_in(const DifferentialPoint& p, const Vec3& y) {
  const Vec3 d = y - p.x;
  return std::max(std::abs(d.dot(p.frame.u)) / p.a, std::abs(d.dot(p.frame.v)) / p.b);
}

// What r_p needs to hold the disc of piece y: the interval [s1 − r_y, s1 + r_y] along u
// and [s2 − r_y, s2 + r_y] along v, and for the depth test max(a, b) >= (|(y − x_p)·n_p|
// + r_y·sin θ) / depth, θ the angle between the normals (the tilted disc leaves τ_p by
// that much at most).
struct Need {
  Eigen::Vector2d lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
  double depth = 0.0;
  void add(const Need& o) {
    lo = lo.cwiseMin(o.lo);
    hi = hi.cwiseMax(o.hi);
    depth = std::max(depth, o.depth);
  }
};

Need disc_need(const DifferentialPoint& p, const OrientedPoint& y, double depth) {
  const Vec3 d = y.x - p.x;
  const double r = kRadiusSafety * y.r;
  const double sin_tilt = std::sqrt(std::max(0.0, 1.0 - std::pow(y.n.dot(p.frame.n), 2)));
  const Eigen::Vector2d s(d.dot(p.frame.u), d.dot(p.frame.v));
  Need need;
  need.lo = s.array() - r;
  need.hi = s.array() + r;
  need.depth = (std::abs(d.dot(p.frame.n)) + r * sin_tilt) / depth;
  return need;
}

bool holds_disc(const DifferentialPoint& p, const OrientedPoint& y, double depth) {
  if (!(y.n.dot(p.frame.n) > 0.0)) return false;
  const Need need = disc_need(p, y, depth);
  const Eigen::Vector2d half(p.a, p.b);
  return (need.lo.array() >= -half.array()).all() && (need.hi.array() <= half.array()).all() &&
         need.depth <= std::max(p.a, p.b);
}

// The nanoflann result set of a radius search that keeps the deepest cover.
class DeepestCover {
 public:
  DeepestCover(const std::vector<DifferentialPoint>& dps, const OrientedPoint& y, double depth,
               double radius_sq)
      : dps_(dps), y_(y), depth_(depth), radius_sq_(radius_sq) {}
  void consider(size_t i) {
    if (!covers(dps_[i], y_, depth_)) return;
    const double t = depth_in(dps_[i], y_.x);
    if (t < best_depth_) { best_depth_ = t; best_ = i; }
  }
  size_t best() const { return best_; }
  double worstDist() const { return radius_sq_; }
  bool full() const { return true; }
  bool addPoint(double, size_t i) {
    consider(i);
    return true;
  }

 private:
  const std::vector<DifferentialPoint>& dps_;
  const OrientedPoint& y_;
  double depth_, radius_sq_;
  size_t best_ = kNone;
  double best_depth_ = INFINITY;
};

// The DP centres (those of the bounds and of the fitted DPs are the same).
class FitIndex {
 public:
  FitIndex(const std::vector<DifferentialPoint>& bounds, double depth)
      : bounds_(bounds), cloud_{bounds}, tree_(3, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(16)),
        radius_sq_(cover_radius_sq(bounds, depth)), depth_(depth) {
    tree_.buildIndex();
  }

  // Piece y's deepest cover among the bounds, or kNone.
  size_t deepest_cover(const OrientedPoint& y) const {
    DeepestCover search(bounds_, y, depth_, radius_sq_);
    for (size_t i : nearest(y)) search.consider(i);
    if (search.best() == kNone) tree_.findNeighbors(search, y.x.data(), {});
    return search.best();
  }

  // Whether one of the DPs nearest to y holds its whole disc.
  bool disc_held(const std::vector<DifferentialPoint>& dps, const OrientedPoint& y) const {
    for (size_t i : nearest(y))
      if (holds_disc(dps[i], y, depth_)) return true;
    return false;
  }

 private:
  struct Nearest {
    std::array<size_t, kNearest> index;
    size_t found;
    const size_t* begin() const { return index.data(); }
    const size_t* end() const { return index.data() + found; }
  };
  Nearest nearest(const OrientedPoint& y) const {
    Nearest out;
    std::array<double, kNearest> dist_sq;
    out.found = tree_.knnSearch(y.x.data(), kNearest, out.index.data(), dist_sq.data());
    return out;
  }

  const std::vector<DifferentialPoint>& bounds_;
  DpCentreCloud cloud_;
  DpCentreTree tree_;
  double radius_sq_, depth_;
};

// The smallest rectangle within the bound that holds `need`'s intervals, per axis
// [lo, hi] ∩ [−a, a] of the bound; then the sides grow back within the bound, the one
// with more room first, until the depth test holds (it held at the full size). Where the
// intervals are off-centre (a DP on an open border covers one side only), the DP moves to
// their centre (c1, c2) on its own osculating quadric, so that its rectangle stays on the
// surface instead of reaching over the border:
//   x' = x + c1·u + c2·v + ½(ku·c1² + kv·c2²)·n,   n' = N_p(c1, c2) (SPEC §2),
// u' = u made orthogonal to n', v' = n' × u', curvatures kept (second order in c).
void apply_need(const DifferentialPoint& bound, const Need& need, DifferentialPoint& p) {
  const Eigen::Vector2d limit(bound.a, bound.b);
  Eigen::Vector2d lo = need.lo.cwiseMax(-limit).cwiseMin(limit), hi = need.hi.cwiseMin(limit).cwiseMax(lo);
  auto half = [&](int k) { return 0.5 * (hi[k] - lo[k]); };
  // Grows axis k about its centre within the bound until it reaches `to`.
  auto grow = [&](int k, double to) {
    const double extra = std::max(0.0, to - half(k));
    lo[k] = std::max(-limit[k], lo[k] - extra);
    hi[k] = std::min(limit[k], hi[k] + extra);
    if (half(k) < to) {  // one side met the bound: the other takes the rest
      lo[k] = std::max(-limit[k], hi[k] - 2.0 * to);
      hi[k] = std::min(limit[k], lo[k] + 2.0 * to);
    }
  };
  const int first = limit[0] - half(0) >= limit[1] - half(1) ? 0 : 1;
  if (std::max(half(0), half(1)) < need.depth) grow(first, need.depth);
  if (std::max(half(0), half(1)) < need.depth) grow(1 - first, need.depth);

  const Eigen::Vector2d c = 0.5 * (lo + hi);
  p = bound;
  p.a = half(0);
  p.b = half(1);
  p.explicit_size = bound.explicit_size || p.a < bound.a || p.b < bound.b;
  if (c.isZero()) return;
  const PrincipalFrame& f = bound.frame;
  p.x = bound.x + c[0] * f.u + c[1] * f.v + 0.5 * (f.ku * c[0] * c[0] + f.kv * c[1] * c[1]) * f.n;
  p.frame.n = normal_field(f, c[0], c[1]);
  p.frame.u = (f.u - f.u.dot(p.frame.n) * p.frame.n).normalized();
  p.frame.v = p.frame.n.cross(p.frame.u);
}

}  // namespace

FitReport fit_extents(std::vector<DifferentialPoint>& dps, const std::vector<OrientedPoint>& pieces,
                      const std::vector<OrientedPoint>& check, double depth) {
  FitReport report;
  report.pieces = pieces.size();
  report.used.assign(dps.size(), false);
  if (dps.empty()) {
    report.uncovered = pieces.size();
    return report;
  }
  const std::vector<DifferentialPoint> bounds = dps;
  const FitIndex index(bounds, depth);
  std::vector<Need> need(dps.size());
  // Hands each piece to its deepest cover; returns how many no bound covers.
  auto assign = [&](const std::vector<OrientedPoint>& to_assign) {
    size_t uncovered = 0;
    for (const OrientedPoint& y : to_assign) {
      const size_t i = index.deepest_cover(y);
      if (i == kNone) {
        ++uncovered;
        continue;
      }
      need[i].add(disc_need(bounds[i], y, depth));
      report.used[i] = true;
    }
    return uncovered;
  };
  // A DP that holds no piece covers nothing the others need: it stays empty.
  auto apply = [&] {
    for (size_t i = 0; i < dps.size(); ++i) {
      if (report.used[i]) {
        apply_need(bounds[i], need[i], dps[i]);
      } else {
        dps[i].a = dps[i].b = 0.0;
        dps[i].explicit_size = true;
      }
    }
  };
  report.uncovered = assign(pieces);
  apply();
  // Where a piece's disc overran its DP's bound, the DP that covered the spot before may
  // have shrunk away from it: check samples whose disc no nearby DP holds any more go to
  // their deepest cover too, for a few rounds or until no round helps.
  // Rectangles only grow from here on, so a disc once held stays held: each round looks
  // again only at the samples the last one handed out.
  std::vector<OrientedPoint> lost = check;
  for (int round = 0; round < kRepairRounds; ++round) {
    std::vector<OrientedPoint> still;
    for (const OrientedPoint& y : lost)
      if (!index.disc_held(dps, y)) still.push_back(y);
    if (still.empty() || (round > 0 && still.size() >= lost.size())) break;
    lost.swap(still);
    report.repaired += lost.size();
    assign(lost);
    apply();
  }
  // What the rounds could not mend (a coarse level's wide rectangle, moved to the centre of
  // its pieces on its quadric, can tilt away from them all): a check sample no fitted DP
  // covers, though a bound did, gives that bound's DP its rectangle back, so the fit never
  // opens a hole (an open border's overrun, a disc not held, is no hole).
  std::vector<size_t> restore;
  {
    const CoverTest test(dps);
    for (const OrientedPoint& y : check)
      if (!test.covered(y))
        if (const size_t i = index.deepest_cover(y); i != kNone) restore.push_back(i);
  }
  std::sort(restore.begin(), restore.end());
  restore.erase(std::unique(restore.begin(), restore.end()), restore.end());
  for (size_t i : restore) {
    dps[i] = bounds[i];
    report.used[i] = true;
  }
  for (size_t i = 0; i < dps.size(); ++i) report.unused += !report.used[i];
  return report;
}

}  // namespace dp
