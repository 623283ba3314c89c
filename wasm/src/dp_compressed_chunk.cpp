#include "dp_compressed_chunk.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "rans.h"

namespace dp {

namespace {

// The fields, one rANS table each, in the order a DP's symbols are coded.
// Positions: the two axes across the previous DP's normal, then the one along it.
enum Context : uint8_t { kStep, kPosT1, kPosT2, kPosN, kRotU, kRotV, kRotN, kCurv, kRho, kWidth, kHeight, kContexts };

constexpr uint8_t kModel = 0;       // the payload's first byte: this coding
constexpr int kTokens = 72;         // value tokens: 0…15 literal, then 2 a power of two (below)
constexpr int kCurvCodes = 16384;   // |ku|·diagonal: code m in 1…16384 over e^±16
constexpr double kLogRange = 16.0;
// Frame steps: a quaternion (1, s·i, s·j, s·k) about the previous frame's axes, s = kRotStep,
// turns by 2·atan(s·|(i, j, k)|); half a step on each of two axes moves u or n by
// √2·kRotStep rad = 0.567°, and a search of the nearest steps keeps larger turns (whose
// axes have moved) within 0.6°.
constexpr double kRotStep = 0.0070;
constexpr int32_t kRotMax = 1 << 23;

// A value as a token and its low bits: v < 16 is its own token; else with b = ⌊log2 v⌋ the
// token 16 + 2(b − 4) + (the bit below the top one), then the b − 1 bits below that.
struct Token {
  uint8_t token;
  uint8_t bits;
  uint32_t extra;
};

Token tokenise(uint32_t v) {
  if (v < 16) return {uint8_t(v), 0, 0};
  int b = 31;
  while (!(v >> b)) --b;
  return {uint8_t(16 + 2 * (b - 4) + ((v >> (b - 1)) & 1)), uint8_t(b - 1), v & ((1u << (b - 1)) - 1)};
}

uint32_t zigzag(int64_t r) { return uint32_t(r >= 0 ? 2 * r : -2 * r - 1); }
int64_t unzigzag(uint32_t z) { return (z & 1) ? -int64_t(z >> 1) - 1 : int64_t(z >> 1); }

// Hamilton product a ⊗ b, quaternions as (w, x, y, z); the JS decoder computes every
// decoded frame with the same operations in the same order, so both agree to the bit.
void qmul(const double a[4], const double b[4], double out[4]) {
  out[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  out[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  out[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  out[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

// What both sides know before a DP: the previous DP's codes and frame (chunk start: the box
// centre, the identity frame, a flat plane, no size).
struct Prediction {
  int32_t q[3] = {32768, 32768, 32768};
  double frame[4] = {1, 0, 0, 0};
  int32_t curv = 0;  // magnitude code, 0 flat
  bool negative = false;
  int32_t rho = 255;
  int32_t w = 0, h = 128;
  uint32_t src = 0;

  // The axis most along the previous frame's normal (in grid units) and the step along it
  // that keeps a step (dq) on the other two axes in that frame's tangent plane, rounded half
  // up; JS computes the same in the same order.
  int normal_axis(const Vec3& extent, double g[3]) const {
    const double w = frame[0], x = frame[1], y = frame[2], z = frame[3];
    const double n[3] = {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
    int axis = 0;
    for (int c = 0; c < 3; ++c) {
      g[c] = n[c] * extent[c];
      if (std::abs(g[c]) > std::abs(g[axis])) axis = c;
    }
    return axis;
  }
  static int64_t along_normal(const double g[3], int axis, const int64_t dq[3]) {
    if (g[axis] == 0) return 0;
    double sum = 0;
    for (int c = 0; c < 3; ++c)
      if (c != axis) sum += g[c] * double(dq[c]);
    return int64_t(std::clamp(std::floor(-sum / g[axis] + 0.5), -65535.0, 65535.0));
  }

  // The frame after a step (i, j, k); what decode_frame gives.
  void step_frame(const int32_t r[3]) {
    const double d[4] = {1.0, r[0] * kRotStep, r[1] * kRotStep, r[2] * kRotStep};
    double next[4];
    qmul(frame, d, next);
    const double inv = 1.0 / std::sqrt(next[0] * next[0] + next[1] * next[1] + next[2] * next[2] + next[3] * next[3]);
    for (int c = 0; c < 4; ++c) frame[c] = next[c] * inv;
  }
};

// The unit quaternion's frame: u, v, n the rotated x, y, z axes.
void frame_of(const double q[4], PrincipalFrame& f) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  f.u = Vec3(1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y));
  f.v = Vec3(2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x));
  f.n = Vec3(2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y));
}

double curvature_of(int32_t m, bool negative, double diagonal) {
  if (m == 0) return 0.0;
  const double k = std::exp((m - 1) / double(kCurvCodes - 1) * 2 * kLogRange - kLogRange) / diagonal;
  return negative ? -k : k;
}

int32_t curvature_code(double ku, double diagonal) {
  const double m = std::abs(ku) * diagonal;
  if (!(m > 0)) return 0;
  const double t = std::clamp((std::log(m) + kLogRange) / (2 * kLogRange), 0.0, 1.0);
  return int32_t(1 + std::lround(t * (kCurvCodes - 1)));
}

// --- encoder ---

class BitWriter {
 public:
  std::vector<uint8_t> bytes;
  void put(uint32_t v, int n) {
    for (int k = 0; k < n; ++k) {
      if (fill_ == 0) bytes.push_back(0);
      bytes.back() = uint8_t(bytes.back() | (((v >> k) & 1) << fill_));
      fill_ = (fill_ + 1) & 7;
    }
  }

 private:
  int fill_ = 0;
};

struct SymbolSink {
  std::vector<RansSymbol> symbols;
  BitWriter bits;
  void put(Context c, uint32_t v) {
    const Token t = tokenise(v);
    symbols.push_back({c, t.token});
    bits.put(t.extra, t.bits);
  }
};

constexpr double kDegrees = 180.0 / 3.14159265358979323846;
double direction_error_deg(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)) * kDegrees; }
double axis_error_deg(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), std::abs(a.dot(b))) * kDegrees; }

