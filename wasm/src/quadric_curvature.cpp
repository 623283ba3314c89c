// Curvature from a local polynomial height field (an osculating jet, as in Cazals &
// Pouget, "Estimating differential quantities using polynomial fitting of osculating
// jets", SGP 2003), the default estimator.
//
// In the frame (e1, e2, n0) of the vertex normal n0, the neighbours p (the 2-ring, more
// rings where that has too few points) give (x, y, z) = ((p − p0)·e1, (p − p0)·e2,
// (p − p0)·n0), and least squares fits the height field through the vertex
//   z = f(x, y) = a x² + b xy + c y² + d x + e y + (g x³ + h x²y + i xy² + j y³),
// the cubic terms only where there are enough points (they absorb the third-order part
// of the surface, which otherwise biases a, b, c on irregular neighbourhoods). The
// linear terms let the fitted tangent plane differ from the vertex normal's.
// At the origin, with W = sqrt(1 + d² + e²), the fitted surface has normal
// N = (−d, −e, 1)/W (on n0's side), tangents Xx = (1, 0, d), Xy = (0, 1, e) and second
// fundamental form II = [2a b; b 2c]/W, so k(t) = <c'', N> is the sign rule (−1/R on a
// sphere with outward normal). In an orthonormal tangent basis T = (t1, t2) with
// [Xx Xy] = T·A, the shape operator is the symmetric S = A⁻ᵀ II A⁻¹; its eigenpairs are
// the principal curvatures and directions. The frame's normal is N.
//
// Robustness. The fit is only as good as its frame: on irregular meshes (slivers, folded
// triangles) the angle-weighted vertex normal can lie almost in the tangent plane, where
// z = f(x, y) is ill-posed (curvatures off by 10³ on a torus jittered by 0.7 of a cell).
// So the frame is the vertex normal's only where that agrees (within 30°) with the
// one-ring's vector area A = Σ (p_i − p0) × (p_{i+1} − p0) = Σ p_i × p_{i+1}, which does
// not depend on where p0 lies among its neighbours and gives slivers no weight; else A's.
// A fit counts only when the projected neighbours spread in both directions, the normal
// equations are well conditioned and N tilts from the frame's normal by at most 45°
// (else the other frame is tried, then the vertex is taken as flat); where N tilts by more
// than 5°, the jet is fitted again in N's frame (Cazals & Pouget fit in an estimated
// normal's frame for the same reason).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "mesh_curvature.h"

