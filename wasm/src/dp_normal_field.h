// The normal field of a DP over its tangent plane (SPEC §2; paper eq. 4 and 10–11).
#pragma once
#include "tangent_rect.h"

namespace dp {

// Unit normal N_p(s1, s2) in world space at tangent-plane coordinates (s1, s2) (world units
// along u and v). With r = |(s1, s2)| and w = (ku·s1² + kv·s2²)/r = k(t)·r, eq. 11:
//   N_p ≈ n − (ku·s1·u + kv·s2·v) · asin(w)/w,
// w clamped to [−1, 1] (beyond the osculating circle's quarter) and asin(w)/w → 1 at w = 0.
Vec3 normal_field(const PrincipalFrame& frame, double s1, double s2) noexcept;

// The same at the orthographic projection of `y` onto the tangent plane of `p`.
Vec3 normal_field_at(const TangentRect& p, const Vec3& y) noexcept;

}  // namespace dp
