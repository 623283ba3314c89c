// The initial neighbour sets N(p) of the simplification (paper §IV-C).
#pragma once
#include <cstdint>
#include <vector>

#include "differential_point.h"
#include "triangle_mesh.h"

namespace dp {

// Parametric samples (src = (patch, i, j) on a grid × grid sampling, any order in `dps`):
// the grid neighbours within `ring` steps in i and j — 8 for ring 1, 24 for ring 2 — of the
// same patch (patches are simplified each on its own), kept where they overlap. Symmetric.
std::vector<std::vector<uint32_t>> grid_neighbours(const std::vector<DifferentialPoint>& dps,
                                                   int grid, int ring);

// Mesh vertices (dps[i] is vertex i of `mesh`): the one-ring, kept where it overlaps.
std::vector<std::vector<uint32_t>> mesh_neighbours(const std::vector<DifferentialPoint>& dps,
                                                   const TriMesh& mesh);

// The same for some of the vertices (a tile, dp_tiles.h): dps[k] is vertex vertices[k],
// `vertices` ascending; the one-ring is kept where it is among them and overlaps.
std::vector<std::vector<uint32_t>> mesh_neighbours(const std::vector<DifferentialPoint>& dps,
                                                   const std::vector<uint32_t>& vertices,
                                                   const TriMesh& mesh);

// Any DP set (a level of the hierarchy, dp_hierarchy.h): p and q are neighbours where their
// centres lie within hypot(a_p, b_p) + hypot(a_q, b_q) of each other (no closer pair of
// rectangles can miss), their normals face the same side (n_p·n_q > 0: the two sides of a
// thin part never stand in for each other) and Overlaps(p, q), whatever patch each comes
// from: at the hierarchy's later steps a patch's border DPs may stand in for its
// neighbour's (each step mends its holes against the dense samples, so a gap between patches
// is taken back). Kept within one patch, every patch kept DPs along its borders at every
// level: the teapot stopped at three levels, its coarsest 39% of its finest. Symmetric, each
// list ascending.
std::vector<std::vector<uint32_t>> overlap_neighbours(const std::vector<DifferentialPoint>& dps);

}  // namespace dp
