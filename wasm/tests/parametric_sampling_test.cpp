#include "parametric_sampling.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <cmath>

#include "input_error.h"
#include "patch_readers.h"
#include "test_files.h"

namespace dp {
namespace {

const double kHalfSqrt2 = std::sqrt(0.5);

// A rational quadratic curve in a plane: control (a, b) and weight per point, with knots.
struct PlanarCurve {
  std::vector<Eigen::Vector3d> points;  // (a, b, w)
  std::vector<double> knots;
  int degree = 2;
};

// The exact unit circle: 9 control points on the square [-1, 1]², corner weights √2/2.
PlanarCurve unit_circle() {
  PlanarCurve c;
  const double sq[9][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  for (int i = 0; i < 9; ++i) c.points.emplace_back(sq[i][0], sq[i][1], i % 2 ? kHalfSqrt2 : 1.0);
  c.knots = {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1};
  return c;
}

// Surface of revolution about z (The NURBS Book, A8.1): u runs counter-clockwise round the
// unit circle, v along the (ρ, z) profile; P_ij = (ρ_j cx_i, ρ_j cy_i, z_j), w_ij = w_i w_j.
NurbsSurface revolve(const PlanarCurve& profile) {
  const PlanarCurve circle = unit_circle();
  NurbsSurface s;
  s.degree_u = 2;
  s.degree_v = profile.degree;
  s.count_u = int(circle.points.size());
  s.count_v = int(profile.points.size());
  s.knots_u = circle.knots;
  s.knots_v = profile.knots;
  for (const Eigen::Vector3d& p : profile.points)
    for (const Eigen::Vector3d& c : circle.points)
      s.control.emplace_back(p.x() * c.x(), p.x() * c.y(), p.y(), p.z() * c.z());
  return s;
}

NurbsSurface sphere(double r) {
  PlanarCurve half;  // south pole to north pole through (r, 0)
  half.points = {{0, -r, 1}, {r, -r, kHalfSqrt2}, {r, 0, 1}, {r, r, kHalfSqrt2}, {0, r, 1}};
  half.knots = {0, 0, 0, 0.5, 0.5, 1, 1, 1};
  return revolve(half);
}

NurbsSurface cylinder(double r, double height) {
  PlanarCurve line;
  line.degree = 1;
  line.points = {{r, 0, 1}, {r, height, 1}};
  line.knots = {0, 0, 1, 1};
  return revolve(line);
}

// Tube radius r round a circle of radius R; the tube angle φ starts at the outer equator.
NurbsSurface torus(double big_r, double r) {
  PlanarCurve tube = unit_circle();
  for (Eigen::Vector3d& p : tube.points) p.head<2>() = Eigen::Vector2d(big_r, 0) + r * p.head<2>();
  return revolve(tube);
}

void expect_orthonormal(const PrincipalFrame& f, double tol = 1e-12) {
  EXPECT_NEAR(f.n.norm(), 1, tol);
  EXPECT_NEAR(f.u.norm(), 1, tol);
  EXPECT_NEAR(f.v.norm(), 1, tol);
  EXPECT_NEAR(f.u.dot(f.n), 0, tol);
  EXPECT_LT((f.u.cross(f.v) - f.n).norm(), tol);
  EXPECT_GE(std::abs(f.ku), std::abs(f.kv));
}

const std::vector<std::pair<double, double>> kInteriorParams = {
    {0.03, 0.2}, {0.13, 0.37}, {0.25, 0.5}, {0.4, 0.61}, {0.58, 0.8}, {0.77, 0.12}, {0.91, 0.95}};

TEST(ParametricSampling, SphereIsUmbilicWithExactCurvature) {
  const double R = 2.5;
  const NurbsSurface s = sphere(R);
  for (auto [u, v] : kInteriorParams) {
    const SurfaceDerivatives d = nurbs_derivatives(s, u, v);
    EXPECT_NEAR(d.S.norm(), R, 1e-12);
    const PrincipalFrame f = principal_frame(d);
    expect_orthonormal(f);
    EXPECT_LT((f.n - d.S / R).norm(), 1e-12) << "normal points out of the sphere";
    EXPECT_NEAR(f.ku, -1 / R, 1e-9);
    EXPECT_NEAR(f.kv, -1 / R, 1e-9);
    // Umbilic rule: u is the projection of the axis with the smallest |n_i|.
    int axis = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(f.n[i]) < std::abs(f.n[axis])) axis = i;
    const Vec3 e = Vec3::Unit(axis);
    EXPECT_LT((f.u - (e - e.dot(f.n) * f.n).normalized()).norm(), 1e-12);
  }
}

TEST(ParametricSampling, CylinderCurvesRoundAndIsStraightAlong) {
  const double R = 0.7;
  const NurbsSurface s = cylinder(R, 3);
  for (auto [u, v] : kInteriorParams) {
    const SurfaceDerivatives d = nurbs_derivatives(s, u, v);
    const PrincipalFrame f = principal_frame(d);
    expect_orthonormal(f);
    const Vec3 radial = Vec3(d.S.x(), d.S.y(), 0) / R;
    EXPECT_LT((f.n - radial).norm(), 1e-12);
    EXPECT_NEAR(f.ku, -1 / R, 1e-9);
    EXPECT_NEAR(f.kv, 0, 1e-9);
    EXPECT_NEAR(f.u.z(), 0, 1e-9) << "u runs round the circumference";
    EXPECT_NEAR(std::abs(f.v.z()), 1, 1e-9) << "v runs along the axis";
  }
}

TEST(ParametricSampling, TorusCurvaturesAtOuterTopAndInnerPoints) {
  const double R = 3, r = 1;
  const NurbsSurface s = torus(R, r);
  std::vector<std::pair<double, double>> params = kInteriorParams;
  // Outer equator (φ = 0), top (φ = π/2) and inner equator (φ = π) exactly.
  params.insert(params.end(), {{0.1, 0.0}, {0.6, 0.25}, {0.35, 0.5}});
  for (auto [u, v] : params) {
    const SurfaceDerivatives d = nurbs_derivatives(s, u, v);
    const PrincipalFrame f = principal_frame(d);
    expect_orthonormal(f);
    const double rho = std::hypot(d.S.x(), d.S.y());
    const double phi = std::atan2(d.S.z(), rho - R);
    const Vec3 e_rho(d.S.x() / rho, d.S.y() / rho, 0);
    const Vec3 e_theta(-e_rho.y(), e_rho.x(), 0);
    EXPECT_NEAR(std::hypot(rho - R, d.S.z()), r, 1e-12);
    EXPECT_LT((f.n - (std::cos(phi) * e_rho + std::sin(phi) * Vec3::UnitZ())).norm(), 1e-12);
    // Outward normal: the tube bends away from n by 1/r, the ring by cos φ/(R + r cos φ).
    EXPECT_NEAR(f.ku, -1 / r, 1e-9) << "phi " << phi;
    EXPECT_NEAR(f.kv, -std::cos(phi) / (R + r * std::cos(phi)), 1e-9) << "phi " << phi;
    EXPECT_NEAR(f.u.dot(e_theta), 0, 1e-9) << "u runs round the tube";
    EXPECT_NEAR(std::abs(f.v.dot(e_theta)), 1, 1e-9) << "v runs round the ring";
  }
}

// z = x² − y² on [-1, 1]² as a biquadratic Bézier patch (x = 2s − 1, y = 2t − 1).
NurbsSurface saddle() {
  NurbsSurface s;
  s.degree_u = s.degree_v = 2;
  s.count_u = s.count_v = 3;
  s.knots_u = s.knots_v = {0, 0, 0, 1, 1, 1};
  const double coord[3] = {-1, 0, 1}, square[3] = {1, -1, 1};  // Bernstein coefficients of x, x²
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) s.control.emplace_back(coord[i], coord[j], square[i] - square[j], 1);
  return s;
}

TEST(ParametricSampling, SaddleMatchesMongePatchCurvatures) {
  const NurbsSurface s = saddle();
  for (auto [x, y] : std::vector<std::pair<double, double>>{{0.1, 0.05}, {-0.2, 0.15}, {0.03, -0.3}}) {
    const SurfaceDerivatives d = nurbs_derivatives(s, (x + 1) / 2, (y + 1) / 2);
    ASSERT_LT((d.S - Vec3(x, y, x * x - y * y)).norm(), 1e-14);
    const PrincipalFrame f = principal_frame(d);
    expect_orthonormal(f);
    // Monge patch f = x² − y², upward normal (−f_x, −f_y, 1)/W.
    const double fx = 2 * x, fy = -2 * y, W = std::sqrt(1 + fx * fx + fy * fy);
    const double E = 1 + fx * fx, F = fx * fy, G = 1 + fy * fy, L = 2 / W, M = 0, N = -2 / W;
    const double K = (L * N - M * M) / (E * G - F * F);
    const double H = (E * N + G * L - 2 * F * M) / (2 * (E * G - F * F));
    const double k1 = H + std::sqrt(H * H - K), k2 = H - std::sqrt(H * H - K);
    const double kmax = std::abs(k1) >= std::abs(k2) ? k1 : k2, kmin = kmax == k1 ? k2 : k1;
    EXPECT_LT((f.n - Vec3(-fx, -fy, 1) / W).norm(), 1e-12);
    EXPECT_NEAR(f.ku, kmax, 1e-12);
    EXPECT_NEAR(f.kv, kmin, 1e-12);
    // The directions are principal: their normal curvatures II(t)/I(t) are ku and kv
    // (in the Monge parametrisation a tangent t has parameter coordinates (t_x, t_y)).
    auto normal_curvature = [&](const Vec3& t) {
      return (L * t.x() * t.x() + 2 * M * t.x() * t.y() + N * t.y() * t.y()) /
             (E * t.x() * t.x() + 2 * F * t.x() * t.y() + G * t.y() * t.y());
    };
    EXPECT_NEAR(normal_curvature(f.u), f.ku, 1e-12);
    EXPECT_NEAR(normal_curvature(f.v), f.kv, 1e-12);
  }
  // At the origin |k| = 2 both ways, along the axes.
  const PrincipalFrame f0 = principal_frame(nurbs_derivatives(s, 0.5, 0.5));
  EXPECT_NEAR(f0.ku, -f0.kv, 1e-12);
  EXPECT_NEAR(std::abs(f0.ku), 2, 1e-12);
  EXPECT_NEAR(std::abs(f0.u.x()) + std::abs(f0.u.y()), 1, 1e-12);
}

// On a skewed rational patch (F ≠ 0, non-uniform weights) the frame agrees with the
// classical H = (EN − 2FM + GL)/(2(EG − F²)), K = (LN − M²)/(EG − F²), and the normal
// curvature II(t)/I(t) along u and v is ku and kv.
TEST(ParametricSampling, GeneralPatchMatchesFundamentalFormFormulas) {
  NurbsSurface s;
  s.count_u = s.count_v = 4;
  s.knots_u = s.knots_v = {0, 0, 0, 0, 1, 1, 1, 1};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      s.control.emplace_back(i + 0.6 * j, j + 0.2 * std::sin(i), 0.4 * std::cos(1.3 * i + 0.7 * j) * (i - j),
                             0.7 + 0.25 * std::cos(2.1 * i * j));
  for (auto [u, v] : kInteriorParams) {
    const SurfaceDerivatives d = nurbs_derivatives(s, u, v);
    const PrincipalFrame f = principal_frame(d);
    expect_orthonormal(f);
    const double E = d.Su.dot(d.Su), F = d.Su.dot(d.Sv), G = d.Sv.dot(d.Sv);
    const double L = d.Suu.dot(f.n), M = d.Suv.dot(f.n), N = d.Svv.dot(f.n);
    const double H = (E * N - 2 * F * M + G * L) / (2 * (E * G - F * F));
    const double K = (L * N - M * M) / (E * G - F * F);
    EXPECT_NEAR(f.ku + f.kv, 2 * H, 1e-10 * (1 + std::abs(H)));
    EXPECT_NEAR(f.ku * f.kv, K, 1e-10 * (1 + std::abs(K)));
    EXPECT_LT((f.n - d.Su.cross(d.Sv).normalized()).norm(), 1e-14);
    auto normal_curvature = [&](const Vec3& t) {
      Eigen::Matrix<double, 3, 2> J;
      J << d.Su, d.Sv;
      const Eigen::Vector2d ab = (J.transpose() * J).ldlt().solve(J.transpose() * t);
      const double a = ab.x(), b = ab.y();
      return (L * a * a + 2 * M * a * b + N * b * b) / (E * a * a + 2 * F * a * b + G * b * b);
    };
    EXPECT_NEAR(normal_curvature(f.u), f.ku, 1e-10 * (1 + std::abs(f.ku)));
    EXPECT_NEAR(normal_curvature(f.v), f.kv, 1e-10 * (1 + std::abs(f.ku)));
  }
}

// A planar bicubic patch with uneven control spacing (so Suv ≠ 0): every point is a flat umbilic.
NurbsSurface plane(const Vec3& origin, const Vec3& a, const Vec3& b) {
  NurbsSurface s;
  s.count_u = s.count_v = 4;
  s.knots_u = s.knots_v = {0, 0, 0, 0, 1, 1, 1, 1};
  const double su[4] = {0, 0.2, 0.9, 1.3}, sv[4] = {0, 0.6, 0.7, 1.1};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const Vec3 p = origin + (su[i] + 0.1 * j * j) * a + (sv[j] + 0.05 * i) * b;
      s.control.emplace_back(p.x(), p.y(), p.z(), 1);
    }
  return s;
}

