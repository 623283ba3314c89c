#include "dp_overlap.h"

#include <cmath>

namespace dp {

bool overlap_test(const TangentRect& a, const TangentRect& b) noexcept {
  using Vec2 = Eigen::Vector2d;
  const PrincipalFrame& fa = a.frame;
  const PrincipalFrame& fb = b.frame;
  const Vec3 d = a.x - b.x;
  const Vec2 centre(d.dot(fb.u), d.dot(fb.v));
  const Vec2 half(b.a, b.b);
  if (std::abs(centre.x()) <= half.x() && std::abs(centre.y()) <= half.y()) return true;
  // r_a's half-axes seen in b's (u, v) coordinates.
  const Vec2 ea = a.a * Vec2(fa.u.dot(fb.u), fa.u.dot(fb.v));
  const Vec2 eb = a.b * Vec2(fa.v.dot(fb.u), fa.v.dot(fb.v));
  // Separated along b's u or v axis: then no edge of r_a meets r_b. Most pairs the
  // simplification asks about end here, before any clipping.
  if (std::abs(centre.x()) > half.x() + std::abs(ea.x()) + std::abs(eb.x()) ||
      std::abs(centre.y()) > half.y() + std::abs(ea.y()) + std::abs(eb.y()))
    return false;
  const Vec2 corners[4] = {centre - ea - eb, centre + ea - eb, centre + ea + eb, centre - ea + eb};
  double t0, t1;
  for (int k = 0; k < 4; ++k)
    if (clip_to_rectangle(corners[k], corners[(k + 1) % 4], half, t0, t1)) return true;
  return false;
}

bool overlaps(const TangentRect& a, const TangentRect& b) noexcept {
  // Orthographic projection only brings points closer, so r_a projected onto τ_b lies within
  // its half-diagonal of the projected centre. When the centres are further apart than both
  // half-diagonals in both tangent planes, neither test can succeed: a cheap way out for the
  // many pairs the simplification asks about that are far apart.
  const Vec3 d = a.x - b.x;
  const double ra2 = a.a * a.a + a.b * a.b, rb2 = b.a * b.a + b.b * b.b;
  const double reach2 = ra2 + rb2 + 2.0 * std::sqrt(ra2 * rb2);
  const double d2 = d.squaredNorm(), da = d.dot(a.frame.n), db = d.dot(b.frame.n);
  if (d2 - da * da > reach2 && d2 - db * db > reach2) return false;
  return overlap_test(a, b) || overlap_test(b, a);
}

}  // namespace dp
