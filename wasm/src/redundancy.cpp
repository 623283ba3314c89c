#include "redundancy.h"

#include <cmath>

#include "dp_normal_field.h"

namespace dp {

double redundancy_term(const TangentRect& p, const TangentRect& q) noexcept {
  return std::abs(normal_field_dot(p, q.x, q.frame.n)) + std::abs(normal_field_dot(q, p.x, p.frame.n));
}

double redundancy(const std::vector<TangentRect>& rects, uint32_t p,
                  const std::vector<uint32_t>& neighbours) {
  double sum = 0.0;
  for (uint32_t q : neighbours) sum += redundancy_term(rects[p], rects[q]);
  return redundancy(sum, neighbours.size());
}

}  // namespace dp