// The step from the predicted frame to the written one (or to it turned half a turn about n:
// u is an axis), rounded, then moved to the neighbour with the smallest error where rounding
// in the tangent of the half angle overshoots.
void frame_step(const Prediction& p, const PrincipalFrame& want, int32_t r[3]) {
  Eigen::Matrix3d m;
  m.col(0) = want.u;
  m.col(1) = want.v;
  m.col(2) = want.n;
  const Eigen::Quaterniond t(m);
  const double target[4] = {t.w(), t.x(), t.y(), t.z()}, half_turn[4] = {0, 0, 0, 1};
  double flipped[4], conj[4] = {p.frame[0], -p.frame[1], -p.frame[2], -p.frame[3]}, d[4], e[4];
  qmul(target, half_turn, flipped);
  qmul(conj, target, d);
  qmul(conj, flipped, e);
  const double* step = std::abs(e[0]) > std::abs(d[0]) ? e : d;
  // (i, j, k) ∝ the step's axis times tan(angle/2); near a half turn it is scaled down as a
  // whole (a turn within 0.002° of it), keeping its axis.
  const double sign = step[0] < 0 ? -1.0 : 1.0;
  const double axis_len = std::max({std::abs(step[1]), std::abs(step[2]), std::abs(step[3])});
  const double scale = sign / std::max(std::abs(step[0]), axis_len / (kRotMax * kRotStep)) / kRotStep;
  int32_t base[3];
  for (int c = 0; c < 3; ++c) base[c] = int32_t(std::clamp<double>(std::round(step[c + 1] * scale), -kRotMax, kRotMax));
  auto error = [&](const int32_t cand[3]) {
    Prediction q = p;
    q.step_frame(cand);
    PrincipalFrame got;
    frame_of(q.frame, got);
    return std::max(axis_error_deg(got.u, want.u), direction_error_deg(got.n, want.n));
  };
  std::copy(base, base + 3, r);
  double best = error(base);
  // Wider neighbourhoods only where the nearer ones all miss the bound.
  for (int reach = 1; reach <= 3 && best > kCompressedAngleBound - 0.005; ++reach) {
    const int side = 2 * reach + 1;
    for (int k = 0; k < side * side * side; ++k) {
      const int32_t cand[3] = {std::clamp(base[0] + k % side - reach, -kRotMax, kRotMax),
                               std::clamp(base[1] + k / side % side - reach, -kRotMax, kRotMax),
                               std::clamp(base[2] + k / (side * side) - reach, -kRotMax, kRotMax)};
      const double err = error(cand);
      if (err < best) {
        best = err;
        std::copy(cand, cand + 3, r);
      }
    }
  }
}

