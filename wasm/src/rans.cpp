#include "rans.h"

#include <algorithm>
#include <numeric>

namespace dp {

std::vector<uint16_t> rans_normalise(const std::vector<uint32_t>& counts) {
  const uint64_t total = std::accumulate(counts.begin(), counts.end(), uint64_t(0));
  if (total == 0) return {};
  std::vector<uint16_t> freq(counts.size(), 0);
  uint32_t sum = 0;
  size_t largest = 0;
  for (size_t s = 0; s < counts.size(); ++s) {
    if (counts[s] == 0) continue;
    freq[s] = uint16_t(std::max<uint64_t>(1, uint64_t(counts[s]) * kRansTotal / total));
    sum += freq[s];
    if (counts[s] > counts[largest]) largest = s;
  }
  // Rounding error goes to and from the symbols with the most room: the largest first, then
  // (when it would drop below 1) whichever has the most slots left.
  while (sum != kRansTotal) {
    if (sum < kRansTotal) {
      freq[largest] = uint16_t(freq[largest] + (kRansTotal - sum));
      sum = kRansTotal;
    } else {
      const size_t s = size_t(std::max_element(freq.begin(), freq.end()) - freq.begin());
      const uint32_t take = std::min<uint32_t>(sum - kRansTotal, freq[s] - 1u);
      freq[s] = uint16_t(freq[s] - take);
      sum -= take;
    }
  }
  return freq;
}

void rans_fill_slots(RansTable& t) {
  t.start.assign(t.freq.size(), 0);
  t.slot_symbol.assign(t.freq.empty() ? 0 : kRansTotal, 0);
  uint32_t at = 0;
  for (size_t s = 0; s < t.freq.size(); ++s) {
    t.start[s] = uint16_t(at);
    std::fill(t.slot_symbol.begin() + at, t.slot_symbol.begin() + at + t.freq[s], uint8_t(s));
    at += t.freq[s];
  }
}

std::vector<uint8_t> rans_encode(const std::vector<RansSymbol>& symbols, const std::vector<RansTable>& tables) {
  std::vector<uint8_t> reversed;
  uint32_t x = kRansLow;
  for (size_t k = symbols.size(); k-- > 0;) {
    const RansTable& t = tables[symbols[k].context];
    const uint32_t freq = t.freq[symbols[k].symbol], start = t.start[symbols[k].symbol];
    const uint32_t x_max = ((kRansLow >> kRansScaleBits) << 8) * freq;
    while (x >= x_max) {
      reversed.push_back(uint8_t(x));
      x >>= 8;
    }
    x = ((x / freq) << kRansScaleBits) + x % freq + start;
  }
  for (int b = 0; b < 4; ++b) reversed.push_back(uint8_t(x >> (8 * b)));  // read back high byte first
  return {reversed.rbegin(), reversed.rend()};
}

RansDecoder::RansDecoder(const uint8_t* data, size_t size) : data_(data), size_(size) {
  for (int b = 0; b < 4; ++b) x_ = (x_ << 8) | next();
  if (x_ < kRansLow || x_ >= (1u << 31)) {
    overrun_ = true;
    x_ = kRansLow;
  }
}

}  // namespace dp
