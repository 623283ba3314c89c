// The redundancy factor R(p) of the simplification (paper §IV-C, eq. 6).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tangent_rect.h"

namespace dp {

// One neighbour's share of eq. 6, |<n_q, N_p(x_q→τ_p)>| + |<n_p, N_q(x_p→τ_q)>|: how well
// each DP's normal field predicts the other's normal. In [0, 2], and symmetric in p and q to
// the last bit (the two halves swap places). noexcept, like dp_overlap.h's tests.
double redundancy_term(const TangentRect& p, const TangentRect& q) noexcept;

// eq. 6: R(p) = Σ_{q∈N(p)} redundancy_term(p, q) / (2·|N(p)|), in [0, 1], from the sum of
// the terms and |N(p)|; 0 when N(p) is empty (nobody can stand in for p).
inline double redundancy(double term_sum, size_t count) noexcept {
  return count == 0 ? 0.0 : term_sum / (2.0 * double(count));
}

// eq. 6 for p and its neighbours, terms computed afresh.
double redundancy(const std::vector<TangentRect>& rects, uint32_t p,
                  const std::vector<uint32_t>& neighbours);

}  // namespace dp
