// The normal field of a DP over its tangent plane (SPEC §2; paper eq. 4 and 10–11).
#pragma once
#include <Eigen/Core>

#include "tangent_rect.h"

namespace dp {

// eq. 11's tilt at tangent-plane coordinates (s1, s2) (world units along u and v): the
// (g1, g2) with N_p ∝ n − g1·u − g2·v. With r = |(s1, s2)| and w = (ku·s1² + kv·s2²)/r =
// k(t)·r, (g1, g2) = (ku·s1, kv·s2) · asin(w)/w, w clamped to [−1, 1] (beyond the
// osculating circle's quarter) and asin(w)/w → 1 at w = 0. The frame is orthonormal, so
// |n − g1·u − g2·v|² = 1 + g1² + g2².
Eigen::Vector2d normal_field_tilt(const PrincipalFrame& frame, double s1, double s2) noexcept;

// Unit normal N_p(s1, s2) in world space.
Vec3 normal_field(const PrincipalFrame& frame, double s1, double s2) noexcept;

// m·N_p at the orthographic projection of `y` onto the tangent plane of `p`, from the
// tilt and m's coordinates in p's frame, without forming N_p.
double normal_field_dot(const TangentRect& p, const Vec3& y, const Vec3& m) noexcept;

}  // namespace dp
