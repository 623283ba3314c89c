// Enclosed(p): can p's neighbours stand in for it without a hole (paper §IV-C, Fig. 5)?
#pragma once
#include <cstdint>
#include <vector>

#include "tangent_rect.h"

namespace dp {

// True iff 8 test segments of r_p are covered by the rectangles of `neighbours`. With
// A, C, E, G the corners and B, D, F, H the edge midpoints in order round r_p, they are the
// diagonals AE, CG, the mid-lines BF, HD and the diamond BH, HF, FD, DB. Each q projects
// what is left of them along n_p onto its tangent plane and removes the part inside r_q.
// Projection along n_p onto a plane is affine, so every segment stays a set of parameter
// intervals of the original and each removal is a Liang–Barsky clip of its image. A q whose
// plane is near-parallel to n_p, or faces away, covers nothing. False for no neighbours.
// The rectangles are used as given: the simplification passes them scaled down
// (simplify.h, shrink_rectangles).
bool enclosed(const std::vector<TangentRect>& rects, uint32_t p,
              const std::vector<uint32_t>& neighbours);

}  // namespace dp