TEST(ParametricSampling, FlatUmbilicTakesTheLongestAxisProjection) {
  struct Case {
    Vec3 a, b;
    Vec3 axis;  // the axis that projects longest onto the plane
  };
  const std::vector<Case> cases = {
      {Vec3(1, 0, -0.2), Vec3(0, 1, -0.6), Vec3::UnitX()},   // n ∝ (0.2, 0.6, 1)
      {Vec3(0.3, 0, -1), Vec3(0, 1, 0.1), Vec3::UnitY()},    // n ∝ (1, -0.03, 0.3)
      {Vec3(1, 0.4, 0), Vec3(0, 0.3, 1), Vec3::UnitZ()},     // n ∝ (0.4, -1, 0.3)
  };
  for (const Case& c : cases) {
    const NurbsSurface s = plane(Vec3(0.3, -2, 5), c.a, c.b);
    for (auto [u, v] : kInteriorParams) {
      const PrincipalFrame f = principal_frame(nurbs_derivatives(s, u, v));
      expect_orthonormal(f);
      EXPECT_LT((f.n - c.a.cross(c.b).normalized()).norm(), 1e-12);
      EXPECT_EQ(f.ku, 0.0);
      EXPECT_EQ(f.kv, 0.0);
      EXPECT_EQ(shape_ratio(f), 1.0);
      const Vec3 want = (c.axis - c.axis.dot(f.n) * f.n).normalized();
      EXPECT_LT((f.u - want).norm(), 1e-12) << "u = " << f.u.transpose();
    }
  }
}

