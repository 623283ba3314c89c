// A static-table range asymmetric numeral system coder (rANS, Duda 2013), byte-wise
// renormalised as in Giesen's ryg_rans: 32-bit state in [2^23, 2^31), frequencies of 12 bits.
// Tables are fixed per block (one a context), so a decode step is a table lookup, a multiply
// and at most two byte reads, and the JS decoder (format/compressed_chunk.js) can match it
// with 32-bit integer arithmetic.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dp {

constexpr int kRansScaleBits = 12;
constexpr uint32_t kRansTotal = 1u << kRansScaleBits;
constexpr uint32_t kRansLow = 1u << 23;  // the state's lower bound; it ends (and starts) here

// One context's table: frequencies summing to kRansTotal, their cumulative starts, and the
// symbol of every slot (empty until rans_fill_slots).
struct RansTable {
  std::vector<uint16_t> freq, start;
  std::vector<uint8_t> slot_symbol;
};

// Counts → frequencies summing to kRansTotal, every counted symbol at least 1. Empty counts
// (nothing coded in the context) give an empty table.
std::vector<uint16_t> rans_normalise(const std::vector<uint32_t>& counts);

// start[] from freq[], and the slot → symbol map the decoder uses.
void rans_fill_slots(RansTable& t);

struct RansSymbol {
  uint8_t context;
  uint8_t symbol;
};

// The symbols, in decoding order, as one rANS stream (the encoder works backwards).
std::vector<uint8_t> rans_encode(const std::vector<RansSymbol>& symbols, const std::vector<RansTable>& tables);

// Reads a stream rans_encode wrote. Past the end it reads zeros and remembers the overrun,
// so a damaged stream costs a check at the end, never an out-of-bounds read.
class RansDecoder {
 public:
  RansDecoder(const uint8_t* data, size_t size);
  uint8_t decode(const RansTable& t) {
    const uint32_t slot = x_ & (kRansTotal - 1);
    const uint8_t s = t.slot_symbol[slot];
    x_ = uint32_t(t.freq[s]) * (x_ >> kRansScaleBits) + slot - t.start[s];
    while (x_ < kRansLow) x_ = (x_ << 8) | next();
    return s;
  }
  // Every byte read, none past the end, and the state back where the encoder began.
  bool finished() const { return !overrun_ && at_ == size_ && x_ == kRansLow; }
  // A start state outside [kRansLow, 2^31) was damaged; decoding goes on from kRansLow (and
  // finished() is false), so the arithmetic stays in 32 bits as the JS twin's does.

 private:
  uint8_t next() {
    if (at_ < size_) return data_[at_++];
    overrun_ = true;
    return 0;
  }
  const uint8_t* data_;
  size_t size_, at_ = 0;
  uint32_t x_ = 0;
  bool overrun_ = false;
};

}  // namespace dp
