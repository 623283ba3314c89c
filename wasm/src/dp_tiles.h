// Spatial tiles for building a DP hierarchy piece by piece (issue 14): a grid of cubes over
// the bounding box; each DP belongs to the one tile holding its centre, and a tile is built
// over its members plus a ring of the DPs within `ring` of its cube.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "differential_point.h"

namespace dp {

// Samples a tile is sized for (its ring comes on top): at about 700 bytes of build state a
// sample (the DP, its shrunk copy, N(p), the heap), 2^17 samples keep a tile near 90 MB.
inline constexpr size_t kTileSamples = size_t(1) << 17;

struct TileGrid {
  Vec3 lo = Vec3::Zero();
  double size = 0.0;                // a cube's side
  std::array<int64_t, 3> cells{1, 1, 1};
  size_t count() const { return size_t(cells[0] * cells[1] * cells[2]); }
  Vec3 box_min(size_t tile) const;
  Vec3 box_max(size_t tile) const { return box_min(tile) + Vec3::Constant(size); }
  size_t tile_of(const Vec3& x) const;  // the cube holding x (clamped into the grid)
};

// Cubes of side `size` from lo to hi; a size <= 0 (or larger than the box) gives one tile.
// At most 2^20 cubes in all: a smaller size is raised to that.
TileGrid tile_grid(const Vec3& lo, const Vec3& hi, double size);

// The side of step 0's tiles: about kTileSamples samples of median spacing h each (a surface
// of n samples spacing h has an area of about n·h², so a cube of side h·sqrt(m) holds about
// m of them where the surface crosses it flat).
double auto_tile_size(double spacing);

// The side of a later step's tiles, for `dps` DPs where step 0 had `first_dps` on tiles of
// side `first`: as many DPs a tile as at step 0 (the area a DP stands for grows as the DPs
// thin out), and at least 4 rings wide, so a tile's ring adds at most 2.25 times its DPs.
double step_tile_size(double first, size_t first_dps, size_t dps, double ring);

// For each tile, ascending, the indices of the DPs whose centres lie within `ring` (per axis)
// of its cube: its own and its ring's.
std::vector<std::vector<uint32_t>> tile_members(const TileGrid& grid, const std::vector<DifferentialPoint>& dps,
                                                double ring);

}  // namespace dp
