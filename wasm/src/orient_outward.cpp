// Consistent, outward face orientation and the normals every later stage reads.
//
// Faces joined by a manifold edge already agree: OpenMesh's halfedges cannot represent
// anything else. So the unknowns are one flip bit per patch (faces connected through
// manifold edges). Patches meet only geometrically, where the reader split a non-manifold
// edge or vertex by duplicating vertices: a border edge of one patch with the same end
// positions as a border edge of another. Each such shared edge votes on whether the two
// patches agree (they run along it in opposite directions) or not, and a breadth-first
// pass from the largest patch sets the bits; patches so linked form a group. A closed
// group (no unshared border edge) is flipped when its signed volume
//   V = 1/6 Σ_f det(p0 − c, p1 − c, p2 − c),  c its area centroid,
// is negative. An open group is flipped only when clearly inside out, V < −½·Σ|det|/6
// (a scan with holes, a cup, an open tube); a saddle or a plane (V ≈ 0) keeps its winding.
// Normals: unit face normals (zero for zero-area faces); vertex normals weighted by the
// face angle at the vertex (Thürmer & Wüthrich 1998), which does not depend on how a fan
// is triangulated; a vertex with no usable face takes its neighbours' mean, else +z.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>
#include <vector>

#include <OpenMesh/Core/Utils/PropertyManager.hh>

#include "mesh_curvature.h"

namespace dp {

namespace {

struct PositionHash {
  size_t operator()(const std::array<double, 3>& p) const {
    size_t h = 0;
    for (double c : p) {
      uint64_t bits;
      std::memcpy(&bits, &c, sizeof bits);
      h = h * 0x9E3779B97F4A7C15ull + (bits ^ (bits >> 29));
    }
    return h;
  }
};

}  // namespace

void orient_outward(TriMesh& mesh, OpenGroups open_groups) {
  using FH = TriMesh::FaceHandle;
  using VH = TriMesh::VertexHandle;
  auto point = [&](VH vh) { return Eigen::Map<const Vec3>(mesh.point(vh).data()); };
  auto corners = [&](FH f) {
    const auto h = mesh.halfedge_handle(f);
    return std::array<VH, 3>{mesh.from_vertex_handle(h), mesh.to_vertex_handle(h),
                             mesh.to_vertex_handle(mesh.next_halfedge_handle(h))};
  };

  // Patches: faces reachable through manifold edges.
  OpenMesh::FProp<int> patch(-1, mesh);
  std::vector<int> patch_size;
  std::vector<FH> stack;
  for (FH f : mesh.faces()) {
    if (patch[f] >= 0) continue;
    const int id = int(patch_size.size());
    patch_size.push_back(0);
    patch[f] = id;
    stack.push_back(f);
    while (!stack.empty()) {
      const FH g = stack.back();
      stack.pop_back();
      ++patch_size[id];
      for (FH n : mesh.ff_range(g))
        if (patch[n] < 0) {
          patch[n] = id;
          stack.push_back(n);
        }
    }
  }
  const int np = int(patch_size.size());

  // Border halfedges with their ends welded by position: {low end, high end, forward, patch}.
  std::unordered_map<std::array<double, 3>, int, PositionHash> weld;
  auto weld_id = [&](VH v) {
    const auto& p = mesh.point(v);
    return weld.emplace(std::array<double, 3>{p[0], p[1], p[2]}, int(weld.size())).first->second;
  };
  std::vector<std::array<int, 4>> border;
  for (auto h : mesh.halfedges()) {
    if (mesh.is_boundary(h) || !mesh.is_boundary(mesh.opposite_halfedge_handle(h))) continue;
    const int a = weld_id(mesh.from_vertex_handle(h)), b = weld_id(mesh.to_vertex_handle(h));
    if (a != b) border.push_back({std::min(a, b), std::max(a, b), a < b, patch[mesh.face_handle(h)]});
  }
  std::sort(border.begin(), border.end());
  std::vector<bool> open(np, false);
  std::unordered_map<uint64_t, int> votes;  // key: patch pair (low, high); + agree, − disagree
  for (size_t s = 0, e; s < border.size(); s = e) {
    for (e = s + 1; e < border.size() && border[e][0] == border[s][0] && border[e][1] == border[s][1];) ++e;
    if (e - s == 1) open[border[s][3]] = true;
    for (size_t i = s; i < e; ++i)
      for (size_t j = i + 1; j < e; ++j) {
        const int p = border[i][3], q = border[j][3];
        if (p == q) continue;
        votes[uint64_t(std::min(p, q)) << 32 | uint64_t(std::max(p, q))] += border[i][2] != border[j][2] ? 1 : -1;
      }
  }
  std::vector<std::vector<std::pair<int, bool>>> links(np);  // (other patch, must differ)
  for (const auto& [key, vote] : votes) {
    if (vote == 0) continue;
    const int p = int(key >> 32), q = int(key & 0xffffffffu);
    links[p].push_back({q, vote < 0});
    links[q].push_back({p, vote < 0});
  }

  // Flip bits relative to the largest patch of each group.
  std::vector<int> order(np);
  for (int i = 0; i < np; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return patch_size[a] > patch_size[b]; });
  std::vector<int> group(np, -1);
  std::vector<bool> flip(np, false);
  int ng = 0;
  std::vector<int> queue;
  for (int start : order) {
    if (group[start] >= 0) continue;
    group[start] = ng;
    queue.assign(1, start);
    for (size_t k = 0; k < queue.size(); ++k)
      for (auto [q, differ] : links[queue[k]])
        if (group[q] < 0) {
          group[q] = ng;
          flip[q] = flip[queue[k]] != differ;
          queue.push_back(q);
        }
    ++ng;
  }