namespace dp {

namespace {

// Columns x², xy, y², x, y, x³, x²y, xy², y³: the leading 9, 5 or 3 of them are the
// cubic jet, the quadric with linear terms, and the quadric alone. Fewest neighbours for
// each: well above the unknowns for the first two, so that noise averages out.
constexpr int kMinPoints[] = {16, 8, 3};
constexpr int kMaxRings = 4;
// Cosines: a fit's frame is good when N is within 5° of it; beyond 45° it is not trusted.
const double kAcceptTilt = std::cos(5.0 * M_PI / 180.0);
const double kTrustTilt = std::cos(45.0 * M_PI / 180.0);
const double kAgree = std::cos(30.0 * M_PI / 180.0);
// Smallest ratio of the projected neighbours' second moments (least over most spread)
// and of the normal equations' LDLT pivots.
constexpr double kMinSpread = 1e-2;
constexpr double kMinPivot = 1e-10;

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

struct JetFit {
  Vec3 n;        // fitted unit normal, on n0's side
  Vec3 dir;      // unit direction of k1
  double k1, k2; // k1 >= k2
};

// Fits the jet to the neighbours' offsets d = p − p0 in the frame of unit normal n0.
// False where the system is ill-conditioned (too few points, or spread along a line).
bool fit_jet(const std::vector<Vec3>& offsets, const Vec3& n0, JetFit& fit) {
  const Vec3 e1 = n0.unitOrthogonal();
  const Vec3 e2 = n0.cross(e1);
  const int count = int(offsets.size());
  if (count < kMinPoints[2]) return false;
  // Local coordinates, scaled by the RMS distance so that the normal equations stay well
  // conditioned whatever the mesh's units.
  double ms = 0.0;
  for (const Vec3& d : offsets) ms += d.squaredNorm();
  if (!(ms > 0.0)) return false;
  const double scale = std::sqrt(count / ms);

  Mat9 ata = Mat9::Zero();
  Vec9 atz = Vec9::Zero();
  for (const Vec3& d : offsets) {
    const double x = scale * d.dot(e1), y = scale * d.dot(e2), z = scale * d.dot(n0);
    const double terms[9] = {x * x, x * y, y * y, x, y, x * x * x, x * x * y, x * y * y, y * y * y};
    const Eigen::Map<const Vec9> row(terms);  // not a comma initializer: this loop is hot
    ata.noalias() += row * row.transpose();
    atz += z * row;
  }
  // Coplanar in projection: the neighbours' (x, y) second moments (Σx², Σxy, Σy², the
  // block of the linear terms) have a small eigenvalue.
  {
    const Eigen::Matrix2d m = ata.block<2, 2>(3, 3);
    const double half_trace = 0.5 * m.trace();
    const double r = std::hypot(0.5 * (m(0, 0) - m(1, 1)), m(0, 1));
    if (!(half_trace - r > kMinSpread * (half_trace + r))) return false;
  }

  // The richest fit the points support: enough of them and a well-conditioned system.
  Vec9 coef = Vec9::Zero();
  auto solve = [&](auto size) {
    constexpr int t = decltype(size)::value;
    coef.setZero();
    const Eigen::LDLT<Eigen::Matrix<double, t, t>> ldlt(ata.topLeftCorner<t, t>());
    const auto dvec = ldlt.vectorD().cwiseAbs();
    if (ldlt.info() != Eigen::Success || !(dvec.minCoeff() > kMinPivot * dvec.maxCoeff())) return false;
    coef.head<t>() = ldlt.solve(atz.head<t>());
    return coef.head<t>().allFinite();
  };
  const bool fitted = (count >= kMinPoints[0] && solve(std::integral_constant<int, 9>())) ||
                      (count >= kMinPoints[1] && solve(std::integral_constant<int, 5>())) ||
                      solve(std::integral_constant<int, 3>());
  if (!fitted) return false;

  // Back to unscaled units: z = f(x) scales second-order terms by `scale`.
  const double a = coef(0) * scale, b = coef(1) * scale, c = coef(2) * scale;
  const double d = coef(3), e = coef(4);
  const double wn = std::sqrt(1.0 + d * d + e * e);
  const Vec3 nl(-d / wn, -e / wn, 1.0 / wn);
  const Vec3 xx(1.0, 0.0, d), xy(0.0, 1.0, e);
  const Vec3 t1 = xx.normalized();
  const Vec3 t2 = nl.cross(t1);
  Eigen::Matrix2d am;
  am << t1.dot(xx), t1.dot(xy), t2.dot(xx), t2.dot(xy);
  Eigen::Matrix2d second;
  second << 2.0 * a, b, b, 2.0 * c;
  second /= wn;
  const Eigen::Matrix2d ainv = am.inverse();
  const Eigen::Matrix2d s = ainv.transpose() * second * ainv;

  // Closed-form 2×2 eigen-decomposition: k1 >= k2, k1's direction at angle theta.
  const double mean = 0.5 * (s(0, 0) + s(1, 1));
  const double radius = std::hypot(0.5 * (s(0, 0) - s(1, 1)), s(0, 1));
  const double theta = 0.5 * std::atan2(2.0 * s(0, 1), s(0, 0) - s(1, 1));
  const Vec3 dir = std::cos(theta) * t1 + std::sin(theta) * t2;
  auto world = [&](const Vec3& v) { return (v.x() * e1 + v.y() * e2 + v.z() * n0).eval(); };
  fit.n = world(nl).normalized();
  fit.dir = world(dir).normalized();
  fit.k1 = mean + radius;
  fit.k2 = mean - radius;
  return std::isfinite(fit.k1) && std::isfinite(fit.k2);
}

// The jet in the frame of `ref`, refitted once in the frame of its normal N where N tilts
// from `ref` by more than kAcceptTilt; false where the frame is too poor (ill-conditioned,
// or N tilts by more than kTrustTilt). The refit is kept if it stays within kTrustTilt.
bool fit_refined(const std::vector<Vec3>& offsets, const Vec3& ref, JetFit& fit) {
  if (!fit_jet(offsets, ref, fit) || fit.n.dot(ref) < kTrustTilt) return false;
  if (fit.n.dot(ref) >= kAcceptTilt) return true;
  JetFit refit;
  if (fit_jet(offsets, fit.n, refit) && refit.n.dot(ref) >= kTrustTilt) fit = refit;
  return true;
}

}  // namespace

std::vector<PrincipalFrame> quadric_curvature(const TriMesh& mesh) {
  std::vector<PrincipalFrame> frames(mesh.n_vertices());
  if (mesh.n_vertices() == 0) return frames;
  auto point = [&](TriMesh::VertexHandle vh) { return Eigen::Map<const Vec3>(mesh.point(vh).data()); };

  Eigen::AlignedBox3d box;
  for (auto vh : mesh.vertices()) box.extend(point(vh));
  // Curvature below this is noise on a flat region (radius 1e8 × the mesh size).
  const double flat = 1e-8 / std::max(box.diagonal().norm(), 1e-300);

  // Reused across vertices: a visit stamp per vertex and the neighbourhood (ring order).
  std::vector<int> stamp(mesh.n_vertices(), -1);
  std::vector<TriMesh::VertexHandle> hood;
  std::vector<Vec3> offsets;
  hood.reserve(128);
  offsets.reserve(128);

  for (auto vh : mesh.vertices()) {
    const Vec3 p0 = point(vh);
    Vec3 vertex_normal = Eigen::Map<const Vec3>(mesh.normal(vh).data());
    vertex_normal = vertex_normal.allFinite() && vertex_normal.norm() > 0.5 ? vertex_normal.normalized() : Vec3::UnitZ();

    // Grow rings until the cubic jet has enough points (or kMaxRings).
    hood.clear();
    hood.push_back(vh);
    stamp[vh.idx()] = vh.idx();
    size_t ring_begin = 0;
    for (int ring = 1; ring <= kMaxRings; ++ring) {
      const size_t ring_end = hood.size();
      for (size_t k = ring_begin; k < ring_end; ++k)
        for (auto w : mesh.vv_range(hood[k]))
          if (stamp[w.idx()] != vh.idx()) {
            stamp[w.idx()] = vh.idx();
            hood.push_back(w);
          }
      ring_begin = ring_end;
      if (ring >= 2 && int(hood.size()) - 1 >= kMinPoints[0]) break;
      if (hood.size() == ring_end) break;  // the component is exhausted
    }
    offsets.clear();
    for (size_t k = 1; k < hood.size(); ++k) offsets.push_back(point(hood[k]) - p0);

    // Fit in the vertex normal's frame where it agrees with the one-ring's vector area,
    // else in the frame of the vector area (see the top of the file).
    Vec3 area = Vec3::Zero();
    for (auto h : mesh.voh_range(vh))
      if (mesh.face_handle(h).is_valid())
        area += (point(mesh.to_vertex_handle(h)) - p0).cross(point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h))) - p0);
    const Vec3 robust = area.norm() > 0.0 ? area.normalized() : vertex_normal;
    const bool agree = vertex_normal.dot(robust) >= kAgree;
    JetFit fit;
    bool fitted = fit_refined(offsets, agree ? vertex_normal : robust, fit);
    if (!fitted && agree) fitted = fit_refined(offsets, robust, fit);
    if (!fitted) {  // isolated vertex, or neighbours on a line: a flat point
      frames[vh.idx()] = principal_frame_from_curvatures(vertex_normal, vertex_normal.unitOrthogonal(), 0.0, 0.0, flat);
      continue;
    }
    frames[vh.idx()] = principal_frame_from_curvatures(fit.n, fit.dir, fit.k1, fit.k2, flat);
  }
  return frames;
}

}  // namespace dp