void encode_one(const DifferentialPoint& d, uint32_t src, const CodecFrame& f, bool sized, bool first,
                Prediction& p, SymbolSink& out) {
  if (!first) out.put(kStep, src - p.src - 1);
  p.src = src;
  const Vec3 extent = (f.bbox_max - f.bbox_min).cwiseMax(Vec3::Constant(1e-30));
  int64_t dq[3];
  for (int k = 0; k < 3; ++k) {
    const double t = std::clamp((d.x[k] - f.bbox_min[k]) / extent[k], 0.0, 1.0);
    const int32_t q = int32_t(std::lround(t * 65535.0));
    dq[k] = q - p.q[k];
    p.q[k] = q;
  }
  double g[3];
  const int axis = p.normal_axis(f.bbox_max - f.bbox_min, g);
  for (int k = 0, t = 0; k < 3; ++k)
    if (k != axis) out.put(Context(kPosT1 + t++), zigzag(dq[k]));
  out.put(kPosN, zigzag(dq[axis] - Prediction::along_normal(g, axis, dq)));
  int32_t r[3];
  frame_step(p, d.frame, r);
  for (int k = 0; k < 3; ++k) out.put(Context(kRotU + k), zigzag(r[k]));
  p.step_frame(r);
  const int32_t curv = curvature_code(d.frame.ku, f.diagonal());
  const bool negative = curv != 0 ? d.frame.ku < 0 : p.negative;
  out.put(kCurv, 2 * zigzag(curv - p.curv) + (negative != p.negative));
  p.curv = curv;
  p.negative = negative;
  const int32_t rho = encode_rho(shape_ratio(d.frame));
  out.put(kRho, zigzag(rho - p.rho));
  p.rho = rho;
  if (!sized) return;
  const int32_t w = d.explicit_size ? encode_extent(d.a, f.delta) : 0;
  out.put(kWidth, zigzag(w - p.w));
  p.w = w;
  if (w == 0) return;
  const int32_t h = encode_extent(d.b, f.delta);
  out.put(kHeight, zigzag(h - p.h));
  p.h = h;
}

void put_varint(std::vector<uint8_t>& out, uint32_t v) {
  while (v >= 0x80) {
    out.push_back(uint8_t(v | 0x80));
    v >>= 7;
  }
  out.push_back(uint8_t(v));
}

// --- decoder ---

class PayloadReader {
 public:
  PayloadReader(const uint8_t* data, size_t size, const ChunkFail& fail) : data_(data), size_(size), fail_(fail) {}
  size_t pos() const { return at_; }
  uint8_t u8() {
    if (at_ >= size_) fail_(at_, "compressed chunk ends inside its tables");
    return data_[at_++];
  }
  uint32_t varint() {
    uint32_t v = 0;
    for (int shift = 0; shift < 35; shift += 7) {
      const uint8_t c = u8();
      if (shift == 28 && c > 0x0F) break;
      v |= uint32_t(c & 0x7F) << shift;
      if (!(c & 0x80)) return v;
    }
    fail_(at_, "malformed varint in a compressed chunk");
    return 0;
  }

