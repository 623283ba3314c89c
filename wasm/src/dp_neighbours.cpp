#include "dp_neighbours.h"

#include <algorithm>
#include <stdexcept>
#include <string>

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

std::vector<std::vector<uint32_t>> mesh_neighbours(const std::vector<DifferentialPoint>& dps,
                                                   const TriMesh& mesh) {
  if (dps.size() != mesh.n_vertices())
    throw std::invalid_argument("mesh_neighbours: " + std::to_string(dps.size()) + " DPs for " +
                                std::to_string(mesh.n_vertices()) + " vertices");
  std::vector<std::vector<uint32_t>> out(dps.size());
  for (auto vh : mesh.vertices()) {
    const TangentRect rv(dps[vh.idx()]);
    for (auto w : mesh.vv_range(vh))
      if (w != vh && overlaps(rv, TangentRect(dps[w.idx()]))) out[vh.idx()].push_back(uint32_t(w.idx()));
  }
  return out;
}

}  // namespace dp
