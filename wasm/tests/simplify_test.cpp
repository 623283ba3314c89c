// Simplification (paper §IV-C) and the coverage check: the normal field, Overlaps,
// Enclosed, the initial neighbours, the greedy loop, and hole-freeness on synthetic and real
// surfaces.
#include "simplify.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include "analytic_meshes.h"
#include "build_pipeline.h"
#include "coverage.h"
#include "dp_enclosure.h"
#include "dp_neighbours.h"
#include "dp_normal_field.h"
#include "dp_overlap.h"
#include "mesh_curvature.h"
#include "mesh_reader.h"
#include "patch_readers.h"
#include "rectangle_size.h"
#include "redundancy.h"
#include "tangent_rect.h"
#include "test_files.h"

namespace dp {
namespace {

// A DP at x with normal n and max-curvature direction u (projected onto the tangent plane).
DifferentialPoint make_dp(const Vec3& x, const Vec3& n, const Vec3& u, double ku, double kv,
                          double a, double b) {
  DifferentialPoint d;
  d.x = x;
  d.frame.n = n.normalized();
  d.frame.u = (u - u.dot(d.frame.n) * d.frame.n).normalized();
  d.frame.v = d.frame.n.cross(d.frame.u);
  d.frame.ku = ku;
  d.frame.kv = kv;
  d.a = a;
  d.b = b;
  return d;
}

DifferentialPoint flat_dp(double x, double y, double a, double b) {
  return make_dp(Vec3(x, y, 0), Vec3::UnitZ(), Vec3::UnitX(), 0, 0, a, b);
}

TangentRect rect(const DifferentialPoint& d) { return TangentRect(d); }

std::vector<TangentRect> tangent_rects(const std::vector<DifferentialPoint>& dps) {
  return std::vector<TangentRect>(dps.begin(), dps.end());
}

// A grid × grid sampling of the square [0, (grid−1)·h]² in z = 0 as patch `patch`, shifted by
// `offset`, stored in the build's order (j outer, i inner).
std::vector<DifferentialPoint> plane_grid(int grid, double h, double half, int patch = 0,
                                          const Vec3& offset = Vec3::Zero()) {
  std::vector<DifferentialPoint> out;
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i) {
      DifferentialPoint d = flat_dp(i * h, j * h, half, half);
      d.x += offset;
      d.src = {patch, i, j};
      out.push_back(d);
    }
  return out;
}

std::vector<OrientedPoint> plane_samples(int per_side, double extent) {
  std::vector<OrientedPoint> out;
  for (int j = 0; j < per_side; ++j)
    for (int i = 0; i < per_side; ++i)
      out.push_back({Vec3((i + 0.5) / per_side * extent, (j + 0.5) / per_side * extent, 0), Vec3::UnitZ()});
  return out;
}

// Six patches: the faces of the cube [−1, 1]³ pushed onto the sphere of radius `radius`, each
// sampled grid × grid (edges included, so neighbouring faces share their edge samples);
// exact frames, sizes from eps and delta.
struct CubeSphere {
  double radius;
  int grid;
  std::vector<DifferentialPoint> dps;
};

Vec3 cube_face_point(int face, double s, double t) {
  // s, t in [−1, 1]; face 0..5 is ±x, ±y, ±z.
  const int axis = face / 2;
  const double sign = face % 2 ? -1.0 : 1.0;
  Vec3 p;
  p[axis] = sign;
  p[(axis + 1) % 3] = s;
  p[(axis + 2) % 3] = t;
  return p.normalized();
}

CubeSphere cube_sphere(double radius, int grid, double eps, double delta) {
  CubeSphere c{radius, grid, {}};
  const Eigen::Vector2d ab = error_bound_extents(-1 / radius, -1 / radius, eps, delta);
  for (int face = 0; face < 6; ++face)
    for (int j = 0; j < grid; ++j)
      for (int i = 0; i < grid; ++i) {
        const Vec3 n = cube_face_point(face, 2.0 * i / (grid - 1) - 1, 2.0 * j / (grid - 1) - 1);
        DifferentialPoint d = make_dp(radius * n, n, Vec3::Unit((face / 2 + 1) % 3), -1 / radius,
                                      -1 / radius, ab[0], ab[1]);
        d.src = {face, i, j};
        c.dps.push_back(d);
      }
  return c;
}

std::vector<OrientedPoint> sphere_samples(double radius, int per_face_side) {
  std::vector<OrientedPoint> out;
  for (int face = 0; face < 6; ++face)
    for (int j = 0; j < per_face_side; ++j)
      for (int i = 0; i < per_face_side; ++i) {
        const Vec3 n = cube_face_point(face, 2.0 * (i + 0.5) / per_face_side - 1, 2.0 * (j + 0.5) / per_face_side - 1);
        out.push_back({radius * n, n});
      }
  return out;
}

std::vector<DifferentialPoint> subset(const std::vector<DifferentialPoint>& dps,
                                      const std::vector<uint32_t>& keep) {
  std::vector<DifferentialPoint> out;
  for (uint32_t i : keep) out.push_back(dps[i]);
  return out;
}

std::vector<uint32_t> all_but(size_t n, uint32_t skip) {
  std::vector<uint32_t> out;
  for (uint32_t i = 0; i < n; ++i)
    if (i != skip) out.push_back(i);
  return out;
}

// ---------------------------------------------------------------------------------------
// Normal field (eq. 11)

// On a sphere of radius R with outward n (k = −1/R), the exact normal over tangent-plane
// point (s1, s2) is (s1, s2, sqrt(R² − r²))/R; eq. 11 departs from it by ≈ θ³/3.
TEST(DpNormalField, SphereNormalNearTheCentre) {
  const double radius = 2.0;
  const PrincipalFrame f{Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY(), -1 / radius, -1 / radius};
  double worst[2] = {0.0, 0.0};  // at r = 0.05·R and 0.1·R
  for (int k = 0; k < 16; ++k) {
    const double phi = 2 * M_PI * k / 16;
    for (int m = 0; m < 2; ++m) {
      const double r = (m + 1) * 0.05 * radius, s1 = r * std::cos(phi), s2 = r * std::sin(phi);
      const Vec3 exact = Vec3(s1, s2, std::sqrt(radius * radius - r * r)) / radius;
      const Vec3 n = normal_field(f, s1, s2);
      EXPECT_NEAR(n.norm(), 1.0, 1e-14);
      worst[m] = std::max(worst[m], (n - exact).norm());
    }
  }
  const double worst_small = worst[0], worst_large = worst[1];
  EXPECT_LT(worst_large, 1e-3);
  EXPECT_LT(worst_small, worst_large / 6);  // third order: halving r divides the error by 8
}

TEST(DpNormalField, PlaneIsConstantAndCentreIsN) {
  const PrincipalFrame flat;
  EXPECT_EQ(normal_field(flat, 0.3, -0.7), Vec3::UnitZ());
  const PrincipalFrame curved{Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY(), -3.0, 0.5};
  EXPECT_EQ(normal_field(curved, 0.0, 0.0), Vec3::UnitZ());
  // asin(w)/w → 1: no jump between w = 0 and tiny w.
  EXPECT_NEAR((normal_field(curved, 1e-9, 0) - Vec3(3e-9, 0, 1).normalized()).norm(), 0.0, 1e-15);
}

// A cylinder of radius R along v (ku = −1/R, kv = 0). Across, at s1 = R·sin θ, eq. 11 gives
// n + θ·u before normalising; along v the normal does not turn.
TEST(DpNormalField, CylinderTurnsOnlyAcross) {
  const double radius = 0.5;
  const PrincipalFrame f{Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY(), -1 / radius, 0.0};
  EXPECT_NEAR((normal_field(f, 0, 0.3) - Vec3::UnitZ()).norm(), 0.0, 1e-15);
  const double s1 = 0.2, theta = std::asin(s1 / radius);
  EXPECT_NEAR((normal_field(f, s1, 0) - Vec3(theta, 0, 1).normalized()).norm(), 0.0, 1e-14);
  // Outward: the normal leans away from the axis, towards +u for s1 > 0.
  EXPECT_GT(normal_field(f, s1, 0).x(), 0.0);
  // Beyond the circle (|k|·r > 1) w is clamped and the result stays finite and unit.
  EXPECT_NEAR(normal_field(f, 3 * radius, 0).norm(), 1.0, 1e-14);
}

TEST(DpNormalField, WorldSpaceFollowsTheFrame) {
  const DifferentialPoint p = make_dp(Vec3(1, 2, 3), Vec3(1, 1, 0), Vec3(0, 0, 1), -1.0, -0.2, 1, 1);
  const Vec3 y = p.x + 0.1 * p.frame.u + 0.05 * p.frame.v + 0.3 * p.frame.n;  // off-plane part ignored
  const Vec3 local = normal_field(PrincipalFrame{Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY(), -1.0, -0.2}, 0.1, 0.05);
  const Vec3 world = local.x() * p.frame.u + local.y() * p.frame.v + local.z() * p.frame.n;
  // m·N_p without forming N_p: the same as the dot with the world-space normal, for m in
  // and off the frame.
  for (const Vec3& m : {Vec3(p.frame.n), Vec3(p.frame.u), Vec3(0.3, -0.8, 0.5), Vec3(-2, 1, 4)})
    EXPECT_NEAR(normal_field_dot(rect(p), y, m), m.dot(world), 1e-14);
}

// ---------------------------------------------------------------------------------------
// Redundancy (eq. 6)

TEST(SimplifyRedundancy, OneOnAPlaneLowerWhereCurvatureIsWrong) {
  std::vector<DifferentialPoint> dps = {flat_dp(0, 0, 1, 1), flat_dp(0.1, 0, 1, 1), flat_dp(0, -0.1, 1, 1)};
  EXPECT_EQ(redundancy(tangent_rects(dps), 0, {1, 2}), 1.0);
  EXPECT_EQ(redundancy(tangent_rects(dps), 0, {}), 0.0);
  // Unit sphere: neighbours 0.1 away, exact normals — high, and higher than with p's
  // curvature wrongly zero.
  const Vec3 n1 = Vec3(0.1, 0, 1).normalized(), n2 = Vec3(0, -0.1, 1).normalized();
  std::vector<DifferentialPoint> sphere = {make_dp(Vec3::UnitZ(), Vec3::UnitZ(), Vec3::UnitX(), -1, -1, 1, 1),
                                           make_dp(n1, n1, Vec3::UnitX(), -1, -1, 1, 1),
                                           make_dp(n2, n2, Vec3::UnitX(), -1, -1, 1, 1)};
  const double r = redundancy(tangent_rects(sphere), 0, {1, 2});
  EXPECT_GT(r, 0.99999);
  sphere[0].frame.ku = sphere[0].frame.kv = 0.0;
  EXPECT_LT(redundancy(tangent_rects(sphere), 0, {1, 2}), r - 1e-3);
  // The two halves of the term swap places: the sum is the same to the last bit, which the
  // simplification relies on to compute each pair's term once.
  EXPECT_EQ(redundancy_term(rect(sphere[0]), rect(sphere[1])), redundancy_term(rect(sphere[1]), rect(sphere[0])));
}

// ---------------------------------------------------------------------------------------
// The simplification's copy of a DP

TEST(TangentRect, SameDoublesTheCheapTestsInOneCacheLine) {
  DifferentialPoint d = make_dp(Vec3(1, 2, 3), Vec3(0, 1, 1), Vec3(1, 0, 0), -2.0, 0.5, 0.3, 0.2);
  const TangentRect r(d);
  EXPECT_EQ(r.x, d.x);
  EXPECT_EQ(r.frame.n, d.frame.n);
  EXPECT_EQ(r.frame.u, d.frame.u);
  EXPECT_EQ(r.frame.v, d.frame.v);
  EXPECT_EQ(r.frame.ku, d.frame.ku);
  EXPECT_EQ(r.frame.kv, d.frame.kv);
  EXPECT_EQ(r.a, d.a);
  EXPECT_EQ(r.b, d.b);
  const auto offset = [&](const void* field) { return reinterpret_cast<const char*>(field) - reinterpret_cast<const char*>(&r); };
  EXPECT_LE(offset(&r.frame.n) + ptrdiff_t(sizeof(Vec3)), 64);  // a, b, x, n: the overlap early-out
  EXPECT_EQ(reinterpret_cast<uintptr_t>(tangent_rects({d, d}).data()) % 64, 0u);
}

// ---------------------------------------------------------------------------------------
// Overlaps

TEST(DpOverlap, ClipSegmentToRectangle) {
  double t0, t1;
  const Eigen::Vector2d half(1, 0.5);
  ASSERT_TRUE(clip_to_rectangle({-2, 0}, {2, 0}, half, t0, t1));
  EXPECT_NEAR(t0, 0.25, 1e-15);
  EXPECT_NEAR(t1, 0.75, 1e-15);
  EXPECT_FALSE(clip_to_rectangle({-2, 0.6}, {2, 0.6}, half, t0, t1));  // parallel, outside
  EXPECT_FALSE(clip_to_rectangle({0.9, 0.9}, {1.5, 0.2}, half, t0, t1));  // cuts the corner's outside
  ASSERT_TRUE(clip_to_rectangle({0.5, 0}, {0.5, 0}, half, t0, t1));  // a point inside
  ASSERT_TRUE(clip_to_rectangle({0, 0}, {0, 2}, half, t0, t1));
  EXPECT_EQ(t0, 0.0);
  EXPECT_NEAR(t1, 0.25, 1e-15);
}

TEST(DpOverlap, CentreCornerAndEdgeCases) {
  const TangentRect b = rect(flat_dp(0, 0, 1, 1));
  EXPECT_FALSE(overlaps(b, rect(flat_dp(2.5, 0, 1, 1))));   // apart
  EXPECT_TRUE(overlaps(b, rect(flat_dp(1.9, 1.9, 1, 1))));  // corners only
  // Rotated 45° about n, centre (2.3, 0): only its corner (2.3 − 1.41, 0) pokes into b.
  const TangentRect diamond = rect(make_dp(Vec3(2.3, 0, 0), Vec3::UnitZ(), Vec3(1, 1, 0), 0, 0, 1, 1));
  EXPECT_TRUE(overlap_test(diamond, b));
  // A long thin bar across b: its centre and corners are outside, an edge crosses.
  const TangentRect bar = rect(make_dp(Vec3(0, 1.5, 0), Vec3::UnitZ(), Vec3::UnitY(), 0, 0, 3, 0.1));
  EXPECT_TRUE(overlap_test(bar, b));
  // Tilted 80° out of b's plane: its projection onto τ_b is a thin sliver.
  const TangentRect steep = rect(make_dp(Vec3(1.3, 0, 0), Vec3(std::sin(1.4), 0, std::cos(1.4)), Vec3::UnitY(), 0, 0, 1, 1));
  EXPECT_FALSE(overlap_test(steep, b));
}

// OverlapTest is one-sided: a small b deep inside a big a, away from a's centre, meets no
// edge of r_a and does not hold a's centre; Overlaps catches it from b's side.
TEST(DpOverlap, SymmetricThoughTheTestIsNot) {
  const TangentRect big = rect(flat_dp(0, 0, 3, 3));
  const TangentRect small = rect(flat_dp(2, 2, 0.3, 0.3));
  EXPECT_FALSE(overlap_test(big, small));
  EXPECT_TRUE(overlap_test(small, big));
  EXPECT_TRUE(overlaps(big, small));
  EXPECT_TRUE(overlaps(small, big));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int both = 0;
  for (int k = 0; k < 2000; ++k) {
    const TangentRect p = rect(make_dp(Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), 2), Vec3(u(rng), u(rng), u(rng)), 0, 0, 0.2 + 0.5 * std::abs(u(rng)), 0.2 + 0.5 * std::abs(u(rng))));
    const TangentRect q = rect(make_dp(Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), 2), Vec3(u(rng), u(rng), u(rng)), 0, 0, 0.2 + 0.5 * std::abs(u(rng)), 0.2 + 0.5 * std::abs(u(rng))));
    ASSERT_EQ(overlaps(p, q), overlaps(q, p));
    both += overlaps(p, q);
  }
  EXPECT_GT(both, 200);   // the sample holds both outcomes
  EXPECT_LT(both, 1800);
}

