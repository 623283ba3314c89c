#include "redundancy.h"

#include <cmath>

#include "dp_normal_field.h"

namespace dp {

double redundancy_term(const TangentRect& p, const TangentRect& q) noexcept {
  return std::abs(q.frame.n.dot(normal_field_at(p, q.x))) +
         std::abs(p.frame.n.dot(normal_field_at(q, p.x)));
}

double redundancy(const std::vector<TangentRect>& rects, uint32_t p,
                  const std::vector<uint32_t>& neighbours) {
  double sum = 0.0;
  for (uint32_t q : neighbours) sum += redundancy_term(rects[p], rects[q]);
  return redundancy(sum, neighbours.size());
}

}  // namespace dp
