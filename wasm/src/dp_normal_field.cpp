#include "dp_normal_field.h"

#include <algorithm>
#include <cmath>

namespace dp {

namespace {
// Below this |w| the series asin(w)/w = 1 + w²/6 + O(w⁴) is exact to round-off (w⁴·3/40 < 1e-17).
constexpr double kSeriesBelow = 1e-4;
}  // namespace

Vec3 normal_field(const PrincipalFrame& f, double s1, double s2) noexcept {
  const double r = std::sqrt(s1 * s1 + s2 * s2);
  if (r == 0.0) return f.n;
  const double w = std::clamp((f.ku * s1 * s1 + f.kv * s2 * s2) / r, -1.0, 1.0);
  // The arc length to the projected point over its chord-like offset: s(u, v)·k / (k·r).
  const double arc_ratio = std::abs(w) < kSeriesBelow ? 1.0 + w * w / 6.0 : std::asin(w) / w;
  return (f.n - arc_ratio * (f.ku * s1 * f.u + f.kv * s2 * f.v)).normalized();
}

Vec3 normal_field_at(const TangentRect& p, const Vec3& y) noexcept {
  const Vec3 d = y - p.x;
  return normal_field(p.frame, d.dot(p.frame.u), d.dot(p.frame.v));
}

}  // namespace dp
