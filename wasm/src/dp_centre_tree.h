// A k-d tree (nanoflann) over the DP centres, for the coverage queries.
#pragma once
#include <nanoflann.hpp>
#include <vector>

#include "differential_point.h"

namespace dp {

struct DpCentreCloud {
  const std::vector<DifferentialPoint>& dps;
  size_t kdtree_get_point_count() const { return dps.size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return dps[i].x[int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using DpCentreTree = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<double, DpCentreCloud>, DpCentreCloud, 3, size_t>;

}  // namespace dp
