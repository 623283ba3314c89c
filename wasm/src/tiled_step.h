// One step of the DP hierarchy built tile by tile (issue 14, dp_tiles.h): every tile's DPs
// and its ring simplified on their own, each DP kept where the tile holding its centre kept
// it, then the seams mended. A tile's build covers its own cube, but near a border it may
// lean on a ring DP that the next tile deleted (that tile leaning on one of ours in turn): the
// union can open holes along the borders that neither tile has. So every dense sample of the
// true surface (coverage.h) within `ring` of an inner border that the union leaves uncovered
// takes back, from its own tile's kept DPs, the nearest one that covers it. What comes out depends on the tiles alone, never
// on how many workers built them.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "coverage.h"
#include "differential_point.h"
#include "dp_tiles.h"

namespace dp {

// Simplifies one tile: `dps` its DPs, dps[k] at index ids[k] of the step (ascending).
// Returns the kept k, ascending.
using TileSimplify =
    std::function<std::vector<uint32_t>(const std::vector<DifferentialPoint>& dps, const std::vector<uint32_t>& ids)>;

// The dense samples of the true surface that `keep` accepts (dense_mesh_samples or
// dense_patch_samples): made for the borders alone, never for the whole model at once.
using CheckSamples = std::function<std::vector<OrientedPoint>(const SampleFilter& keep)>;

struct TiledStepFacts {
  size_t tiles = 0;           // tiles with DPs
  size_t seam_added = 0;      // DPs taken back along borders
  size_t seam_uncovered = 0;  // border samples that no kept DP of their tile covers
  size_t holes_mended = 0;    // DPs taken back anywhere (mend_holes)
  size_t holes_unmended = 0;  // samples no DP of the step covers
};

// What one tile kept: ids ascending (the step's numbering of its DPs), dps[k] the DP of
// ids[k] as the tile sized it. A tile keeps some DPs it holds (grid.tile_of) and some of its ring's.
struct TileKept {
  std::vector<uint32_t> ids;
  std::vector<DifferentialPoint> dps;
};

// Called by the stitch just before it makes its union, the one block of a big step's DPs (a
// 10M-vertex mesh's first steps: 1.5M DPs, 219 MiB): a caller frees memory there (a soup
// packs its corners, mesh_soup.h) so that the union takes its place, rather than growing the
// heap past every tile's lists and the holes between them. `checks` must work after it.
using BeforeUnion = std::function<void()>;

// The step's DPs from what each tile (kept[t] for tile t) kept: the union of every DP as the
// tile holding its centre decided, its seams mended against `checks` (none where empty).
// Ascending by id. Consumes `kept`.
TileKept stitch_tiles(const TileGrid& grid, double ring, std::vector<TileKept>& kept, const CheckSamples& checks,
                      TiledStepFacts& facts, const BeforeUnion& before_union = {});

// A level's holes, mended: every dense sample (`checks`, all of them) that the DPs at `kept`
// (ascending) leave uncovered takes back, from the DPs of `dps` not kept, the nearest one that
// covers it, unless one taken back already does. The greedy loop's tests (§IV-C) are local and
// approximate, and a scan's irregular faces can slip between rectangles it keeps; this makes
// each level hole-free on its own wherever the step's DPs could cover it. Returns the indices
// with those added, ascending; `mended` counts them, `unmended` the samples no DP covers.
std::vector<uint32_t> mend_holes(const std::vector<DifferentialPoint>& dps, const std::vector<uint32_t>& kept,
                                 const CheckSamples& checks, size_t& mended, size_t& unmended);

// The kept indices of `dps`, ascending; no mending where `checks` is empty.
std::vector<uint32_t> tiled_step(const std::vector<DifferentialPoint>& dps, const TileGrid& grid, double ring,
                                 const TileSimplify& simplify_tile, const CheckSamples& checks,
                                 int workers, const std::function<void(size_t done, size_t total)>& progress,
                                 TiledStepFacts* facts = nullptr);

}  // namespace dp
