// Taubin, "Estimating the tensor of curvature of a surface from a polyhedral
// approximation", ICCV 1995 — the estimator the paper names (SPEC §4).
//
// At vertex i with unit normal N (the mesh's vertex normal), each one-ring neighbour j
// gives a normal-curvature sample along the tangent T_ij, the normalised projection of
// v_j − v_i onto the tangent plane:
//   k_ij = 2 N·(v_j − v_i) / |v_j − v_i|²
// (the circle through v_j tangent to the plane at v_i; on a sphere with outward N this is
// −1/R, the sign rule <c'', N>). With weights w_ij proportional to the area of the faces
// on edge ij, summing to 1,
//   M = Σ_j w_ij k_ij T_ij T_ijᵀ.
// The Householder reflection Q = I − 2WWᵀ, W ∝ E1 ± N, maps N to ∓E1, so QᵀMQ has a
// zero first row and column; its lower 2×2 block has eigenvalues m1, m2, with
//   k1 = 3m1 − m2,  k2 = 3m2 − m1
// and the eigenvectors (in Q's last two columns) are the principal directions.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include <OpenMesh/Core/Utils/PropertyManager.hh>

#include "mesh_curvature.h"

namespace dp {

std::vector<PrincipalFrame> taubin_curvature(const TriMesh& mesh) {
  std::vector<PrincipalFrame> frames(mesh.n_vertices());
  if (mesh.n_vertices() == 0) return frames;
  auto point = [&](TriMesh::VertexHandle vh) { return Eigen::Map<const Vec3>(mesh.point(vh).data()); };

  OpenMesh::FProp<double> area(0.0, mesh);
  for (auto fh : mesh.faces()) {
    auto h = mesh.halfedge_handle(fh);
    const Vec3 a = point(mesh.from_vertex_handle(h));
    const Vec3 b = point(mesh.to_vertex_handle(h));
    const Vec3 c = point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
    area[fh] = 0.5 * (b - a).cross(c - a).norm();
  }
  Eigen::AlignedBox3d box;
  for (auto vh : mesh.vertices()) box.extend(point(vh));
  // Curvature below this is noise on a flat region (radius 1e8 × the mesh size).
  const double flat = 1e-8 / std::max(box.diagonal().norm(), 1e-300);

  for (auto vh : mesh.vertices()) {
    const Vec3 pi = point(vh);
    Vec3 n = Eigen::Map<const Vec3>(mesh.normal(vh).data());
    n = n.allFinite() && n.norm() > 0.5 ? n.normalized() : Vec3::UnitZ();

    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    double wsum = 0.0;
    for (int pass = 0; pass < 2 && wsum == 0.0; ++pass) {
      // Pass 1 weighs by face area; pass 2, only where every face is degenerate, uniformly.
      m.setZero();
      for (auto h : mesh.voh_range(vh)) {
        const Vec3 d = point(mesh.to_vertex_handle(h)) - pi;
        const double d2 = d.squaredNorm();
        const Vec3 t = d - d.dot(n) * n;
        const double tn = t.norm();
        if (d2 == 0.0 || tn <= 1e-12 * std::sqrt(d2)) continue;
        double w = 1.0;
        if (pass == 0) {
          const auto f0 = mesh.face_handle(h);
          const auto f1 = mesh.face_handle(mesh.opposite_halfedge_handle(h));
          w = (f0.is_valid() ? area[f0] : 0.0) + (f1.is_valid() ? area[f1] : 0.0);
        }
        const double k = 2.0 * n.dot(d) / d2;
        m += (w * k / (tn * tn)) * t * t.transpose();
        wsum += w;
      }
    }
    if (wsum == 0.0) {  // isolated vertex or no usable neighbour: a flat point
      frames[vh.idx()] = principal_frame_from_curvatures(n, n.unitOrthogonal(), 0.0, 0.0, flat);
      continue;
    }
    m /= wsum;

    // W = (E1 ± N) / |E1 ± N|, the sign that keeps |E1 ± N| away from zero.
    const Vec3 e1 = Vec3::UnitX();
    const Vec3 minus = e1 - n, plus = e1 + n;
    const Vec3 w = (minus.norm() > plus.norm() ? minus : plus).normalized();
    const Eigen::Matrix3d q = Eigen::Matrix3d::Identity() - 2.0 * w * w.transpose();
    const Eigen::Matrix3d qmq = q.transpose() * m * q;
    const double a = qmq(1, 1), b = qmq(1, 2), c = qmq(2, 2);

    // Closed-form 2×2 eigen-decomposition: m1 >= m2, m1's eigenvector at angle theta.
    const double mean = 0.5 * (a + c), radius = std::hypot(0.5 * (a - c), b);
    const double m1 = mean + radius, m2 = mean - radius;
    const double theta = 0.5 * std::atan2(2.0 * b, a - c);
    const Vec3 t1 = std::cos(theta) * q.col(1) + std::sin(theta) * q.col(2);
    frames[vh.idx()] = principal_frame_from_curvatures(n, t1, 3.0 * m1 - m2, 3.0 * m2 - m1, flat);
  }
  return frames;
}

}  // namespace dp
