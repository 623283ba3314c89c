#include "neighbour_distances.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>

namespace dp {
namespace {

// Coordinates read as doubles, so each squared distance is (dx² + dy²) + dz² in double
// precision from the float inputs.
struct FloatCloud {
  const std::vector<float>& xyz;
  size_t kdtree_get_point_count() const { return xyz.size() / 3; }
  double kdtree_get_pt(size_t i, size_t dim) const { return xyz[3 * i + dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using FloatCloudTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, FloatCloud>, FloatCloud, 3, size_t>;

}  // namespace

std::vector<float> kth_neighbour_distances(const std::vector<float>& points, int k) {
  const size_t n = points.size() / 3;
  std::vector<float> out(n, 0.f);
  if (n <= 1 || k < 1) return out;
  // The query point finds itself (or a twin) at distance 0: ask for one more.
  const size_t want = std::min(size_t(k), n - 1) + 1;
  const FloatCloud cloud{points};
  FloatCloudTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  std::vector<size_t> found(want);
  std::vector<double> d2(want);
  for (size_t i = 0; i < n; ++i) {
    const double q[3] = {points[3 * i], points[3 * i + 1], points[3 * i + 2]};
    const size_t got = tree.knnSearch(q, want, found.data(), d2.data());
    out[i] = float(std::sqrt(d2[got - 1]));
  }
  return out;
}

}  // namespace dp