// ---------------------------------------------------------------------------------------
// Enclosed (Fig. 5)

TEST(DpEnclosure, FourBigNeighboursEncloseOneMissingDoesNot) {
  std::vector<TangentRect> dps = tangent_rects({flat_dp(0, 0, 1, 1), flat_dp(1, 1, 1.2, 1.2), flat_dp(-1, 1, 1.2, 1.2),
                                                flat_dp(-1, -1, 1.2, 1.2), flat_dp(1, -1, 1.2, 1.2)});
  EXPECT_TRUE(enclosed(dps, 0, {1, 2, 3, 4}));
  EXPECT_TRUE(enclosed(dps, 0, {4, 2, 1, 3}));  // order does not matter
  for (uint32_t missing = 1; missing <= 4; ++missing) {
    std::vector<uint32_t> three;
    for (uint32_t q = 1; q <= 4; ++q)
      if (q != missing) three.push_back(q);
    EXPECT_FALSE(enclosed(dps, 0, three)) << missing;
  }
  EXPECT_FALSE(enclosed(dps, 0, {}));
  // A neighbour facing away covers nothing, even when it is large.
  dps.push_back(rect(make_dp(Vec3::Zero(), -Vec3::UnitZ(), Vec3::UnitX(), 0, 0, 5, 5)));
  EXPECT_FALSE(enclosed(dps, 0, {5}));
  dps.push_back(rect(flat_dp(0, 0, 1, 1)));  // a twin covers exactly
  EXPECT_TRUE(enclosed(dps, 0, {6}));
}

