// The overlap relation between DPs (paper §IV-C, Overlaps / OverlapTest), and the segment
// clip it shares with the enclosure test.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "tangent_rect.h"

namespace dp {

// Liang–Barsky: the interval [t0, t1] ⊆ [0, 1] of p0 + t·(p1 − p0) inside the centred
// rectangle |x| <= half.x, |y| <= half.y (boundary included); false where it misses.
// Inline: the enclosure test calls it millions of times.
inline bool clip_to_rectangle(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1,
                              const Eigen::Vector2d& half, double& t0, double& t1) noexcept {
  t0 = 0.0;
  t1 = 1.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double d = p1[axis] - p0[axis];
    // The slab |p0 + t·d| <= half: −d·t <= half + p0 and d·t <= half − p0.
    if (d == 0.0) {
      if (std::abs(p0[axis]) > half[axis]) return false;  // parallel to the slab, outside
      continue;
    }
    const double inv = 1.0 / d;  // one division, not two (the enclosure test clips millions)
    const double lo = (-half[axis] - p0[axis]) * inv, hi = (half[axis] - p0[axis]) * inv;
    t0 = std::max(t0, std::min(lo, hi));
    t1 = std::min(t1, std::max(lo, hi));
  }
  return t0 <= t1;
}

// OverlapTest(a, b): projected orthographically onto the tangent plane of b, the centre of a
// or an edge of r_a (which holds the corners) meets r_b. Not symmetric. The tests here are
// noexcept: with C++ exceptions on, WebAssembly calls anything that may throw through a
// JavaScript trampoline, which costs more than the test.
bool overlap_test(const TangentRect& a, const TangentRect& b) noexcept;

// Overlaps(a, b) = OverlapTest(a, b) || OverlapTest(b, a): the paper's stand-in for
// O(a) ∩ O(b) ≠ ∅, taking each tangent plane in turn as the surface. Symmetric.
bool overlaps(const TangentRect& a, const TangentRect& b) noexcept;

}  // namespace dp
