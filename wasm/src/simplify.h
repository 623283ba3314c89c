// Greedy simplification of a DP set (paper §IV-C, "Simplification()").
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "differential_point.h"
#include "triangle_mesh.h"

namespace dp {

// Every rectangle is scaled down for simplification and rendered at full size (paper
// §IV-C): the segment test of enclosed() cannot see gaps between its segments, the margin of
// each kept rectangle closes them. The paper's 15% still leaves slivers here where four
// rectangles meet (teapot at grid 70: 4 dense samples uncovered, fandisk 1); 20% opens none on
// the teapot (grids 30 to 100), bunny, igea, fandisk and spot, and keeps about as many DPs
// (teapot 21,587 against 22,445).
inline constexpr double kSimplifyShrink = 0.20;

// A teapot patch at grid 70 is 4,900 DPs (a 3 MB matrix); 8,192 DPs make 8 MB.
inline constexpr size_t kPairMatrixLimit = 8192;

// Called with (DPs popped so far, all DPs) every few thousand pops and once at the end.
using SimplifyProgress = std::function<void(size_t done, size_t total)>;

// The DPs with a, b scaled by 1 − shrink.
std::vector<DifferentialPoint> shrink_rectangles(const std::vector<DifferentialPoint>& dps,
                                                 double shrink);

// The greedy loop on rectangles as given. Pops DPs most redundant first (eq. 6, a max-heap
// with key updates; equal keys pop the lower index first). An enclosed DP is deleted: it
// leaves its neighbours' sets, every pair of its neighbours that overlaps becomes neighbours
// (eq. 5) and their R is updated. Any other DP is kept and stays in its neighbours' sets; a
// DP without neighbours has R = 0 and is kept. `neighbours` must be symmetric, as
// grid_neighbours and mesh_neighbours make it. Returns the kept indices, ascending.
// Components of the neighbour graph up to pair_matrix_limit DPs remember the pairs eq. 5 has
// looked at in a bit matrix (n²/8 bytes), larger ones in lists; the result is the same.
std::vector<uint32_t> simplify(const std::vector<DifferentialPoint>& dps,
                               std::vector<std::vector<uint32_t>> neighbours,
                               const SimplifyProgress& progress = {},
                               size_t pair_matrix_limit = kPairMatrixLimit);

// Shrink, initial N(p), simplify. Parametric: grid_neighbours within `ring` (1: 8, 2: 24),
// each patch on its own.
std::vector<uint32_t> simplify_parametric(const std::vector<DifferentialPoint>& dps, int grid,
                                          int ring = 1, double shrink = kSimplifyShrink,
                                          const SimplifyProgress& progress = {});

// Mesh (dps[i] is vertex i of `mesh`): N(p) from the one-ring.
std::vector<uint32_t> simplify_mesh(const std::vector<DifferentialPoint>& dps, const TriMesh& mesh,
                                    double shrink = kSimplifyShrink,
                                    const SimplifyProgress& progress = {});

// The same for some of its vertices (a tile): dps[k] is vertex vertices[k], ascending.
std::vector<uint32_t> simplify_mesh(const std::vector<DifferentialPoint>& dps, const std::vector<uint32_t>& vertices,
                                    const TriMesh& mesh, double shrink = kSimplifyShrink);

}  // namespace dp