// Two neighbours leaving a strip |x| < 0.05 open: the mid-line BF runs through it.
TEST(DpEnclosure, SliverOnAMidLineIsSeen) {
  const std::vector<TangentRect> gap = tangent_rects({flat_dp(0, 0, 1, 1), flat_dp(1.05, 0, 1, 2), flat_dp(-1.05, 0, 1, 2)});
  EXPECT_FALSE(enclosed(gap, 0, {1, 2}));
  const std::vector<TangentRect> closed = tangent_rects({flat_dp(0, 0, 1, 1), flat_dp(0.95, 0, 1, 2), flat_dp(-0.95, 0, 1, 2)});
  EXPECT_TRUE(enclosed(closed, 0, {1, 2}));
}

// q through x_p, its plane tilted 60° about u: projecting along n_p stretches v by
// 1/cos 60° = 2, so r_q needs b_q >= 2·b_p.
TEST(DpEnclosure, ProjectsAlongTheNormalOfP) {
  const double c = std::cos(M_PI / 3), s = std::sin(M_PI / 3);
  const DifferentialPoint p = flat_dp(0, 0, 1, 1);
  const auto tilted = [&](double b) { return make_dp(Vec3::Zero(), Vec3(0, -s, c), Vec3::UnitX(), 0, 0, 1.01, b); };
  EXPECT_TRUE(enclosed(tangent_rects({p, tilted(2.05)}), 0, {1}));
  EXPECT_FALSE(enclosed(tangent_rects({p, tilted(1.95)}), 0, {1}));
  // Near-parallel to n_p (85°): covers nothing however large.
  const DifferentialPoint grazing = make_dp(Vec3::Zero(), Vec3(0, -std::sin(1.484), std::cos(1.484)), Vec3::UnitX(), 0, 0, 100, 100);
  EXPECT_FALSE(enclosed(tangent_rects({p, grazing}), 0, {1}));
}