TEST(ParametricSampling, GridCoversTheDomainEdgesIncluded) {
  NurbsSurface s = cylinder(1, 2);
  s.u0 = 0.1;
  s.u1 = 0.6;
  s.v0 = 0.25;
  s.v1 = 0.75;
  std::vector<std::pair<size_t, size_t>> calls;
  const auto samples =
      sample_patches({s, s, s}, 5, [&](size_t done, size_t total) { calls.emplace_back(done, total); });
  ASSERT_EQ(samples.size(), 3u * 25u);
  EXPECT_EQ(calls, (std::vector<std::pair<size_t, size_t>>{{1, 3}, {2, 3}, {3, 3}}));
  for (const SurfaceSample& x : samples) {
    const double u = s.u0 + x.src.i / 4.0 * (s.u1 - s.u0), v = s.v0 + x.src.j / 4.0 * (s.v1 - s.v0);
    EXPECT_LT((x.x - nurbs_derivatives(s, u, v).S).norm(), 1e-14);
    EXPECT_GE(x.src.patch, 0);
    EXPECT_LT(x.src.patch, 3);
  }
  EXPECT_EQ(samples.back().src.patch, 2);
  EXPECT_EQ(samples.back().src.i, 4);
  EXPECT_EQ(samples.back().src.j, 4);
  EXPECT_LT((samples.back().x - nurbs_derivatives(s, s.u1, s.v1).S).norm(), 1e-15);
}

