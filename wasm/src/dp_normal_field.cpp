#include "dp_normal_field.h"

#include <algorithm>
#include <cmath>

namespace dp {

namespace {
// Below this |w| the series asin(w)/w = 1 + w²/6 + O(w⁴) is exact to round-off (w⁴·3/40 < 1e-17).
constexpr double kSeriesBelow = 1e-4;
}  // namespace

Eigen::Vector2d normal_field_tilt(const PrincipalFrame& f, double s1, double s2) noexcept {
  const double r = std::sqrt(s1 * s1 + s2 * s2);
  if (r == 0.0) return Eigen::Vector2d::Zero();
  const double w = std::clamp((f.ku * s1 * s1 + f.kv * s2 * s2) / r, -1.0, 1.0);
  // The arc length to the projected point over its chord-like offset: s(u, v)·k / (k·r).
  const double arc_ratio = std::abs(w) < kSeriesBelow ? 1.0 + w * w / 6.0 : std::asin(w) / w;
  return arc_ratio * Eigen::Vector2d(f.ku * s1, f.kv * s2);
}

Vec3 normal_field(const PrincipalFrame& f, double s1, double s2) noexcept {
  const Eigen::Vector2d g = normal_field_tilt(f, s1, s2);
  return (f.n - g.x() * f.u - g.y() * f.v).normalized();
}

double normal_field_dot(const TangentRect& p, const Vec3& y, const Vec3& m) noexcept {
  const PrincipalFrame& f = p.frame;
  const Vec3 d = y - p.x;
  const Eigen::Vector2d g = normal_field_tilt(f, d.dot(f.u), d.dot(f.v));
  return (m.dot(f.n) - g.x() * m.dot(f.u) - g.y() * m.dot(f.v)) / std::sqrt(1.0 + g.squaredNorm());
}

}  // namespace dp
