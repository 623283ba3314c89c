// Mesh orientation and the two curvature estimators on meshes of known curvature.
// Sign rule throughout: k(t) = <c'', n>, so a sphere with outward normals has k = −1/R.
#include <gtest/gtest.h>

#include <cmath>

#include "analytic_meshes.h"
#include "mesh_curvature.h"

namespace {

using dp::PrincipalFrame;
using dp::TriMesh;
using dp::Vec3;
using dp::analytic::AnalyticMesh;
using dp::analytic::curvature_error;
using VH = TriMesh::VertexHandle;

Vec3 at(const TriMesh& m, VH v) { return Eigen::Map<const Vec3>(m.point(v).data()); }
Vec3 normal(const TriMesh& m, VH v) { return Eigen::Map<const Vec3>(m.normal(v).data()); }
Vec3 normal(const TriMesh& m, TriMesh::FaceHandle f) { return Eigen::Map<const Vec3>(m.normal(f).data()); }
Vec3 centroid(const TriMesh& m, TriMesh::FaceHandle f) {
  Vec3 c = Vec3::Zero();
  for (auto v : m.fv_range(f)) c += at(m, v) / 3.0;
  return c;
}

// The same mesh with every face wound the other way; faces listed in `split` get their
// own copies of their vertices (as the reader does for non-manifold faces), wound the
// other way too or, with `split_keep`, as before (inconsistent with their neighbours).
TriMesh rewound(const TriMesh& in, const std::vector<int>& split = {}, bool split_keep = false) {
  TriMesh out;
  for (auto v : in.vertices()) out.add_vertex(in.point(v));
  std::vector<bool> is_split(in.n_faces(), false);
  for (int f : split) is_split[f] = true;
  for (auto f : in.faces()) {
    std::vector<VH> v;
    for (auto w : in.fv_range(f)) v.push_back(w);
    if (is_split[f.idx()])
      for (VH& w : v) w = out.add_vertex(in.point(w));
    if (is_split[f.idx()] && split_keep)
      out.add_face(v[0], v[1], v[2]);
    else
      out.add_face(v[0], v[2], v[1]);
  }
  return out;
}

void expect_valid_frames(const std::vector<PrincipalFrame>& frames) {
  for (const PrincipalFrame& f : frames) {
    ASSERT_TRUE(f.n.allFinite() && f.u.allFinite() && f.v.allFinite());
    ASSERT_TRUE(std::isfinite(f.ku) && std::isfinite(f.kv));
    EXPECT_NEAR(f.n.norm(), 1.0, 1e-9);
    EXPECT_NEAR(f.u.norm(), 1.0, 1e-9);
    EXPECT_NEAR(f.u.dot(f.n), 0.0, 1e-9);
    EXPECT_LT((f.u.cross(f.v) - f.n).norm(), 1e-9);
    EXPECT_GE(std::abs(f.ku), std::abs(f.kv));
  }
}

// ---- the default estimator: the accuracy targets ----------------------------------------

TEST(MeshCurvatureQuadric, JitteredTorus20kWithinTwoPercentAndFiveDegrees) {
  AnalyticMesh m = dp::analytic::torus(1.0, 0.4, 20000, true);
  dp::orient_outward(m.mesh);
  const auto e = curvature_error(m, dp::quadric_curvature(m.mesh));
  EXPECT_EQ(e.vertices, m.mesh.n_vertices());  // closed: every vertex counts
  EXPECT_LE(e.rel_rms, 0.02);
  EXPECT_GT(e.dir_vertices, m.mesh.n_vertices() * 9 / 10);
  EXPECT_LE(e.median_dir_deg, 5.0);
}

TEST(MeshCurvatureQuadric, JitteredEllipsoid20kWithinTwoPercentAndFiveDegrees) {
  AnalyticMesh m = dp::analytic::ellipsoid(Vec3(1.0, 0.7, 0.5), 20000, true);
  dp::orient_outward(m.mesh);
  const auto e = curvature_error(m, dp::quadric_curvature(m.mesh));
  EXPECT_EQ(e.vertices, m.mesh.n_vertices());
  EXPECT_LE(e.rel_rms, 0.02);
  EXPECT_GT(e.dir_vertices, m.mesh.n_vertices() / 2);
  EXPECT_LE(e.median_dir_deg, 5.0);
}

TEST(MeshCurvatureQuadric, ErrorFallsWithEdgeLengthSquared) {
  // Four times the vertices halve the edge length; a cubic jet's error is O(h²).
  auto error = [](int n) {
    AnalyticMesh m = dp::analytic::torus(1.0, 0.4, n, true);
    dp::orient_outward(m.mesh);
    return curvature_error(m, dp::quadric_curvature(m.mesh)).rel_rms;
  };
  EXPECT_LT(error(20000), 0.4 * error(5000));
}

TEST(MeshCurvatureQuadric, OpenSurfacesAwayFromTheBorder) {
  for (AnalyticMesh m : {dp::analytic::saddle(1.0, 20000, true), dp::analytic::cylinder(1.0, 2.0, 20000, true)}) {
    dp::orient_outward(m.mesh);
    const auto frames = dp::quadric_curvature(m.mesh);
    expect_valid_frames(frames);  // border vertices included
    const auto e = curvature_error(m, frames);
    EXPECT_LT(e.vertices, m.mesh.n_vertices()) << m.shape;
    EXPECT_LE(e.rel_rms, 0.01) << m.shape;
    EXPECT_LE(e.median_dir_deg, 1.0) << m.shape;
  }
}

TEST(MeshCurvatureQuadric, IrregularTorusHasNoGrossOutliers) {
  // Jittered by 0.7 of a cell: folded triangles and slivers, whose angle-weighted vertex
  // normals lie almost in the tangent plane. The fit must see that its frame is poor and
  // refit (the first estimator gave k = 10⁴ where the truth is at most 1/0.35).
  for (unsigned seed : {1u, 2u}) {
    AnalyticMesh m = dp::analytic::torus(1.0, 0.35, 20000, true, seed, dp::analytic::kIrregular);
    dp::orient_outward(m.mesh);
    size_t folded = 0, bad_normals = 0;
    for (auto f : m.mesh.faces())
      folded += normal(m.mesh, f).dot(m.exact[m.mesh.fv_range(f).begin()->idx()].n) < 0.0;
    for (auto v : m.mesh.vertices()) bad_normals += normal(m.mesh, v).dot(m.exact[v.idx()].n) < 0.5;
    EXPECT_GT(folded, 100u) << seed;  // the mesh is as irregular as claimed
    EXPECT_GT(bad_normals, 10u) << seed;

    const auto frames = dp::quadric_curvature(m.mesh);
    expect_valid_frames(frames);
    const auto e = curvature_error(m, frames);
    EXPECT_LE(e.rel_max, 0.5) << seed;
    EXPECT_LE(e.rel_rms, 0.01) << seed;
    size_t off_normal = 0;
    for (auto v : m.mesh.vertices()) off_normal += frames[v.idx()].n.dot(m.exact[v.idx()].n) < std::cos(M_PI / 180.0);
    EXPECT_EQ(off_normal, 0u) << seed;  // within 1°, outward
  }
}

TEST(MeshCurvatureQuadric, SphereCurvatureIsMinusOneOverRadiusAndNormalIsExact) {
  const double R = 2.0;
  AnalyticMesh m = dp::analytic::sphere(R, 20000, true);
  dp::orient_outward(m.mesh);
  const auto frames = dp::quadric_curvature(m.mesh);
  expect_valid_frames(frames);
  for (auto v : m.mesh.vertices()) {
    const PrincipalFrame& f = frames[v.idx()];
    EXPECT_NEAR(f.ku, -1.0 / R, 0.01 / R);
    EXPECT_NEAR(f.kv, -1.0 / R, 0.01 / R);
    EXPECT_GT(f.n.dot(m.exact[v.idx()].n), std::cos(0.1 * M_PI / 180.0));
  }
}

// ---- Taubin 1995: biased by the one-ring's shape, but right in sign and mean ----------

TEST(MeshCurvatureTaubin, JitteredMeshesWithinSixtyPercent) {
  for (AnalyticMesh m : {dp::analytic::sphere(1.0, 20000, true), dp::analytic::torus(1.0, 0.4, 20000, true),
                         dp::analytic::ellipsoid(Vec3(1.0, 0.7, 0.5), 20000, true)}) {
    dp::orient_outward(m.mesh);
    const auto frames = dp::taubin_curvature(m.mesh);
    expect_valid_frames(frames);
    EXPECT_LE(curvature_error(m, frames).rel_rms, 0.6) << m.shape;
  }
}

TEST(MeshCurvatureTaubin, SphereHasTheRightSignAndMeanCurvature) {
  // (k1 + k2)/2 = m1 + m2 = trace M = Σ w k_ij: the mean of the one-ring samples, each
  // −1/R on a sphere up to the vertex normal's error, whatever the one-ring's shape. The
  // split into k1, k2 is what the one-ring's anisotropy biases: 3m1 − m2 on the right
  // triangles of a regular grid is about 5/3 of the truth (the 70% of the bench), and
  // k2 = 3m2 − m1 changes sign where the smaller eigenvalue of Σ w T Tᵀ drops below 1/4.
  const double R = 2.0;
  for (bool jittered : {false, true}) {
    AnalyticMesh m = dp::analytic::sphere(R, 20000, jittered);
    dp::orient_outward(m.mesh);
    const auto frames = dp::taubin_curvature(m.mesh);
    double sum = 0.0, sq = 0.0;
    size_t negative = 0;
    for (const PrincipalFrame& f : frames) {
      const double mean = 0.5 * (f.ku + f.kv);
      sum += mean;
      sq += (mean * R + 1.0) * (mean * R + 1.0);
      EXPECT_LT(f.ku, 0.0);
      negative += f.kv < 0.0;
    }
    EXPECT_NEAR(sum / frames.size(), -1.0 / R, 0.005 / R) << jittered;
    EXPECT_LT(std::sqrt(sq / frames.size()), 0.05) << jittered;  // relative RMS of the mean
    EXPECT_GT(negative, frames.size() * 9 / 10) << jittered;
  }
}

// ---- orientation ------------------------------------------------------------------------

TEST(MeshCurvatureOrient, InvertedSphereComesOutOutward) {
  const double R = 1.5;
  AnalyticMesh m = dp::analytic::sphere(R, 5000, true);
  TriMesh inverted = rewound(m.mesh);
  dp::orient_outward(inverted);
  ASSERT_EQ(inverted.n_vertices(), m.mesh.n_vertices());
  ASSERT_EQ(inverted.n_faces(), m.mesh.n_faces());
  for (auto v : inverted.vertices()) {
    EXPECT_EQ(at(inverted, v), at(m.mesh, v));
    EXPECT_GT(normal(inverted, v).dot(m.exact[v.idx()].n), 0.99);
  }
  for (auto f : inverted.faces()) EXPECT_GT(normal(inverted, f).dot(centroid(inverted, f)), 0.0);
  for (const PrincipalFrame& f : dp::quadric_curvature(inverted)) {
    EXPECT_NEAR(f.ku, -1.0 / R, 0.01 / R);
    EXPECT_NEAR(f.kv, -1.0 / R, 0.01 / R);
  }
}

TEST(MeshCurvatureOrient, EachClosedComponentOnItsOwn) {
  // One sphere as given, a second (shifted) inverted: both come out outward.
  AnalyticMesh a = dp::analytic::sphere(1.0, 2000, false);
  TriMesh b = rewound(a.mesh);
  TriMesh both = a.mesh;
  const int offset = int(both.n_vertices());
  for (auto v : b.vertices()) both.add_vertex(b.point(v) + TriMesh::Point(5.0, 0.0, 0.0));
  for (auto f : b.faces()) {
    std::vector<VH> v;
    for (auto w : b.fv_range(f)) v.push_back(VH(w.idx() + offset));
    both.add_face(v);
  }
  dp::orient_outward(both);
  for (auto v : both.vertices()) {
    const Vec3 centre = v.idx() < offset ? Vec3::Zero() : Vec3(5.0, 0.0, 0.0);
    EXPECT_GT(normal(both, v).dot((at(both, v) - centre).normalized()), 0.99);
  }
}

TEST(MeshCurvatureOrient, SplitOffFacesFollowTheirNeighbours) {
  // An inverted sphere whose faces 0, 100 and 101 were split off with duplicated vertices,
  // wound like the body or against it: the shared positions link them to the body and
  // vote on their relative winding, so all come out outward (alone, each split face is
  // an open patch of zero volume that would keep its winding).
  AnalyticMesh m = dp::analytic::sphere(1.0, 2000, false);
  for (bool split_keep : {false, true}) {
    TriMesh mixed = rewound(m.mesh, {0, 100, 101}, split_keep);
    ASSERT_EQ(mixed.n_vertices(), m.mesh.n_vertices() + 9);
    dp::orient_outward(mixed);
    for (auto f : mixed.faces())
      EXPECT_GT(normal(mixed, f).dot(centroid(mixed, f).normalized()), 0.9) << f.idx() << ' ' << split_keep;
    for (auto v : mixed.vertices()) EXPECT_GT(normal(mixed, v).dot(at(mixed, v).normalized()), 0.9);
  }
}

TEST(MeshCurvatureOrient, OpenSurfaces) {
  // An inside-out tube (V clearly negative) is turned outward; a saddle (V ≈ 0) keeps its
  // winding either way.
  AnalyticMesh tube = dp::analytic::cylinder(1.0, 2.0, 2000, true);
  TriMesh inverted_tube = rewound(tube.mesh);
  dp::orient_outward(inverted_tube);
  for (auto v : inverted_tube.vertices()) EXPECT_GT(normal(inverted_tube, v).dot(tube.exact[v.idx()].n), 0.99);

  AnalyticMesh saddle = dp::analytic::saddle(1.0, 2000, true);
  TriMesh down = rewound(saddle.mesh);
  dp::orient_outward(saddle.mesh);
  dp::orient_outward(down);
  for (auto v : saddle.mesh.vertices()) {
    EXPECT_GT(normal(saddle.mesh, v).z(), 0.5);
    EXPECT_LT(normal(down, v).z(), -0.5);
  }
  // Curvature follows the normal: z = (x² − y²)/2 at the origin has k = +1 along x under +z.
  const auto up = dp::quadric_curvature(saddle.mesh);
  const auto flipped = dp::quadric_curvature(down);
  for (auto v : saddle.mesh.vertices()) {
    if (at(saddle.mesh, v).norm() > 0.05) continue;
    EXPECT_NEAR(std::max(up[v.idx()].ku, up[v.idx()].kv), 1.0, 0.01);
    EXPECT_NEAR(std::min(flipped[v.idx()].ku, flipped[v.idx()].kv), -1.0, 0.01);
  }
}

TEST(MeshCurvatureOrient, KeepsVertexHandlesAndProperties) {
  AnalyticMesh m = dp::analytic::sphere(1.0, 500, false);
  TriMesh inverted = rewound(m.mesh);
  inverted.request_vertex_colors();
  for (auto v : inverted.vertices()) inverted.set_color(v, TriMesh::Color(v.idx() % 256, 7, 9));
  dp::orient_outward(inverted);
  ASSERT_TRUE(inverted.has_vertex_colors());
  for (auto v : inverted.vertices()) {
    EXPECT_EQ(inverted.color(v), TriMesh::Color(v.idx() % 256, 7, 9));
    EXPECT_EQ(at(inverted, v), at(m.mesh, v));
  }
}

// ---- flat, degenerate and umbilic cases -------------------------------------------------

TEST(MeshCurvatureFlat, PlaneAndCubeFacesHaveZeroCurvature) {
  AnalyticMesh plane = dp::analytic::saddle(0.0, 2000, true);
  dp::orient_outward(plane.mesh);
  for (const auto& frames : {dp::quadric_curvature(plane.mesh), dp::taubin_curvature(plane.mesh)}) {
    expect_valid_frames(frames);
    for (const PrincipalFrame& f : frames) {
      EXPECT_LT(std::abs(f.ku), 1e-9);
      EXPECT_LT((f.n - Vec3::UnitZ()).norm(), 1e-9);
      EXPECT_LT((f.u - Vec3::UnitX()).norm(), 1e-9);  // the umbilic axis rule
    }
  }

  // The regular sphere's lattice pushed back onto the cube c/|c|∞: flat away from its edges.
  AnalyticMesh cube = dp::analytic::sphere(1.0, 6 * 24 * 24 + 2, false);
  for (auto v : cube.mesh.vertices()) {
    const Vec3 p = at(cube.mesh, v);
    const Vec3 c = p / p.cwiseAbs().maxCoeff();
    cube.mesh.set_point(v, TriMesh::Point(c.x(), c.y(), c.z()));
  }
  dp::orient_outward(cube.mesh);
  const auto frames = dp::quadric_curvature(cube.mesh);
  expect_valid_frames(frames);
  size_t interior = 0;
  for (auto v : cube.mesh.vertices()) {
    const Vec3 p = at(cube.mesh, v);
    int axis;
    p.cwiseAbs().maxCoeff(&axis);
    // The middle of a face, over 5 lattice steps from its edges: the 2-ring stays flat.
    if ((p.cwiseAbs().array() > 0.5).count() > 1) continue;
    ++interior;
    EXPECT_LT(std::abs(frames[v.idx()].ku), 1e-9);
    EXPECT_NEAR(normal(cube.mesh, v)(axis), p(axis) > 0 ? 1.0 : -1.0, 1e-9);
  }
  EXPECT_GT(interior, 6u * 100u);
}

TEST(MeshCurvatureDegenerate, IsolatedVerticesAndZeroAreaFacesGiveFiniteFrames) {
  AnalyticMesh m = dp::analytic::saddle(1.0, 200, true);
  TriMesh& mesh = m.mesh;
  mesh.add_vertex(TriMesh::Point(3.0, 3.0, 3.0));  // isolated
  // A lone zero-area sliver (collinear corners, one at the saddle's corner position) ...
  const VH a = mesh.add_vertex(TriMesh::Point(-1.0, -1.0, 0.0));
  const VH b = mesh.add_vertex(TriMesh::Point(-1.0, -0.5, 0.0));
  const VH c = mesh.add_vertex(TriMesh::Point(-1.0, 0.0, 0.0));
  mesh.add_face(a, b, c);
  // ... a lone triangle with two coincident corners, and a lone proper one.
  const VH d = mesh.add_vertex(TriMesh::Point(5.0, 0.0, 0.0));
  const VH e = mesh.add_vertex(TriMesh::Point(5.0, 0.0, 0.0));
  const VH f = mesh.add_vertex(TriMesh::Point(5.0, 1.0, 0.0));
  mesh.add_face(d, e, f);
  const VH g = mesh.add_vertex(TriMesh::Point(7.0, 0.0, 0.0));
  const VH h = mesh.add_vertex(TriMesh::Point(8.0, 0.0, 0.0));
  const VH i = mesh.add_vertex(TriMesh::Point(7.0, 1.0, 0.0));
  mesh.add_face(g, h, i);
  dp::orient_outward(mesh);
  for (auto v : mesh.vertices()) {
    ASSERT_TRUE(normal(mesh, v).allFinite());
    EXPECT_NEAR(normal(mesh, v).norm(), 1.0, 1e-12);
  }
  for (auto fh : mesh.faces()) ASSERT_TRUE(normal(mesh, fh).allFinite());
  for (const auto& frames : {dp::quadric_curvature(mesh), dp::taubin_curvature(mesh)}) {
    ASSERT_EQ(frames.size(), mesh.n_vertices());
    expect_valid_frames(frames);
    EXPECT_EQ(frames[m.exact.size()].ku, 0.0);  // the isolated vertex: flat
  }
}

TEST(MeshCurvatureFrames, OrderingAndUmbilicAxisRule) {
  const Vec3 n = Vec3(0.6, 0.0, 0.8);
  const Vec3 t1 = Vec3(0.8, 0.0, -0.6);
  // |k2| > |k1|: u is n × t1, and v = n × u.
  PrincipalFrame f = dp::principal_frame_from_curvatures(n, t1, 0.5, -2.0, 0.0);
  EXPECT_EQ(f.ku, -2.0);
  EXPECT_EQ(f.kv, 0.5);
  EXPECT_LT((f.u - n.cross(t1)).norm(), 1e-12);
  EXPECT_LT((f.u.cross(f.v) - n).norm(), 1e-12);
  // Umbilic: the y axis lies in the tangent plane, so it projects longest.
  f = dp::principal_frame_from_curvatures(n, t1, -1.0, -1.0, 0.0);
  EXPECT_LT((f.u - Vec3::UnitY()).norm(), 1e-12);
  // Frames of a torus: orthonormal, right-handed, |ku| >= |kv|, both estimators.
  AnalyticMesh m = dp::analytic::torus(1.0, 0.4, 2000, true);
  dp::orient_outward(m.mesh);
  expect_valid_frames(dp::quadric_curvature(m.mesh));
  expect_valid_frames(dp::taubin_curvature(m.mesh));
}

}  // namespace