TEST(ParametricSampling, RejectsBadGridsAndHugeTotals) {
  const NurbsSurface s = cylinder(1, 1);
  EXPECT_THROW(sample_patches({s}, 1), InputError);
  EXPECT_THROW(sample_patches({s}, 0), InputError);
  EXPECT_THROW(sample_patches({s}, 5000), InputError);
  try {
    sample_patches(std::vector<NurbsSurface>(4, s), 4000);
    ADD_FAILURE() << "64M samples accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than"), std::string::npos) << e.what();
  }
  NurbsSurface bad = s;
  bad.control[3].w() = -1;
  EXPECT_THROW(sample_patches({bad}, 3), InputError);
}

TEST(ParametricSampling, SpherePolesTakeTheLimitFrame) {
  const double R = 1.5;
  const int grid = 9;
  const auto samples = sample_patches({sphere(R)}, grid);
  for (const SurfaceSample& x : samples) {
    expect_orthonormal(x.frame, 1e-9);
    EXPECT_LT((x.frame.n - x.x / R).norm(), 1e-4) << "at " << x.x.transpose();
    EXPECT_NEAR(x.frame.ku, -1 / R, 1e-6);
    EXPECT_NEAR(x.frame.kv, -1 / R, 1e-6);
  }
  // j = 0 and j = grid − 1 are the south and north poles.
  EXPECT_LT((samples.front().frame.n - Vec3(0, 0, -1)).norm(), 1e-4);
  EXPECT_LT((samples.back().frame.n - Vec3(0, 0, 1)).norm(), 1e-4);
}

