// r_p in the tangent plane of p, with the frame of its normal field: a DP as the
// simplification's geometric tests read it (paper §IV-C).
#pragma once
#include "differential_point.h"

namespace dp {

// The same doubles as a DifferentialPoint's a, b, x and frame, laid out for the
// simplification's inner loops: what the overlap early-out reads (a, b, x, n) fills one
// 64-byte cache line, the rest of the frame (u, v, ku, kv) the next one.
struct alignas(64) TangentRect {
  double a = 0.0;  // half-extent along u
  double b = 0.0;  // half-extent along v
  Vec3 x = Vec3::Zero();
  PrincipalFrame frame;

  TangentRect() = default;
  explicit TangentRect(const DifferentialPoint& d) : a(d.a), b(d.b), x(d.x), frame(d.frame) {}
};
static_assert(sizeof(TangentRect) == 128, "two cache lines");

}  // namespace dp
