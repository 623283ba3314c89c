#include "fit_extents.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dp_centre_tree.h"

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

// What r_p needs to hold the disc of piece y: half-extents |s1| + r_y and |s2| + r_y, and
// for the depth test max(a, b) >= (|(y − x_p)·n_p| + r_y·sin θ) / depth, θ the angle
// between the normals (the tilted disc leaves τ_p by that much at most).
Eigen::Vector3d disc_need(const DifferentialPoint& p, const OrientedPoint& y, double depth) {
  const Vec3 d = y.x - p.x;
  const double r = kRadiusSafety * y.r;
  const double sin_tilt = std::sqrt(std::max(0.0, 1.0 - std::pow(y.n.dot(p.frame.n), 2)));
  return {std::abs(d.dot(p.frame.u)) + r, std::abs(d.dot(p.frame.v)) + r,
          (std::abs(d.dot(p.frame.n)) + r * sin_tilt) / depth};
}

bool holds_disc(const DifferentialPoint& p, const OrientedPoint& y, double depth) {
  if (!(y.n.dot(p.frame.n) > 0.0)) return false;
  const Eigen::Vector3d need = disc_need(p, y, depth);
  return need[0] <= p.a && need[1] <= p.b && need[2] <= std::max(p.a, p.b);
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

// The smallest rectangle within the bound that meets `need`; then the sides grow back,
// the one with more room first, until the depth test holds (it held at the full size).
void apply_need(const DifferentialPoint& bound, const Eigen::Vector3d& need, DifferentialPoint& p) {
  double a = std::min(bound.a, need[0]), b = std::min(bound.b, need[1]);
  const bool a_first = bound.a - a >= bound.b - b;
  double& first = a_first ? a : b;
  double& second = a_first ? b : a;
  if (std::max(a, b) < need[2]) first = std::min(a_first ? bound.a : bound.b, std::max(first, need[2]));
  if (std::max(a, b) < need[2]) second = std::min(a_first ? bound.b : bound.a, std::max(second, need[2]));
  p.a = a;
  p.b = b;
  p.explicit_size = bound.explicit_size || a < bound.a || b < bound.b;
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
  std::vector<Eigen::Vector3d> need(dps.size(), Eigen::Vector3d::Zero());
  // Hands each piece to its deepest cover; returns how many no bound covers.
  auto assign = [&](const std::vector<OrientedPoint>& to_assign) {
    size_t uncovered = 0;
    for (const OrientedPoint& y : to_assign) {
      const size_t i = index.deepest_cover(y);
      if (i == kNone) {
        ++uncovered;
        continue;
      }
      need[i] = need[i].cwiseMax(disc_need(bounds[i], y, depth));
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
  for (size_t i = 0; i < dps.size(); ++i) report.unused += !report.used[i];
  return report;
}

}  // namespace dp
