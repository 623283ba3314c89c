// Beyond the paper: shrink every rectangle to the part of the surface it has to cover.
#pragma once
#include <vector>

#include "coverage.h"
#include "differential_point.h"

namespace dp {

struct FitReport {
  size_t pieces = 0;      // surface pieces handed out
  size_t uncovered = 0;   // pieces no DP covers (left as they were: holes before the fit)
  size_t unused = 0;      // DPs that received no piece (their rectangles become empty)
  size_t repaired = 0;    // check samples that lost their cover and were handed out again
  std::vector<bool> used; // per DP: received at least one piece
};

// Each surface piece (centre y, normal, radius r_y) goes to the DP p that covers y
// (as uncovered_samples defines it) most deeply, min max(|s1|/a_p, |s2|/b_p) with
// (s1, s2) = ((y − x_p)·u_p, (y − x_p)·v_p); then every DP that received pieces keeps the
// smallest rectangle that holds their discs, within its eps/delta rectangle (the others
// cover nothing the rest need and end empty, a = b = 0, for the caller to drop):
//   [min s1 − r_y, max s1 + r_y] ∩ [−a_p, a_p] along u, likewise along v,
// then one side grows back (within its bound) until depth·max(a_p, b_p) still holds the
// pieces' distance from τ_p. An off-centre rectangle (a DP on an open border) moves its DP
// to the rectangle's centre on the DP's osculating quadric (fit_extents.cpp). A piece's disc may overrun its DP's bound; so the check
// samples (a finer set) that the fit left uncovered, though a bound covered them, are
// handed out the same way, until none is left (at most a few rounds); where one still is,
// the DP that covered it before the fit gets its rectangle back.
// The pieces stay covered, while the rectangles stop reaching over creases, open
// boundaries and silhouettes they were sized for only by the error bounds. Shrunk DPs
// are marked explicit_size (the file stores their size).
FitReport fit_extents(std::vector<DifferentialPoint>& dps, const std::vector<OrientedPoint>& pieces,
                      const std::vector<OrientedPoint>& check, double depth = kCoverageDepth);

}  // namespace dp
