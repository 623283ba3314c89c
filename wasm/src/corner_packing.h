// A soup's corners packed once a big build needs their room for something else (the stitch's
// union, tiled_step.h) and only reads them in order: a triangle's corner c as the LEB128
// varint of zigzag(c − the previous triangle's first corner). A scan's or a generated mesh's
// faces come in an order that keeps them near each other, so most deltas take a byte or two
// (under half of the 12 bytes a triangle on a grid, corner_packing_test.cpp).
#pragma once
#include <cstdint>
#include <vector>

namespace dp {

std::vector<uint8_t> pack_corners(const std::vector<uint32_t>& corners);

// visit(const uint32_t* corner) for each triangle of `packed`, in order.
template <class Visit>
void for_each_packed_triangle(const std::vector<uint8_t>& packed, Visit&& visit) {
  const uint8_t* p = packed.data();
  const uint8_t* const end = p + packed.size();
  uint32_t previous = 0, c[3];
  while (p < end) {
    for (uint32_t& corner : c) {
      uint32_t z = 0;
      for (int shift = 0;; shift += 7) {
        const uint8_t b = *p++;
        z |= uint32_t(b & 0x7f) << shift;
        if (!(b & 0x80)) break;
      }
      corner = previous + ((z >> 1) ^ (0u - (z & 1)));
    }
    previous = c[0];
    visit(static_cast<const uint32_t*>(c));
  }
}

}  // namespace dp
