// Mutations of .dp files for the decoder fuzzers (tools/dp_fuzz.cpp and the tests): bit
// flips, overwrites, cuts, insertions and deletions, and resealing, which rewrites every
// checksum a damaged file still has room for, so that mutated payloads get past the CRCs
// and reach the record decoders (the compressed chunk's entropy decoder above all).
#pragma once
#include <cstdint>
#include <cstring>
#include <random>
#include <string>

#include "crc32.h"

namespace dp {

inline std::string mutate_dp_bytes(const std::string& seed, std::mt19937_64& rng) {
  std::string s = seed;
  const int edits = 1 + int(rng() % 4);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const size_t at = rng() % s.size();
    switch (rng() % 6) {
      case 0: s[at] = char(s[at] ^ (1 << (rng() % 8))); break;
      case 1: s[at] = char(rng()); break;
      case 2: s.resize(at); break;
      case 3: s.insert(at, 1 + rng() % 8, char(rng())); break;
      case 4: s.erase(at, 1 + rng() % 16); break;
      default: {  // overwrite a 32-bit field with an extreme value
        const uint32_t v = rng() % 2 ? 0xFFFFFFFFu : uint32_t(rng() % 70000);
        for (int k = 0; k < 4 && at + k < s.size(); ++k) s[at + k] = char(v >> (8 * k));
      }
    }
  }
  return s;
}

// Rewrites the header checksum and each chunk's (version 1 layout), as far as the sizes in
// the file still lead from one chunk to the next.
inline void reseal_dp_checksums(std::string& s) {
  const auto u32 = [&](size_t at) {
    uint32_t v;
    std::memcpy(&v, s.data() + at, 4);
    return v;
  };
  const auto put = [&](size_t at, uint32_t v) { std::memcpy(&s[at], &v, 4); };
  const auto* b = reinterpret_cast<const uint8_t*>(s.data());
  if (s.size() < 64) return;
  const uint64_t header = u32(60);
  if (header < 8 || header > s.size()) return;
  put(header - 4, crc32(b, header - 4));
  for (uint64_t at = header; at + 20 <= s.size();) {
    const uint64_t payload = u32(at);
    if (at + 20 + payload > s.size()) return;
    put(at + 16, crc32(b + at + 20, payload, crc32(b + at, 16)));
    at += 20 + payload;
  }
}

}  // namespace dp
