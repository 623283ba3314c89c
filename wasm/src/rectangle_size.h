// Rectangle half-extents of a DP (SPEC §1; paper §IV-A and §IV-B).
#pragma once
#include <Eigen/Core>

#include "differential_point.h"
#include "triangle_mesh.h"

namespace dp {

// §IV-A: with s = sqrt(2·eps − eps²), a = min(delta, s/|ku|), b = min(delta, s/|kv|):
// the osculating circle of curvature k leaves the tangent line by at most eps/|k|.
Eigen::Vector2d error_bound_extents(double ku, double kv, double eps, double delta);

// §IV-B: the smallest rectangle centred on x, axis-aligned in (u, v), holding the midpoint
// of every edge incident to `vertex`, each projected onto the tangent plane along the mean
// of the normals of the edge's faces (orthogonally where that direction is near tangent).
// Beyond the paper, it also holds the centroid of every incident face, projected along the
// face's normal: midpoints and centroids are the corners of the vertex's barycentric cell,
// and those cells tile the mesh, so the union of the rectangles leaves no face uncovered
// (the paper's midpoints alone fall short of a large face's centroid).
Eigen::Vector2d vertex_cell_extents(const TriMesh& mesh, TriMesh::VertexHandle vertex,
                                    const PrincipalFrame& frame);

// A mesh vertex's DP (src: the vertex's index), sized as §IV-B says: the smallest rectangle
// holding both error_bound_extents and vertex_cell_extents, explicit_size where the cell made
// it larger (the file stores it); the vertex's colour where the mesh has colours.
DifferentialPoint mesh_vertex_dp(const TriMesh& mesh, TriMesh::VertexHandle vertex, const PrincipalFrame& frame,
                                 double eps, double delta);

}  // namespace dp
