#include "dp_neighbours.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dp_centre_tree.h"
#include "dp_overlap.h"

namespace dp {

std::vector<std::vector<uint32_t>> grid_neighbours(const std::vector<DifferentialPoint>& dps,
                                                   int grid, int ring) {
  // (patch, i, j) → index in dps, so any storage order works.
  int patches = 0;
  for (const DifferentialPoint& d : dps) patches = std::max(patches, d.src.patch + 1);
  const size_t cells = size_t(grid) * size_t(grid);
  std::vector<int64_t> at(size_t(patches) * cells, -1);
  const auto cell = [&](int patch, int i, int j) { return size_t(patch) * cells + size_t(i) * grid + j; };
  for (size_t k = 0; k < dps.size(); ++k) {
    const SampleSource& s = dps[k].src;
    if (s.patch < 0 || s.i < 0 || s.i >= grid || s.j < 0 || s.j >= grid)
      throw std::invalid_argument("grid_neighbours: DP " + std::to_string(k) + " is not a sample of a " +
                                  std::to_string(grid) + "-grid");
    at[cell(s.patch, s.i, s.j)] = int64_t(k);
  }

  // Overlaps is symmetric: each pair is tested once, from its first DP, and the answer kept
  // in the slot (di, dj) of that DP for the other, which finds it at (−di, −dj).
  const int side = 2 * ring + 1, slots = side * side;
  std::vector<char> overlap(dps.size() * size_t(slots), 0);
  std::vector<std::vector<uint32_t>> out(dps.size());
  for (size_t k = 0; k < dps.size(); ++k) {
    const SampleSource& s = dps[k].src;
    const TangentRect rk(dps[k]);
    for (int di = -ring; di <= ring; ++di) {
      for (int dj = -ring; dj <= ring; ++dj) {
        const int i = s.i + di, j = s.j + dj;
        if ((di == 0 && dj == 0) || i < 0 || i >= grid || j < 0 || j >= grid) continue;
        const int64_t q = at[cell(s.patch, i, j)];
        if (q < 0) continue;
        const int slot = (di + ring) * side + (dj + ring);
        const bool meet = size_t(q) < k ? overlap[size_t(q) * slots + (slots - 1 - slot)] != 0
                                        : overlaps(rk, TangentRect(dps[size_t(q)]));
        overlap[k * slots + slot] = meet;
        if (meet) out[k].push_back(uint32_t(q));
      }
    }
  }
  return out;
}

namespace {

// The one-ring of vertex vertex_of(k) for each k, as indices k' of dps (local_of: a vertex's
// index in dps, or UINT32_MAX where it has none), kept where it overlaps.
template <class VertexOf, class LocalOf>
std::vector<std::vector<uint32_t>> one_ring_neighbours(const std::vector<DifferentialPoint>& dps,
                                                       const TriMesh& mesh, VertexOf vertex_of,
                                                       LocalOf local_of) {
  std::vector<std::vector<uint32_t>> out(dps.size());
  for (uint32_t k = 0; k < dps.size(); ++k) {
    const TriMesh::VertexHandle vh = mesh.vertex_handle(int(vertex_of(k)));
    const TangentRect rv(dps[k]);
    for (auto w : mesh.vv_range(vh)) {
      const uint32_t q = w == vh ? UINT32_MAX : local_of(uint32_t(w.idx()));
      if (q != UINT32_MAX && overlaps(rv, TangentRect(dps[q]))) out[k].push_back(q);
    }
  }
  return out;
}

}  // namespace

std::vector<std::vector<uint32_t>> mesh_neighbours(const std::vector<DifferentialPoint>& dps,
                                                   const TriMesh& mesh) {
  if (dps.size() != mesh.n_vertices())
    throw std::invalid_argument("mesh_neighbours: " + std::to_string(dps.size()) + " DPs for " +
                                std::to_string(mesh.n_vertices()) + " vertices");
  const auto same = [](uint32_t v) { return v; };
  return one_ring_neighbours(dps, mesh, same, same);
}

std::vector<std::vector<uint32_t>> mesh_neighbours(const std::vector<DifferentialPoint>& dps,
                                                   const std::vector<uint32_t>& vertices,
                                                   const TriMesh& mesh) {
  if (dps.size() != vertices.size())
    throw std::invalid_argument("mesh_neighbours: " + std::to_string(dps.size()) + " DPs for " +
                                std::to_string(vertices.size()) + " vertices");
  // Every vertex, ascending: the identity, without a search a lookup.
  if (vertices.size() == mesh.n_vertices()) return mesh_neighbours(dps, mesh);
  return one_ring_neighbours(
      dps, mesh, [&](uint32_t k) { return vertices[k]; },
      [&](uint32_t v) {
        const auto it = std::lower_bound(vertices.begin(), vertices.end(), v);
        return it != vertices.end() && *it == v ? uint32_t(it - vertices.begin()) : UINT32_MAX;
      });
}

namespace {

// A nanoflann result set that keeps every index within the radius (no sorting, no pairs).
class WithinRadius {
 public:
  WithinRadius(double radius_sq, std::vector<uint32_t>& out) : radius_sq_(radius_sq), out_(out) {}
  double worstDist() const { return radius_sq_; }
  bool full() const { return true; }
  bool addPoint(double, size_t i) {
    out_.push_back(uint32_t(i));
    return true;
  }

 private:
  double radius_sq_;
  std::vector<uint32_t>& out_;
};

}  // namespace

std::vector<std::vector<uint32_t>> overlap_neighbours(const std::vector<DifferentialPoint>& dps) {
  std::vector<std::vector<uint32_t>> out(dps.size());
  if (dps.empty()) return out;
  std::vector<double> reach(dps.size());
  for (size_t k = 0; k < dps.size(); ++k) reach[k] = std::hypot(dps[k].a, dps[k].b);
  const DpCentreCloud cloud{dps};
  DpCentreTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  std::vector<uint32_t> near;
  // Each pair is tested from the DP of larger reach (ties: the lower index): its search
  // radius 2·reach covers reach_p + reach_q, so one search per DP finds every pair.
  for (uint32_t p = 0; p < dps.size(); ++p) {
    near.clear();
    const double r = 2.0 * reach[p];
    WithinRadius found(std::nextafter(r * r, INFINITY), near);
    tree.findNeighbors(found, dps[p].x.data(), {});
    const TangentRect rp(dps[p]);
    for (uint32_t q : near) {
      if (q == p || reach[q] > reach[p] || (reach[q] == reach[p] && q < p)) continue;
      const DifferentialPoint& dq = dps[q];
      if (!(dq.frame.n.dot(dps[p].frame.n) > 0.0)) continue;
      if ((dq.x - dps[p].x).norm() > reach[p] + reach[q] || !overlaps(rp, TangentRect(dq))) continue;
      out[p].push_back(q);
      out[q].push_back(p);
    }
  }
  for (auto& list : out) std::sort(list.begin(), list.end());
  return out;
}

}  // namespace dp
