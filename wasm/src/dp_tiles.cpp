#include "dp_tiles.h"

#include <algorithm>
#include <cmath>

namespace dp {

namespace {
constexpr double kMaxTiles = double(size_t(1) << 20);
constexpr double kRingsPerTile = 4.0;

int64_t clamp_cell(double t, int64_t cells) {
  return std::clamp<int64_t>(int64_t(std::floor(t)), 0, cells - 1);
}
}  // namespace

Vec3 TileGrid::box_min(size_t tile) const {
  const int64_t i = int64_t(tile) % cells[0], j = int64_t(tile) / cells[0] % cells[1],
                k = int64_t(tile) / (cells[0] * cells[1]);
  return lo + size * Vec3(double(i), double(j), double(k));
}

size_t TileGrid::tile_of(const Vec3& x) const {
  int64_t c[3];
  for (int a = 0; a < 3; ++a) c[a] = size > 0.0 ? clamp_cell((x[a] - lo[a]) / size, cells[a]) : 0;
  return size_t(c[0] + cells[0] * (c[1] + cells[1] * c[2]));
}

TileGrid tile_grid(const Vec3& lo, const Vec3& hi, double size) {
  TileGrid g;
  g.lo = lo;
  const Vec3 extent = (hi - lo).cwiseMax(0.0);
  const double longest = extent.maxCoeff();
  if (!(size > 0.0) || !(size < longest) || !std::isfinite(size)) {
    g.size = std::max(longest, 1e-300);
    return g;
  }
  const double volume_cells = [&] {
    double n = 1.0;
    for (int a = 0; a < 3; ++a) n *= std::max(1.0, std::ceil(extent[a] / size));
    return n;
  }();
  if (volume_cells > kMaxTiles) size *= std::cbrt(volume_cells / kMaxTiles) * 1.01;
  g.size = size;
  for (int a = 0; a < 3; ++a) g.cells[a] = std::max<int64_t>(1, int64_t(std::ceil(extent[a] / size)));
  return g;
}

double auto_tile_size(double spacing) { return spacing * std::sqrt(double(kTileSamples)); }

double step_tile_size(double first, size_t first_dps, size_t dps, double ring) {
  const double thinned = dps > 0 ? first * std::sqrt(double(first_dps) / double(dps)) : first;
  return std::max(thinned, kRingsPerTile * ring);
}

std::vector<std::vector<uint32_t>> tile_members(const TileGrid& grid, const std::vector<DifferentialPoint>& dps,
                                                double ring) {
  // A counting sort of the DPs by tile, each tile's list ascending.
  const size_t tiles = grid.count();
  std::vector<uint32_t> start(tiles + 1, 0), tile(dps.size());
  for (size_t k = 0; k < dps.size(); ++k) ++start[(tile[k] = uint32_t(grid.tile_of(dps[k].x))) + 1];
  for (size_t t = 0; t < tiles; ++t) start[t + 1] += start[t];
  std::vector<uint32_t> fill(start.begin(), start.end() - 1), sorted(dps.size());
  for (size_t k = 0; k < dps.size(); ++k) sorted[fill[tile[k]]++] = uint32_t(k);

  // A tile's ring lies in the tiles within ceil(ring / size) cells of it.
  const int64_t reach = int64_t(std::ceil(ring / grid.size));
  std::vector<std::vector<uint32_t>> out(tiles);
  for (size_t t = 0; t < tiles; ++t) {
    const int64_t ci = int64_t(t) % grid.cells[0], cj = int64_t(t) / grid.cells[0] % grid.cells[1],
                  ck = int64_t(t) / (grid.cells[0] * grid.cells[1]);
    const Vec3 lo = grid.box_min(t) - Vec3::Constant(ring), hi = grid.box_max(t) + Vec3::Constant(ring);
    std::vector<uint32_t>& members = out[t];
    for (int64_t k = std::max<int64_t>(0, ck - reach); k <= std::min(grid.cells[2] - 1, ck + reach); ++k)
      for (int64_t j = std::max<int64_t>(0, cj - reach); j <= std::min(grid.cells[1] - 1, cj + reach); ++j)
        for (int64_t i = std::max<int64_t>(0, ci - reach); i <= std::min(grid.cells[0] - 1, ci + reach); ++i) {
          const size_t u = size_t(i + grid.cells[0] * (j + grid.cells[1] * k));
          for (uint32_t m = start[u]; m < start[u + 1]; ++m) {
            const Vec3& x = dps[sorted[m]].x;
            // The tile's own DPs, wherever clamping put their centres, and the ring's.
            if (u == t || ((x.array() >= lo.array()).all() && (x.array() <= hi.array()).all()))
              members.push_back(sorted[m]);
          }
        }
    std::sort(members.begin(), members.end());
  }
  return out;
}

}  // namespace dp