// ---------------------------------------------------------------------------------------
// Initial neighbours

TEST(SimplifyNeighbours, GridRingsStayInTheirPatchAndAreSymmetric) {
  std::vector<DifferentialPoint> dps = plane_grid(5, 1.0, 2.0, 0);
  const std::vector<DifferentialPoint> second = plane_grid(5, 1.0, 2.0, 1);  // same place, other patch
  dps.insert(dps.end(), second.begin(), second.end());
  std::mt19937 rng(3);
  std::shuffle(dps.begin(), dps.end(), rng);  // any storage order
  for (int ring : {1, 2}) {
    const auto nb = grid_neighbours(dps, 5, ring);
    for (uint32_t p = 0; p < dps.size(); ++p) {
      const SampleSource& s = dps[p].src;
      const bool interior = s.i >= ring && s.i < 5 - ring && s.j >= ring && s.j < 5 - ring;
      if (interior) EXPECT_EQ(nb[p].size(), ring == 1 ? 8u : 24u);
      if (s.i == 0 && s.j == 0) EXPECT_EQ(nb[p].size(), ring == 1 ? 3u : 8u);
      for (uint32_t q : nb[p]) {
        EXPECT_EQ(dps[q].src.patch, s.patch);
        EXPECT_LE(std::max(std::abs(dps[q].src.i - s.i), std::abs(dps[q].src.j - s.j)), ring);
        EXPECT_NE(std::find(nb[q].begin(), nb[q].end(), p), nb[q].end());
      }
    }
  }
  // Rectangles too small to overlap: no neighbours at all.
  const auto none = grid_neighbours(plane_grid(5, 1.0, 0.3), 5, 2);
  for (const auto& n : none) EXPECT_TRUE(n.empty());
  EXPECT_THROW(grid_neighbours(plane_grid(5, 1.0, 1.0), 4, 1), std::invalid_argument);
}

