// build --fit on flat builds and on hierarchies: fit_extents, then the DPs it emptied dropped.
#pragma once
#include <vector>

#include "coverage.h"
#include "differential_point.h"
#include "dp_hierarchy.h"

namespace dp {

// fit_extents on `dps`; where `drop` (a simplified build), the DPs it emptied are removed
// (every piece has a deeper cover elsewhere, so nothing is lost without them). Returns how
// many were removed.
size_t fit_and_drop(std::vector<DifferentialPoint>& dps, const std::vector<OrientedPoint>& pieces,
                    const std::vector<OrientedPoint>& check, bool drop);

// Each level of a hierarchy fitted on its own against the same pieces and check samples, so
// each stays hole-free where it is drawn alone (fit_extents covers every piece and check
// sample a level's bounds covered). Nesting holds before the fit (dp_hierarchy.h); after it a
// coarser level's DPs are level k's as built, not necessarily as fitted: a DP that level k's
// fit emptied may stay at level k + 1, and a fitted rectangle may be smaller than the same
// DP's at the level below. Returns the DPs dropped per level.
std::vector<size_t> fit_levels(std::vector<DpLevel>& levels, const std::vector<OrientedPoint>& pieces,
                               const std::vector<OrientedPoint>& check);

}  // namespace dp
