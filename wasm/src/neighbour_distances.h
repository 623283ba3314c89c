// Distance from each point of a set to its k-th nearest other point,
//   r_k(p_i) = |p_i − p_(k)|,  p_(1), p_(2), … the other points by increasing distance
// (a point at the same position counts, at distance 0), from a k-d tree (nanoflann).
// The splat baselines' bounding-ball radii (SPEC §7, web/render/splats.js: k = 8).
#pragma once
#include <cstddef>
#include <vector>

namespace dp {

// `points`: x, y, z per point. k is clamped to n − 1; a set of one point gets 0.
std::vector<float> kth_neighbour_distances(const std::vector<float>& points, int k);

}  // namespace dp