// Each pair's overlap is tested once and shared by its two DPs: the sets must be those of
// testing every cell of the ring in order, on a sphere whose second ring overlaps only in
// part, stored shuffled.
TEST(SimplifyNeighbours, GridRingsAreTheOverlappingCellsInRingOrder) {
  std::vector<DifferentialPoint> dps = shrink_rectangles(cube_sphere(1.0, 14, 0.02, 0.3).dps, 0.5);
  std::mt19937 rng(5);
  std::shuffle(dps.begin(), dps.end(), rng);
  std::map<std::array<int, 3>, uint32_t> at;
  for (uint32_t k = 0; k < dps.size(); ++k) at[{dps[k].src.patch, dps[k].src.i, dps[k].src.j}] = k;
  for (int ring : {1, 2}) {
    size_t apart = 0;
    const auto nb = grid_neighbours(dps, 14, ring);
    for (uint32_t p = 0; p < dps.size(); ++p) {
      std::vector<uint32_t> expected;
      const SampleSource& s = dps[p].src;
      for (int di = -ring; di <= ring; ++di)
        for (int dj = -ring; dj <= ring; ++dj) {
          const auto it = at.find({s.patch, s.i + di, s.j + dj});
          if ((di == 0 && dj == 0) || it == at.end()) continue;
          if (overlaps(TangentRect(dps[p]), TangentRect(dps[it->second]))) expected.push_back(it->second);
          else ++apart;
        }
      ASSERT_EQ(nb[p], expected) << "ring " << ring << ", DP " << p;
    }
    if (ring == 2) EXPECT_GT(apart, 0u);
  }
}