 private:
  const uint8_t* data_;
  size_t size_, at_ = 0;
  const ChunkFail& fail_;
};

// LSB-first bits; past the end it reads zeros and remembers it (checked once, at the end).
class BitReader {
 public:
  BitReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint32_t get(int n) {
    uint32_t v = 0;
    for (int k = 0; k < n; ++k) {
      const size_t byte = bit_ >> 3;
      const uint32_t b = byte < size_ ? (data_[byte] >> (bit_ & 7)) & 1u : 0u;
      v |= b << k;
      ++bit_;
    }
    return v;
  }
  // Every bit read lies in the stream and every bit after them is 0 (padding).
  bool finished() const {
    if ((bit_ + 7) / 8 > size_) return false;
    for (size_t k = bit_; k < 8 * size_; ++k)
      if ((data_[k >> 3] >> (k & 7)) & 1) return false;
    return true;
  }

 private:
  const uint8_t* data_;
  size_t size_, bit_ = 0;
};

uint32_t value_of(uint8_t token, BitReader& bits) {
  if (token < 16) return token;
  const int b = 4 + (token - 16) / 2;
  return ((2u | ((token - 16) & 1u)) << (b - 1)) | bits.get(b - 1);
}

}  // namespace

std::vector<uint8_t> encode_compressed_chunk(const std::vector<const DifferentialPoint*>& dps,
                                             const std::vector<uint32_t>& src, const CodecFrame& f, bool sized) {
  Prediction p;
  SymbolSink sink;
  for (size_t k = 0; k < dps.size(); ++k) encode_one(*dps[k], src[k], f, sized, k == 0, p, sink);
  std::vector<std::vector<uint32_t>> counts(kContexts, std::vector<uint32_t>(kTokens, 0));
  for (const RansSymbol& s : sink.symbols) ++counts[s.context][s.symbol];
  std::vector<RansTable> tables(kContexts);
  std::vector<uint8_t> out{kModel};
  for (int c = 0; c < kContexts; ++c) {
    size_t used = kTokens;
    while (used > 0 && counts[c][used - 1] == 0) --used;
    counts[c].resize(used);
    tables[c].freq = rans_normalise(counts[c]);
    rans_fill_slots(tables[c]);
    out.push_back(uint8_t(used));
    for (uint16_t fr : tables[c].freq) put_varint(out, fr);
  }
  const std::vector<uint8_t> stream = rans_encode(sink.symbols, tables);
  put_varint(out, uint32_t(stream.size()));
  out.insert(out.end(), stream.begin(), stream.end());
  out.insert(out.end(), sink.bits.bytes.begin(), sink.bits.bytes.end());
  // At least a bit a DP (FORMAT.md): what bounds a reader's memory by the file's size.
  if (out.size() < (dps.size() + 7) / 8) out.resize((dps.size() + 7) / 8, 0);
  return out;
}