  // Signed volume per group about its area centroid, with the flips so far.
  std::vector<Vec3> centroid(ng, Vec3::Zero());
  std::vector<double> area(ng, 0.0), volume(ng, 0.0), abs_volume(ng, 0.0);
  std::vector<bool> closed(ng, true);
  for (int p = 0; p < np; ++p)
    if (open[p]) closed[group[p]] = false;
  for (FH f : mesh.faces()) {
    const auto v = corners(f);
    const int g = group[patch[f]];
    const double a = (point(v[1]) - point(v[0])).cross(point(v[2]) - point(v[0])).norm();
    centroid[g] += a * (point(v[0]) + point(v[1]) + point(v[2])) / 3.0;
    area[g] += a;
  }
  for (int g = 0; g < ng; ++g)
    if (area[g] > 0.0) centroid[g] /= area[g];
  for (FH f : mesh.faces()) {
    const auto v = corners(f);
    const int p = patch[f], g = group[p];
    Eigen::Matrix3d m;
    m << point(v[0]) - centroid[g], point(v[1]) - centroid[g], point(v[2]) - centroid[g];
    const double det = m.determinant();
    volume[g] += flip[p] ? -det : det;
    abs_volume[g] += std::abs(det);
  }
  bool any_flip = false;
  for (int p = 0; p < np; ++p) {
    const int g = group[p];
    const bool outward = closed[g] ? volume[g] < 0.0
                         : open_groups == OpenGroups::kFlipInsideOut && volume[g] < -0.5 * abs_volume[g];
    flip[p] = flip[p] != outward;
    any_flip = any_flip || flip[p];
  }

  if (any_flip) {
    // Re-add every face in its old order, flipped ones reversed. Vertices (and their
    // properties) keep their handles; a face OpenMesh refuses reversed keeps its winding.
    std::vector<std::array<VH, 3>> faces;
    faces.reserve(mesh.n_faces());
    for (FH f : mesh.faces()) {
      auto v = corners(f);
      if (flip[patch[f]]) std::swap(v[1], v[2]);
      faces.push_back(v);
    }
    for (FH f : mesh.faces()) mesh.delete_face(f, false);
    mesh.garbage_collection(false, true, true);
    for (const auto& v : faces)
      if (!mesh.add_face(v[0], v[1], v[2]).is_valid()) mesh.add_face(v[0], v[2], v[1]);
  }

  for (FH f : mesh.faces()) {
    const auto v = corners(f);
    const Vec3 e0 = point(v[1]) - point(v[0]), e1 = point(v[2]) - point(v[0]);
    const Vec3 c = e0.cross(e1);
    const double longest2 = std::max({e0.squaredNorm(), e1.squaredNorm(), (e1 - e0).squaredNorm()});
    const Vec3 n = c.norm() > 1e-12 * longest2 ? c.normalized() : Vec3::Zero();
    mesh.set_normal(f, TriMesh::Normal(n.x(), n.y(), n.z()));
  }
  OpenMesh::VProp<bool> has_normal(false, mesh);
  for (VH vh : mesh.vertices()) {
    Vec3 sum = Vec3::Zero();
    for (auto h : mesh.voh_range(vh)) {
      const FH f = mesh.face_handle(h);
      if (!f.is_valid()) continue;
      const Vec3 a = point(mesh.to_vertex_handle(h)) - point(vh);
      const Vec3 b = point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h))) - point(vh);
      sum += std::atan2(a.cross(b).norm(), a.dot(b)) * Eigen::Map<const Vec3>(mesh.normal(f).data());
    }
    has_normal[vh] = sum.norm() > 0.0;
    const Vec3 n = has_normal[vh] ? sum.normalized() : Vec3::Zero();
    mesh.set_normal(vh, TriMesh::Normal(n.x(), n.y(), n.z()));
  }
  for (VH vh : mesh.vertices()) {
    if (has_normal[vh]) continue;
    Vec3 sum = Vec3::Zero();
    for (VH w : mesh.vv_range(vh))
      if (has_normal[w]) sum += Eigen::Map<const Vec3>(mesh.normal(w).data());
    const Vec3 n = sum.norm() > 0.0 ? sum.normalized() : Vec3::UnitZ();
    mesh.set_normal(vh, TriMesh::Normal(n.x(), n.y(), n.z()));
  }
}

}  // namespace dp