TEST(SimplifyNeighbours, MeshOneRing) {
  const analytic::AnalyticMesh m = analytic::sphere(1.0, 500, false);
  std::vector<DifferentialPoint> dps;
  for (size_t i = 0; i < m.exact.size(); ++i) {
    const auto& p = m.mesh.point(TriMesh::VertexHandle(int(i)));
    dps.push_back(make_dp(Vec3(p[0], p[1], p[2]), m.exact[i].n, m.exact[i].dmax, -1, -1, 0.5, 0.5));
  }
  const auto nb = mesh_neighbours(dps, m.mesh);
  for (auto vh : m.mesh.vertices()) EXPECT_EQ(nb[vh.idx()].size(), m.mesh.valence(vh));
  dps.pop_back();
  EXPECT_THROW(mesh_neighbours(dps, m.mesh), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// The greedy loop

TEST(Simplify, FlatPlaneKeepsFewAndStaysHoleFree) {
  const int grid = 41;
  const double h = 0.01;
  const std::vector<DifferentialPoint> dps = plane_grid(grid, h, 0.05);
  const std::vector<OrientedPoint> samples = plane_samples(3 * grid, (grid - 1) * h);
  ASSERT_TRUE(uncovered_samples(dps, samples).empty());
  for (int ring : {1, 2}) {
    size_t last = 0, calls = 0;
    const std::vector<uint32_t> kept = simplify_parametric(dps, grid, ring, kSimplifyShrink, [&](size_t done, size_t total) {
      EXPECT_EQ(total, dps.size());
      EXPECT_GT(done, last);
      last = done;
      ++calls;
    });
    EXPECT_EQ(last, dps.size());
    EXPECT_EQ(calls, 1 + dps.size() / 4096);
    EXPECT_LT(kept.size(), dps.size() / 10) << ring;
    EXPECT_GT(kept.size(), 4u);
    EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
    EXPECT_EQ(std::adjacent_find(kept.begin(), kept.end()), kept.end());
    EXPECT_TRUE(uncovered_samples(subset(dps, kept), samples).empty()) << ring;
  }
}

TEST(Simplify, NothingGoesWhenNothingOverlaps) {
  const std::vector<DifferentialPoint> dps = plane_grid(10, 1.0, 0.3);
  EXPECT_EQ(simplify_parametric(dps, 10, 2).size(), dps.size());
  EXPECT_THROW(simplify(dps, {}), std::invalid_argument);
  // Overlapping, but shrunk by 15% they leave gaps: still nothing can go.
  const std::vector<DifferentialPoint> tight = plane_grid(10, 1.0, 0.55);
  EXPECT_EQ(simplify_parametric(tight, 10, 1).size(), tight.size());
}

// Patches are simplified each on its own: two patches sampling the same square keep twice
// what one keeps, and a patch far away changes nothing in the first.
TEST(Simplify, PatchesAreIndependent) {
  const std::vector<DifferentialPoint> one = plane_grid(21, 0.01, 0.04, 0);
  const std::vector<uint32_t> alone = simplify_parametric(one, 21, 1);
  std::vector<DifferentialPoint> two = one;
  const std::vector<DifferentialPoint> other = plane_grid(21, 0.01, 0.04, 1);
  two.insert(two.end(), other.begin(), other.end());
  const std::vector<uint32_t> both = simplify_parametric(two, 21, 1);
  ASSERT_EQ(both.size(), 2 * alone.size());
  for (size_t k = 0; k < alone.size(); ++k) {
    EXPECT_EQ(both[k], alone[k]);
    EXPECT_EQ(both[alone.size() + k], alone[k] + one.size());
  }
}

// On a sphere every DP is alike: inside the patches the kept ones spread evenly (the patch
// edges keep strips, as in the paper's Fig. 4b). The largest distance from the surface to a
// kept centre stays close to the typical spacing of kept centres inside the patches, and
// each octant keeps its share.
TEST(Simplify, SphereKeepsAnEvenSpreadWithoutHoles) {
  const CubeSphere c = cube_sphere(1.0, 40, 0.02, 0.2);
  const std::vector<OrientedPoint> samples = sphere_samples(1.0, 90);
  ASSERT_TRUE(uncovered_samples(c.dps, samples).empty());
  const std::vector<uint32_t> kept = simplify_parametric(c.dps, c.grid, 1);
  const std::vector<DifferentialPoint> out = subset(c.dps, kept);
  EXPECT_LT(out.size(), c.dps.size() / 8);
  EXPECT_TRUE(uncovered_samples(out, samples).empty());

  std::vector<double> nearest;  // from each kept DP inside a patch to the closest other
  for (const DifferentialPoint& p : out) {
    const SampleSource& s = p.src;
    if (s.i == 0 || s.j == 0 || s.i == c.grid - 1 || s.j == c.grid - 1) continue;
    double d = INFINITY;
    for (const DifferentialPoint& q : out)
      if (&q != &p) d = std::min(d, (p.x - q.x).norm());
    nearest.push_back(d);
  }
  ASSERT_GT(nearest.size(), 60u);
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  const double median = nearest[nearest.size() / 2];
  double gap = 0.0;
  for (const OrientedPoint& y : samples) {
    double d = INFINITY;
    for (const DifferentialPoint& p : out) d = std::min(d, (p.x - y.x).norm());
    gap = std::max(gap, d);
  }
  EXPECT_LT(gap, 1.6 * median);
  EXPECT_LT(gap, std::hypot(out[0].a, out[0].b));
  int octant[8] = {};
  for (const DifferentialPoint& p : out) ++octant[(p.x.x() > 0) + 2 * (p.x.y() > 0) + 4 * (p.x.z() > 0)];
  const auto [lo, hi] = std::minmax_element(octant, octant + 8);
  EXPECT_LT(double(*hi) / *lo, 1.2);
}

// A DP at every vertex of a unit-sphere mesh with its exact frame, sized by eps 0.02 and
// delta 0.2.
std::vector<DifferentialPoint> exact_sphere_dps(const analytic::AnalyticMesh& m) {
  const Eigen::Vector2d ab = error_bound_extents(-1, -1, 0.02, 0.2);
  std::vector<DifferentialPoint> dps;
  for (size_t i = 0; i < m.exact.size(); ++i) {
    const auto& p = m.mesh.point(TriMesh::VertexHandle(int(i)));
    dps.push_back(make_dp(Vec3(p[0], p[1], p[2]), m.exact[i].n, m.exact[i].dmax, -1, -1, ab[0], ab[1]));
  }
  return dps;
}

TEST(Simplify, MeshSphereFromTheOneRing) {
  const analytic::AnalyticMesh m = analytic::sphere(1.0, 3000, true);
  const std::vector<DifferentialPoint> dps = exact_sphere_dps(m);
  TriMesh mesh = m.mesh;
  orient_outward(mesh);  // the vertex normals dense_mesh_samples reads
  const std::vector<OrientedPoint> samples = dense_mesh_samples(mesh);
  ASSERT_TRUE(uncovered_samples(dps, samples).empty());
  const std::vector<uint32_t> kept = simplify_mesh(dps, mesh);
  EXPECT_LT(kept.size(), dps.size() / 3);
  EXPECT_TRUE(uncovered_samples(subset(dps, kept), samples).empty());
}

// The greedy loop of §IV-C written plainly, as simplify() was before it was made fast: one
// heap (a std::set) over all DPs, N(p) as lists with their terms, every pair eq. 5 offers
// tested afresh and every term computed afresh. The running sums follow the same additions
// and removals, so the keys, and with them the pops, are the same to the last bit.
std::vector<uint32_t> plain_simplify(const std::vector<DifferentialPoint>& dps,
                                     const std::vector<std::vector<uint32_t>>& neighbours) {
  const std::vector<TangentRect> rects = tangent_rects(dps);
  const size_t n = dps.size();
  std::vector<std::vector<std::pair<uint32_t, float>>> sets(n);
  std::vector<double> sum(n, 0.0), key(n);
  const auto add = [&](uint32_t p, uint32_t q, float term) {
    sets[p].push_back({q, term});
    sum[p] += term;
  };
  const auto before = [](const std::pair<double, uint32_t>& x, const std::pair<double, uint32_t>& y) {
    return x.first > y.first || (x.first == y.first && x.second < y.second);
  };
  std::set<std::pair<double, uint32_t>, decltype(before)> heap(before);
  for (uint32_t p = 0; p < n; ++p) {
    for (uint32_t q : neighbours[p]) add(p, q, float(redundancy_term(rects[p], rects[q])));
    key[p] = redundancy(sum[p], sets[p].size());
    heap.insert({key[p], p});
  }
  std::vector<bool> in_heap(n, true);
  std::vector<uint32_t> kept;
  while (!heap.empty()) {
    const uint32_t p = heap.begin()->second;
    heap.erase(heap.begin());
    in_heap[p] = false;
    std::vector<uint32_t> np;
    for (const auto& e : sets[p]) np.push_back(e.first);
    if (!enclosed(rects, p, np)) {
      kept.push_back(p);
      continue;
    }
    std::vector<uint32_t> live, out;
    for (uint32_t q : np) (in_heap[q] ? live : out).push_back(q);
    for (size_t i = 0; i < live.size(); ++i) {
      const uint32_t q1 = live[i];
      auto& s1 = sets[q1];
      const auto at_p = std::find_if(s1.begin(), s1.end(), [p](const auto& e) { return e.first == p; });
      sum[q1] -= at_p->second;
      *at_p = s1.back();
      s1.pop_back();
      std::vector<uint32_t> offered(live.begin() + ptrdiff_t(i) + 1, live.end());
      offered.insert(offered.end(), out.begin(), out.end());
      for (uint32_t q2 : offered) {
        if (std::find_if(s1.begin(), s1.end(), [q2](const auto& e) { return e.first == q2; }) != s1.end()) continue;
        if (!overlaps(rects[q1], rects[q2])) continue;
        const float term = float(redundancy_term(rects[q1], rects[q2]));
        add(q1, q2, term);
        if (in_heap[q2]) add(q2, q1, term);
      }
    }
    for (uint32_t q : live) {
      heap.erase({key[q], q});
      key[q] = redundancy(sum[q], sets[q].size());
      heap.insert({key[q], q});
    }
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

// The fast loop (components apart, breadth-first numbering, pairs already looked at
// remembered in a bit matrix or in lists, each initial term computed once) keeps exactly what
// the plain one keeps: on a plane, where every key ties, on a sphere's six patches, on a mesh
// and on the teapot's 32 patches. Each case runs twice: with every component in a matrix, and
// with none (a limit of 0 DPs).
TEST(Simplify, KeepsWhatThePlainLoopKeeps) {
  const auto check = [](const std::vector<DifferentialPoint>& given, const auto& neighbours_of, const char* what) {
    const std::vector<DifferentialPoint> dps = shrink_rectangles(given, kSimplifyShrink);
    const std::vector<std::vector<uint32_t>> neighbours = neighbours_of(dps);
    const std::vector<uint32_t> plain = plain_simplify(dps, neighbours);
    EXPECT_LT(plain.size(), dps.size()) << what;
    for (size_t limit : {dps.size(), size_t(0)})
      EXPECT_EQ(simplify(dps, neighbours, {}, limit), plain) << what << ", pair matrix up to " << limit << " DPs";
  };
  for (int ring : {1, 2}) {
    check(plane_grid(15, 0.01, 0.04), [&](const auto& d) { return grid_neighbours(d, 15, ring); }, "plane");
    const CubeSphere c = cube_sphere(1.0, 14, 0.02, 0.3);
    check(c.dps, [&](const auto& d) { return grid_neighbours(d, c.grid, ring); }, "sphere");
  }
  const analytic::AnalyticMesh m = analytic::sphere(1.0, 1500, true);
  check(exact_sphere_dps(m), [&](const auto& d) { return mesh_neighbours(d, m.mesh); }, "mesh");

  const std::string bytes = read_test_model("teapot.bpt");
  BuildOptions options;
  options.grid = 16;
  options.simplify = false;
  const BuildResult build = build_differential_points(bytes, "teapot.bpt", options);
  check(build.dps, [&](const auto& d) { return grid_neighbours(d, build.grid, 1); }, "teapot");
}

// The real thing at a small grid: every patch boundary, the collapsed lid tip and bottom
// centre, the handle and spout.
TEST(Simplify, TeapotStaysHoleFree) {
  const std::string bytes = read_test_model("teapot.bpt");
  BuildOptions options;
  options.grid = 24;
  options.simplify = false;  // this test simplifies the samples itself
  const BuildResult build = build_differential_points(bytes, "teapot.bpt", options);
  const std::vector<OrientedPoint> samples = dense_patch_samples(read_bpt(bytes, "teapot.bpt"), 3 * options.grid);
  ASSERT_TRUE(uncovered_samples(build.dps, samples).empty());
  for (int ring : {1, 2}) {
    const std::vector<uint32_t> kept = simplify_parametric(build.dps, build.grid, ring);
    EXPECT_LT(kept.size(), build.dps.size() / 2) << ring;
    EXPECT_TRUE(uncovered_samples(subset(build.dps, kept), samples).empty()) << ring;
  }
}

// The scanned and modelled meshes at the defaults: every face sample covered, before and
// after simplification. Counted by winding, the bunny also has samples on folded faces
// (coverage.h, SampleSide): no outward DP takes them that way, and they are the only ones
// the two counts disagree on.
TEST(Simplify, MeshModelsStayHoleFree) {
  for (const char* file : {"spot.obj", "fandisk.obj", "stanford-bunny.obj"}) {
    const std::string bytes = read_test_model(file);
    BuildOptions options;
    options.simplify = false;  // simplified below, to check both sets
    const BuildResult build = build_differential_points(bytes, file, options);
    MeshReadReport report;
    TriMesh mesh = read_mesh(bytes, file, &report);
    orient_outward(mesh);
    const std::vector<OrientedPoint> samples = dense_mesh_samples(mesh);
    EXPECT_TRUE(uncovered_samples(build.dps, samples).empty()) << file;
    const std::vector<uint32_t> kept = simplify_mesh(build.dps, mesh, kSimplifyShrink);
    EXPECT_LT(kept.size(), build.dps.size()) << file;
    EXPECT_TRUE(uncovered_samples(subset(build.dps, kept), samples).empty()) << file;
    const std::vector<OrientedPoint> by_winding = dense_mesh_samples(mesh, SampleSide::kWinding);
    ASSERT_EQ(by_winding.size(), samples.size());
    const std::vector<size_t> folded = uncovered_samples(build.dps, by_winding);
    EXPECT_EQ(folded.empty(), std::string(file) != "stanford-bunny.obj") << file;
    for (size_t k : folded) EXPECT_LT(by_winding[k].n.dot(samples[k].n), 0.0) << file;
  }
}

// ---------------------------------------------------------------------------------------
// Coverage

TEST(Coverage, FullPlaneAndSphereAreCovered) {
  EXPECT_TRUE(uncovered_samples(plane_grid(11, 1.0, 0.5), plane_samples(40, 10.0)).empty());
  const CubeSphere c = cube_sphere(2.0, 12, 0.05, 1.0);
  EXPECT_TRUE(uncovered_samples(c.dps, sphere_samples(2.0, 40)).empty());
}

TEST(Coverage, DeletingTheMiddleOfASparseSetLeavesAHole) {
  // Spacing 1, half-size 0.6: neighbours reach 0.4 into the middle cell from each side.
  const std::vector<DifferentialPoint> dps = plane_grid(5, 1.0, 0.6);
  const std::vector<OrientedPoint> samples = plane_samples(40, 4.0);
  ASSERT_TRUE(uncovered_samples(dps, samples).empty());
  const std::vector<size_t> holes = uncovered_samples(subset(dps, all_but(dps.size(), 12)), samples);
  ASSERT_FALSE(holes.empty());
  for (size_t k : holes) {
    EXPECT_LT(std::abs(samples[k].x.x() - 2.0), 0.4);
    EXPECT_LT(std::abs(samples[k].x.y() - 2.0), 0.4);
  }
  // Removing a corner DP uncovers the corner.
  EXPECT_FALSE(uncovered_samples(subset(dps, all_but(dps.size(), 0)), samples).empty());
}

TEST(Coverage, SideAndDepthMatter) {
  const std::vector<DifferentialPoint> one = {flat_dp(0, 0, 1, 1)};
  EXPECT_TRUE(uncovered_samples(one, {{Vec3(0.9, -0.9, 0.2), Vec3::UnitZ()}}).empty());
  EXPECT_EQ(uncovered_samples(one, {{Vec3(0.9, -0.9, 0.2), -Vec3::UnitZ()}}).size(), 1u);  // back side
  EXPECT_EQ(uncovered_samples(one, {{Vec3(0, 0, 0.6), Vec3::UnitZ()}}).size(), 1u);        // too far off
  EXPECT_EQ(uncovered_samples(one, {{Vec3(1.1, 0, 0), Vec3::UnitZ()}}).size(), 1u);        // outside r_p
  EXPECT_EQ(uncovered_samples({}, {{Vec3::Zero(), Vec3::UnitZ()}}).size(), 1u);
}

TEST(Coverage, DenseSamplesOfPatchesAndTriangles) {
  // A bilinear patch over [0, 2] × [0, 1] in z = 0: cell centres, normal Su × Sv = +z.
  NurbsSurface s;
  s.degree_u = s.degree_v = 1;
  s.count_u = s.count_v = 2;
  s.knots_u = s.knots_v = {0, 0, 1, 1};
  s.control = {{0, 0, 0, 1}, {2, 0, 0, 1}, {0, 1, 0, 1}, {2, 1, 0, 1}};
  const std::vector<OrientedPoint> grid = dense_patch_samples({s}, 4);
  ASSERT_EQ(grid.size(), 16u);
  EXPECT_NEAR((grid[0].x - Vec3(0.25, 0.125, 0)).norm(), 0.0, 1e-15);
  for (const OrientedPoint& y : grid) EXPECT_NEAR((y.n - Vec3::UnitZ()).norm(), 0.0, 1e-15);
  // Everything collapsed to one point: no tangent plane anywhere, nothing sampled.
  NurbsSurface point = s;
  for (auto& c : point.control) c = {1, 1, 1, 1};
  EXPECT_TRUE(dense_patch_samples({point}, 4).empty());

  TriMesh mesh;
  const auto a = mesh.add_vertex({0, 0, 0}), b = mesh.add_vertex({1, 0, 0}), c = mesh.add_vertex({0, 1, 0});
  mesh.add_face(a, b, c);
  orient_outward(mesh);
  const std::vector<OrientedPoint> tri = dense_mesh_samples(mesh);
  ASSERT_EQ(tri.size(), 4u);
  EXPECT_NEAR((tri[0].x - Vec3(1, 1, 0) / 3).norm(), 0.0, 1e-15);
  for (const OrientedPoint& y : tri) {
    EXPECT_EQ(y.n, Vec3::UnitZ());  // counter-clockwise from +z
    EXPECT_GT(y.x.x(), 0.0);
    EXPECT_GT(y.x.y(), 0.0);
    EXPECT_LT(y.x.x() + y.x.y(), 1.0);
  }

  // Vertex normals against the winding (+z): one opposed corner leaves the face as wound;
  // two make it folded, and its samples take the interpolated vertex normals.
  mesh.set_normal(a, TriMesh::Normal(0, 0, -1));
  for (const OrientedPoint& y : dense_mesh_samples(mesh)) EXPECT_EQ(y.n, Vec3::UnitZ());
  mesh.set_normal(b, TriMesh::Normal(0, 0.6, -0.8));
  const std::vector<OrientedPoint> unfolded = dense_mesh_samples(mesh);
  const Vec3 at_centroid = Vec3(0, 0.6, -1.8 + 1).normalized();  // (n_a + n_b + n_c) / 3, normalised
  EXPECT_NEAR((unfolded[0].n - at_centroid).norm(), 0.0, 1e-15);
  for (const OrientedPoint& y : unfolded) EXPECT_NEAR(y.n.norm(), 1.0, 1e-15);
  for (const OrientedPoint& y : dense_mesh_samples(mesh, SampleSide::kWinding)) EXPECT_EQ(y.n, Vec3::UnitZ());
}

}  // namespace
}  // namespace dp
