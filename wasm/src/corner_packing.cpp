#include "corner_packing.h"

#include "mesh_soup.h"

namespace dp {

namespace {

// Each corner's zigzag varint, to `emit`; the same walk sizes the output and fills it.
template <class Emit>
void walk(const std::vector<uint32_t>& corners, Emit&& emit) {
  uint32_t previous = 0;
  for (size_t t = 0; 3 * t + 2 < corners.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t d = corners[3 * t + k] - previous;  // modulo 2^32, undone the same way
      uint32_t z = (d << 1) ^ (0u - (d >> 31));
      while (z >= 0x80) {
        emit(uint8_t(z | 0x80));
        z >>= 7;
      }
      emit(uint8_t(z));
    }
    previous = corners[3 * t];
  }
}

size_t packed_size(const std::vector<uint32_t>& corners) {
  size_t n = 0;
  walk(corners, [&](uint8_t) { ++n; });
  return n;
}

// One exact block (growing by doubling would hold up to twice the bytes, beside the corners).
std::vector<uint8_t> pack(const std::vector<uint32_t>& corners, size_t n) {
  std::vector<uint8_t> out(n);
  size_t at = 0;
  walk(corners, [&](uint8_t b) { out[at++] = b; });
  return out;
}

}  // namespace

std::vector<uint8_t> pack_corners(const std::vector<uint32_t>& corners) {
  return pack(corners, packed_size(corners));
}

// Sized before anything is allocated: corners that do not pack would add their packed bytes
// to the very peak this is meant to lower.
void pack_soup_corners(MeshSoup& soup) {
  const size_t n = packed_size(soup.corners);
  if (n == 0 || 4 * n >= 3 * sizeof(uint32_t) * soup.corners.size()) return;
  soup.packed_corners = pack(soup.corners, n);
  std::vector<uint32_t>().swap(soup.corners);
}

}  // namespace dp
