#include "rectangle_size.h"

#include <algorithm>
#include <cmath>

namespace dp {

namespace {
double principal_width(double k, double s, double delta) {
  return k == 0.0 ? delta : std::min(delta, s / std::abs(k));
}

Vec3 to_eigen(const OpenMesh::Vec3d& p) { return {p[0], p[1], p[2]}; }

// m − x after m + t·dir meets the tangent plane (y − x)·n = 0, at t = −(m − x)·n / (dir·n);
// a direction within ~11.5° of the plane (|dir·n| <= 0.2·|dir|) projects orthogonally.
Vec3 tangent_offset(const Vec3& x, const PrincipalFrame& frame, const Vec3& m, const Vec3& dir) {
  const double dn = dir.dot(frame.n);
  const double height = (m - x).dot(frame.n);
  return std::abs(dn) > 0.2 * dir.norm() ? Vec3(m - (height / dn) * dir - x)
                                         : Vec3(m - height * frame.n - x);
}
}  // namespace

Eigen::Vector2d error_bound_extents(double ku, double kv, double eps, double delta) {
  const double s = std::sqrt(2.0 * eps - eps * eps);
  return {principal_width(ku, s, delta), principal_width(kv, s, delta)};
}

Eigen::Vector2d vertex_cell_extents(const TriMesh& mesh, TriMesh::VertexHandle vertex,
                                    const PrincipalFrame& frame) {
  const Vec3 x = to_eigen(mesh.point(vertex));
  Eigen::Vector2d extents = Eigen::Vector2d::Zero();
  const auto hold = [&](const Vec3& m, const Vec3& dir) {
    const Vec3 d = tangent_offset(x, frame, m, dir);
    extents[0] = std::max(extents[0], std::abs(d.dot(frame.u)));
    extents[1] = std::max(extents[1], std::abs(d.dot(frame.v)));
  };
  for (auto heh : mesh.voh_range(vertex)) {
    Vec3 dir = Vec3::Zero();
    for (auto h : {heh, mesh.opposite_halfedge_handle(heh)}) {
      if (!mesh.is_boundary(h)) dir += to_eigen(mesh.normal(mesh.face_handle(h)));
    }
    hold(0.5 * (x + to_eigen(mesh.point(mesh.to_vertex_handle(heh)))), dir);
  }
  for (auto fh : mesh.vf_range(vertex)) {
    Vec3 centroid = Vec3::Zero();
    for (auto fv : mesh.fv_range(fh)) centroid += to_eigen(mesh.point(fv));
    hold(centroid / 3.0, to_eigen(mesh.normal(fh)));
  }
  return extents;
}

DifferentialPoint mesh_vertex_dp(const TriMesh& mesh, TriMesh::VertexHandle vertex, const PrincipalFrame& frame,
                                 double eps, double delta) {
  DifferentialPoint d;
  const auto& p = mesh.point(vertex);
  d.x = {p[0], p[1], p[2]};
  d.frame = frame;
  d.src = {-1, vertex.idx(), 0};
  const Eigen::Vector2d bound = error_bound_extents(frame.ku, frame.kv, eps, delta);
  const Eigen::Vector2d edges = vertex_cell_extents(mesh, vertex, frame);
  d.a = std::max(bound[0], edges[0]);
  d.b = std::max(bound[1], edges[1]);
  d.explicit_size = edges[0] > bound[0] || edges[1] > bound[1];
  if (mesh.has_vertex_colors()) {
    const auto c = mesh.color(vertex);
    d.material.diffuse = {c[0], c[1], c[2]};
  }
  return d;
}

}  // namespace dp
