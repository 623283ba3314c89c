#include "rectangle_size.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

// The circle of curvature k leaves its tangent by d at offset w with |k|·d = 1 − sqrt(1 − k²w²):
// at the returned half-width that deviation is exactly eps.
TEST(RectangleSize, ErrorBoundMeetsEpsOnTheOsculatingCircle) {
  const double eps = 0.05, delta = 10.0;
  for (double k : {0.3, 1.0, -2.0, 17.0}) {
    const Eigen::Vector2d ab = dp::error_bound_extents(k, k / 2, eps, delta);
    const double w = ab[0];
    EXPECT_NEAR(1.0 - std::sqrt(1.0 - k * k * w * w), eps, 1e-12) << k;
    EXPECT_NEAR(ab[1], 2.0 * w, 1e-12);
  }
}

TEST(RectangleSize, DeltaClampsFlatDirections) {
  const Eigen::Vector2d flat = dp::error_bound_extents(0.0, 0.0, 0.1, 0.25);
  EXPECT_EQ(flat[0], 0.25);
  EXPECT_EQ(flat[1], 0.25);
  const Eigen::Vector2d cylinder = dp::error_bound_extents(100.0, 0.0, 0.1, 0.25);
  EXPECT_NEAR(cylinder[0], std::sqrt(0.2 - 0.01) / 100.0, 1e-15);
  EXPECT_EQ(cylinder[1], 0.25);
}

TEST(RectangleSize, EdgeMidpointsOfAFlatFan) {
  // A flat square fan around the origin: the midpoints sit at ±0.5 on both axes.
  dp::TriMesh mesh;
  mesh.request_face_normals();
  auto c = mesh.add_vertex({0, 0, 0});
  dp::TriMesh::VertexHandle ring[4] = {mesh.add_vertex({1, 0, 0}), mesh.add_vertex({0, 1, 0}),
                                       mesh.add_vertex({-1, 0, 0}), mesh.add_vertex({0, -1, 0})};
  for (int k = 0; k < 4; ++k) mesh.add_face(c, ring[k], ring[(k + 1) % 4]);
  mesh.update_face_normals();
  dp::PrincipalFrame frame;  // n = z, u = x, v = y
  const Eigen::Vector2d ab = dp::vertex_cell_extents(mesh, c, frame);
  EXPECT_NEAR(ab[0], 0.5, 1e-12);
  EXPECT_NEAR(ab[1], 0.5, 1e-12);
}

TEST(RectangleSize, CellHoldsTheCentroidOfALongFace) {
  // One sliver face ahead of the vertex: its edge midpoints reach 0.5 along u, its
  // centroid 2/3, so the paper's midpoints alone would leave the face's far part uncovered.
  dp::TriMesh mesh;
  mesh.request_face_normals();
  auto c = mesh.add_vertex({0, 0, 0});
  auto q = mesh.add_vertex({1, -0.2, 0});
  auto p = mesh.add_vertex({1, 0.2, 0});
  mesh.add_face(c, q, p);
  mesh.update_face_normals();
  dp::PrincipalFrame frame;
  const Eigen::Vector2d ab = dp::vertex_cell_extents(mesh, c, frame);
  EXPECT_NEAR(ab[0], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(ab[1], 0.1, 1e-12);
}

}  // namespace
