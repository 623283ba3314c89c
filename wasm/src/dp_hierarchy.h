// A hierarchy of DP sets (issue 14): levels each hole-free on its own, each coarser level a
// subset of the one below it with its rectangles allowed to grow (delta doubled), simplified
// by the paper's rules (§IV-C). The build starts below the user's delta, at rectangles about
// one sample spacing wide, so every N(p) stays bounded and the cost grows linearly with the
// samples, not with how many samples one user-delta rectangle spans (docs/HIERARCHY.md).
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "differential_point.h"
#include "tiled_step.h"

namespace dp {

struct DpLevel {
  double delta = 0.0;                  // the level's maximum principal width
  std::vector<DifferentialPoint> dps;  // at this level's sizes; src says which sample
};

// The median distance from a DP centre to its nearest other one, over a subsample of at most
// 4,096 points taken at a fixed stride (deterministic); 0 for fewer than 2 points.
double median_spacing(const std::vector<Vec3>& points);
// The same over n points given one at a time (a model too big to copy its points).
double median_spacing(size_t n_points, const std::function<Vec3(size_t)>& point);

// The number J of doublings below `delta` the build starts at: the largest J >= 0 with
// delta / 2^J >= spacing. Step 0's rectangles are then between one and two median spacings
// (about a vertex's cell), so the one-ring or the grid neighbours already hold about every
// DP a rectangle overlaps, and each later step starts from DPs spaced for the step below.
// On the 100k-vertex torus, starting at 2 spacings cost 5.1 s of CPU, 1 spacing 2.7 s and
// half a spacing 2.9 s.
int start_doublings(double delta, double spacing);

// Level k's principal error: eps · 4^k, at most 1. With s = sqrt(2·eps − eps²) ≈ sqrt(2·eps)
// the error-bound half-extent s/|k| (SPEC §1) doubles with delta only where eps quadruples:
// at one eps, a curved surface's rectangles stop growing at s/|k| and the coarse levels keep
// about as many DPs as level 0 (the teapot's 5th level held 52% of its first).
double level_eps(double eps, int level);

// Each rectangle grown to at least error_bound_extents(ku, kv, grow_eps, delta) (never shrunk:
// what a DP covered at the level below it still covers); explicit_size where it is larger
// than error_bound_extents(ku, kv, eps, delta), the rectangle a record without a size means
// (docs/FORMAT.md), so the file stores it (§VI).
void grow_rectangles(std::vector<DifferentialPoint>& dps, double eps, double grow_eps, double delta);

// Automatic level counts (build_hierarchy with levels <= 0): levels are added until the
// coarsest holds at most 1/kCoarsestShare of level 0's DPs, or a level keeps more than
// kStalledShare of the one below it (that level is left out: it would cost its bytes and
// draw no coarser), or there are kMaxLevels.
constexpr double kCoarsestShare = 32.0;
constexpr double kStalledShare = 0.8;
constexpr int kMaxLevels = 16;

// One step up: the paper's greedy loop (§IV-C) on `dps` as sized, rectangles shrunk by
// `shrink` for it, the initial N(p) from overlap_neighbours. Returns the kept indices, ascending.
std::vector<uint32_t> simplify_level(const std::vector<DifferentialPoint>& dps, double shrink);

// One step of the build: its delta, the DPs it kept, its time and its tiles.
struct HierarchyStep {
  double delta = 0.0;
  size_t dps = 0;
  double ms = 0.0;
  double tile_size = 0.0;
  TiledStepFacts tiles;
};

// How the steps are cut into tiles (dp_tiles.h) and how many threads build them.
struct TileOptions {
  double size = 0.0;  // step 0's tile side (later steps': step_tile_size); <= 0: one tile
  int workers = 1;
};

// Called after each tile of a step with (step, steps, tiles done, tiles), and once a step
// is done with tiles done == tiles.
using LevelProgress = std::function<void(size_t step, size_t steps, size_t done, size_t tiles)>;

// The ring a step's tiles are built with: two of the largest reaches, sqrt(2)·delta, its
// error-bound rectangles have, so every DP of a tile meets all the DPs its rectangle can
// overlap (overlap_neighbours), and these theirs.
double tile_ring(double delta);

// The whole hierarchy from `dps`, sized at delta_0 = delta / 2^start (start_doublings) and
// simplified once by `first_step` (the one-ring or grid neighbours of the input; none: `dps`
// are step 0's DPs already, built by the caller, who fills in that step's facts): step j
// grows the rectangles to delta_0 · 2^j (grow_rectangles) and simplifies with simplify_level.
// Each step is built in tiles (tiled_step), its seams checked against `checks`.
// Returns the `levels` levels at delta · 2^k, k = 0 … levels − 1, finest first (levels <= 0:
// as many as the rule at kCoarsestShare gives), level k sized with level_eps(eps, k); the steps below
// `delta` only serve the build and are not kept (`steps`, if given, receives every step's
// facts, finest first). Every level's DPs are a subset, by src, of the level before it.
std::vector<DpLevel> build_hierarchy(
    std::vector<DifferentialPoint> dps, double eps, double delta, int start, int levels,
    const TileSimplify& first_step, double shrink, const TileOptions& tiles = {}, const CheckSamples& checks = {},
    const LevelProgress& progress = {}, std::vector<HierarchyStep>* steps = nullptr);

}  // namespace dp