void decode_compressed_chunk(const uint8_t* data, size_t size, uint32_t count, uint32_t first_src,
                             uint32_t sample_count, const CodecFrame& f, bool sized, std::vector<uint32_t>& src,
                             std::vector<CompressedRecord>& out, const ChunkFail& fail) {
  if (size < (size_t(count) + 7) / 8) fail(0, "compressed chunk shorter than a bit a DP");
  PayloadReader r(data, size, fail);
  if (r.u8() != kModel) fail(0, "unknown compressed chunk model");
  std::vector<RansTable> tables(kContexts);
  for (int c = 0; c < kContexts; ++c) {
    const size_t at = r.pos();
    const uint8_t used = r.u8();
    if (used > kTokens) fail(at, "compressed chunk table of more than 72 symbols");
    uint32_t sum = 0;
    for (uint8_t s = 0; s < used; ++s) {
      const uint32_t fr = r.varint();
      if (fr > kRansTotal) fail(at, "compressed chunk table does not sum to 4096");
      tables[c].freq.push_back(uint16_t(fr));
      sum += fr;
    }
    if (used > 0 && sum != kRansTotal) fail(at, "compressed chunk table does not sum to 4096");
    rans_fill_slots(tables[c]);
  }
  const size_t stream_at = r.pos();
  const uint32_t stream_bytes = r.varint();
  if (stream_bytes > size - r.pos()) fail(stream_at, "compressed chunk stream overruns the chunk");
  RansDecoder rans(data + r.pos(), stream_bytes);
  BitReader bits(data + r.pos() + stream_bytes, size - r.pos() - stream_bytes);
  auto next = [&](Context c) -> uint32_t {
    if (tables[c].freq.empty()) fail(stream_at, "compressed chunk codes a field its tables leave out");
    return value_of(rans.decode(tables[c]), bits);
  };

  const Vec3 extent = f.bbox_max - f.bbox_min;
  const double diagonal = f.diagonal();
  Prediction p;
  src.resize(count);
  out.resize(count);
  for (uint32_t k = 0; k < count; ++k) {
    if (k == 0) {
      p.src = first_src;
    } else {
      const uint64_t s = uint64_t(p.src) + next(kStep) + 1;
      if (s >= sample_count) fail(stream_at, "bad source index");
      p.src = uint32_t(s);
    }
    src[k] = p.src;
    CompressedRecord& rec = out[k];
    double g[3];
    const int axis = p.normal_axis(extent, g);
    int64_t dq[3];
    for (int c = 0, t = 0; c < 3; ++c)
      if (c != axis) dq[c] = unzigzag(next(Context(kPosT1 + t++)));
    dq[axis] = unzigzag(next(kPosN)) + Prediction::along_normal(g, axis, dq);
    for (int c = 0; c < 3; ++c) {
      const int64_t q = p.q[c] + dq[c];
      if (q < 0 || q > 65535) fail(stream_at, "compressed position off the 16-bit grid");
      p.q[c] = int32_t(q);
      rec.d.x[c] = f.bbox_min[c] + p.q[c] / 65535.0 * extent[c];
    }
    int32_t step[3];
    for (int c = 0; c < 3; ++c) {
      const int64_t v = unzigzag(next(Context(kRotU + c)));
      if (v < -kRotMax || v > kRotMax) fail(stream_at, "compressed frame step out of range");
      step[c] = int32_t(v);
    }
    p.step_frame(step);
    frame_of(p.frame, rec.d.frame);
    const uint32_t cv = next(kCurv);
    const int64_t curv = p.curv + unzigzag(cv >> 1);
    if (curv < 0 || curv > kCurvCodes) fail(stream_at, "compressed curvature code out of range");
    if (curv == 0 && (cv & 1)) fail(stream_at, "compressed curvature: a sign on a flat DP");
    p.curv = int32_t(curv);
    p.negative = p.negative != bool(cv & 1);
    const int64_t rho = p.rho + unzigzag(next(kRho));
    if (rho < 0 || rho > 255) fail(stream_at, "compressed rho code out of range");
    p.rho = int32_t(rho);
    rec.d.frame.ku = curvature_of(p.curv, p.negative, diagonal);
    rec.d.frame.kv = decode_rho(uint8_t(p.rho)) * rec.d.frame.ku;
    if (!sized) continue;
    const int64_t w = p.w + unzigzag(next(kWidth));
    if (w < 0 || w > 255) fail(stream_at, "compressed width code out of range");
    p.w = int32_t(w);
    rec.w = uint8_t(w);
    if (w == 0) continue;
    const int64_t h = p.h + unzigzag(next(kHeight));
    if (h < 1 || h > 255) fail(stream_at, "compressed height code out of range");
    p.h = int32_t(h);
    rec.h = uint8_t(h);
  }
  if (!rans.finished() || !bits.finished()) fail(stream_at, "compressed chunk stream disagrees with its DP count");
}

}  // namespace dp