TEST(ParametricSampling, FullyDegeneratePatchIsAnInputError) {
  NurbsSurface s = cylinder(1, 1);
  for (Eigen::Vector4d& c : s.control) c.head<3>() = Vec3(1, 2, 3);
  EXPECT_THROW(sample_patches({s}, 3), InputError);
}

std::vector<NurbsSurface> teapot() {
  return read_bpt(read_test_model("teapot.bpt"), "teapot.bpt");
}

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
}

// The teapot's lid tip (0, 0, 3.15) and bottom centre (0, 0, 0) are edges of four patches
// each collapsed to a point: there Su = 0 and the frame is the limit from inside.
TEST(ParametricSampling, TeapotDegeneratePointsHaveWellDefinedFrames) {
  const int grid = 70;
  const std::vector<NurbsSurface> patches = teapot();
  const auto samples = sample_patches(patches, grid);
  ASSERT_EQ(samples.size(), 156800u);
  auto at = [&](int patch, int i, int j) -> const SurfaceSample& {
    return samples[size_t(patch) * grid * grid + size_t(j) * grid + size_t(i)];
  };
  for (const SurfaceSample& x : samples) {
    ASSERT_TRUE(x.x.allFinite() && x.frame.n.allFinite() && x.frame.u.allFinite() &&
                x.frame.v.allFinite() && std::isfinite(x.frame.ku) && std::isfinite(x.frame.kv))
        << "patch " << x.src.patch << " (" << x.src.i << ", " << x.src.j << ")";
    expect_orthonormal(x.frame, 1e-9);
  }
  int tips = 0, bottoms = 0;
  for (const SurfaceSample& x : samples) {
    const bool tip = (x.x - Vec3(0, 0, 3.15)).norm() < 1e-12;
    const bool bottom = x.x.norm() < 1e-12;
    if (!tip && !bottom) continue;
    (tip ? tips : bottoms)++;
    ASSERT_EQ(x.src.j, 0) << "the collapsed edge is v = 0";
    EXPECT_LT(angle_deg(x.frame.n, Vec3(0, 0, tip ? 1 : -1)), 0.01) << x.frame.n.transpose();
    const SurfaceSample& next = at(x.src.patch, x.src.i, 1);
    EXPECT_LT(angle_deg(x.frame.n, next.frame.n), 10) << "patch " << x.src.patch << " i " << x.src.i;
    EXPECT_LT(std::abs(x.frame.ku), 10 * std::abs(next.frame.ku) + 1) << "curvature stays bounded";
  }
  EXPECT_EQ(tips, 4 * grid);
  EXPECT_EQ(bottoms, 4 * grid);
}

}  // namespace
}  // namespace dp
