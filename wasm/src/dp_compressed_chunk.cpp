#include "dp_compressed_chunk.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "rans.h"

namespace dp {

namespace {

// The fields, one rANS table each, in the order a DP's symbols are coded.
// Positions: the two axes across the reference DP's normal, then the one along it.
enum Context : uint8_t {
  kStep, kRef, kPosT1, kPosT2, kPosN, kRotU, kRotV, kRotN, kCurv, kRho, kWidth, kHeight, kContexts
};

constexpr uint8_t kModel = 1;       // the payload's first byte: this coding
// The payload's second byte, how the chunk's DPs are predicted (the writer tries all four
// and keeps the smallest payload): bit 0, each from the previous DP, with no reference
// symbols (where source order says more than nearness, as on coarse meshes whose vertices
// come in rings); bit 1, to first order only, the reference's tangent plane and frame
// without its curvatures (where DPs lie far apart for their curvature and the paraboloid
// overshoots).
using Mode = uint8_t;
constexpr Mode kPrevious = 1, kFirstOrder = 2, kModes = 4;
constexpr int kTokens = 72;         // value tokens: 0…15 literal, then 2 a power of two (below)
constexpr int kCurvCodes = 16384;   // |ku|·diagonal: code m in 1…16384 over e^±16
constexpr double kLogRange = 16.0;
// Frame steps: a quaternion (1, s·i, s·j, s·k) about the reference frame's axes, s = kRotStep,
// turns by 2·atan(s·|(i, j, k)|); half a step on each of two axes moves u or n by
// √2·kRotStep rad = 0.567°, and a search of the nearest steps keeps larger turns (whose
// axes have moved) within 0.6°.
constexpr double kRotStep = 0.0070;
constexpr int32_t kRotMax = 1 << 23;
// A DP is predicted from one of the last kWindow DPs of its chunk (its reference, coded as
// how far back it lies): the nearest, not merely the previous in source order.
constexpr int kWindow = 128;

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

// v rounded half up and clamped to ±limit (0 for NaN: a damaged file's predictions stay
// integers).
int64_t round_clamped(double v, double limit) {
  if (!(v == v)) return 0;
  return int64_t(std::clamp(std::floor(v + 0.5), -limit, limit));
}

// Hamilton product a ⊗ b, quaternions as (w, x, y, z); the JS decoder computes every
// decoded frame with the same operations in the same order, so both agree to the bit.
void qmul(const double a[4], const double b[4], double out[4]) {
  out[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  out[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  out[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  out[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

// e^y for |y| ≤ 16 with + and × only (four Taylor terms of e^(y/2^20), squared 20 times,
// relative error about 1e-10): std::exp and Math.exp may differ in the last bit, and the
// decoded curvature feeds the next DP's predictions, which both decoders must share.
double exp_exactly_repeatable(double y) {
  const double t = y / 1048576.0;
  double e = 1.0 + t * (1.0 + t * (0.5 + t * (1.0 / 6.0 + t * (1.0 / 24.0))));
  for (int k = 0; k < 20; ++k) e *= e;
  return e;
}

// |ku| · diagonal of every magnitude code (FORMAT.md).
const std::vector<double>& curvature_table() {
  static const std::vector<double> table = [] {
    std::vector<double> t(kCurvCodes + 1, 0.0);
    for (int m = 1; m <= kCurvCodes; ++m) t[m] = exp_exactly_repeatable((m - 1) / double(kCurvCodes - 1) * 2 * kLogRange - kLogRange);
    return t;
  }();
  return table;
}

// The box the positions are quantised against, as both sides read it from the header, and
// its diagonal summed in a fixed order (Eigen's norm and Math.hypot may round differently).
struct Grid {
  double lo[3], ext[3], diagonal;
  explicit Grid(const CodecFrame& f) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = f.bbox_min[c];
      ext[c] = f.bbox_max[c] - f.bbox_min[c];
    }
    diagonal = std::sqrt(ext[0] * ext[0] + ext[1] * ext[1] + ext[2] * ext[2]);
  }
};

// What both sides know of a decoded DP, and what the next DPs are predicted from (chunk
// start: the box centre, the identity frame, a flat DP, no size).
struct State {
  int32_t q[3] = {32768, 32768, 32768};
  double frame[4] = {1, 0, 0, 0};
  double ku = 0, kv = 0;  // decoded, world units
  int32_t curv = 0;       // magnitude code, 0 flat
  bool negative = false;  // the sign of the last non-flat ku
  int32_t rho = 255;
  int32_t w = 0, h = 128;

  // The frame after a step (i, j, k); what decode_frame gives.
  void step_frame(const int32_t r[3]) {
    const double d[4] = {1.0, r[0] * kRotStep, r[1] * kRotStep, r[2] * kRotStep};
    double next[4];
    qmul(frame, d, next);
    const double inv = 1.0 / std::sqrt(next[0] * next[0] + next[1] * next[1] + next[2] * next[2] + next[3] * next[3]);
    for (int c = 0; c < 4; ++c) frame[c] = next[c] * inv;
  }
};

// The unit quaternion's axes u, v, n: the rotated x, y, z axes.
void axes_of(const double q[4], double u[3], double v[3], double n[3]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  u[0] = 1 - 2 * (y * y + z * z), u[1] = 2 * (x * y + w * z), u[2] = 2 * (x * z - w * y);
  v[0] = 2 * (x * y - w * z), v[1] = 1 - 2 * (x * x + z * z), v[2] = 2 * (y * z + w * x);
  n[0] = 2 * (x * z + w * y), n[1] = 2 * (y * z - w * x), n[2] = 1 - 2 * (x * x + y * y);
}

void frame_of(const double q[4], PrincipalFrame& f) {
  double u[3], v[3], n[3];
  axes_of(q, u, v, n);
  f.u = Vec3(u[0], u[1], u[2]);
  f.v = Vec3(v[0], v[1], v[2]);
  f.n = Vec3(n[0], n[1], n[2]);
}

// The reference's local coordinates (a, b) along u, v of a step of dq grid codes.
void tangent_coordinates(const State& r, const Grid& g, const double dq[3], double& a, double& b) {
  double u[3], v[3], n[3];
  axes_of(r.frame, u, v, n);
  a = 0, b = 0;
  for (int c = 0; c < 3; ++c) {
    const double d = dq[c] * g.ext[c] / 65535.0;
    a += d * u[c];
    b += d * v[c];
  }
}

// The axis most along the reference's normal in grid units (g_c = n_c · extent_c), and
// the step along it that puts a step on the other two axes on the reference's osculating
// paraboloid, h = (ku a² + kv b²)/2 along n (SPEC §1's second-order surface), with (a, b)
// taken from the step in the tangent plane.
int normal_axis(const State& r, const Grid& grid, double g[3]) {
  double u[3], v[3], n[3];
  axes_of(r.frame, u, v, n);
  int axis = 0;
  for (int c = 0; c < 3; ++c) {
    g[c] = n[c] * grid.ext[c];
    if (std::abs(g[c]) > std::abs(g[axis])) axis = c;
  }
  return axis;
}

int64_t along_normal(const State& r, const Grid& grid, const double g[3], int axis, const int64_t dq[3], Mode mode) {
  if (g[axis] == 0) return 0;
  double sum = 0, step[3];
  for (int c = 0; c < 3; ++c)
    if (c != axis) sum += g[c] * double(dq[c]), step[c] = double(dq[c]);
  step[axis] = -sum / g[axis];
  double a, b, height = 0.0;
  if (!(mode & kFirstOrder)) {
    tangent_coordinates(r, grid, step, a, b);
    height = 0.5 * (r.ku * a * a + r.kv * b * b);
  }
  return round_clamped((65535.0 * height - sum) / g[axis], 65535.0);
}

// The frame step the reference's curvatures predict for a step dq: the normal turns by
// −(ku a, kv b) in the reference's frame (the paraboloid's normal), a rotation about
// (kv b, −ku a, 0) whose quaternion is about (1, ω/2); u is not predicted to twist.
void predicted_turn(const State& r, const Grid& grid, const int64_t dq[3], Mode mode, int32_t p[3]) {
  p[0] = p[1] = p[2] = 0;
  if (mode & kFirstOrder) return;
  const double step[3] = {double(dq[0]), double(dq[1]), double(dq[2])};
  double a, b;
  tangent_coordinates(r, grid, step, a, b);
  p[0] = int32_t(round_clamped(r.kv * b / (2 * kRotStep), kRotMax));
  p[1] = int32_t(round_clamped(-(r.ku * a) / (2 * kRotStep), kRotMax));
}

double curvature_of(int32_t m, bool negative, double diagonal) {
  if (m == 0) return 0.0;
  const double k = curvature_table()[m] / diagonal;
  return negative ? -k : k;
}

int32_t curvature_code(double ku, double diagonal) {
  const double m = std::abs(ku) * diagonal;
  if (!(m > 0)) return 0;
  const double t = std::clamp((std::log(m) + kLogRange) / (2 * kLogRange), 0.0, 1.0);
  return int32_t(1 + std::lround(t * (kCurvCodes - 1)));
}

// A ring of the last kWindow decoded states; back = 0 is the latest.
class Window {
 public:
  const State& back(int k) const { return ring_[(at_ - 1 - k + 2 * kWindow) % kWindow]; }
  void push(const State& s) {
    ring_[at_] = s;
    at_ = (at_ + 1) % kWindow;
    size_ = std::min(size_ + 1, kWindow);
  }
  int size() const { return size_; }

 private:
  State ring_[kWindow];
  int at_ = 0, size_ = 0;
};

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
void frame_step(const State& p, const PrincipalFrame& want, int32_t r[3]) {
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
    State q = p;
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

// The reference for a DP at codes q: the window's DP nearest on the grid.
int nearest_in_window(const Window& win, const int32_t q[3]) {
  int best = 0;
  int64_t best_d = INT64_MAX;
  for (int k = 0; k < win.size(); ++k) {
    const State& r = win.back(k);
    int64_t d = 0;
    for (int c = 0; c < 3; ++c) d += std::abs(int64_t(q[c]) - r.q[c]);
    if (d < best_d) best_d = d, best = k;
  }
  return best;
}

// Codes one DP against its reference and leaves what the decoder will know of it in `s`.
void encode_one(const DifferentialPoint& d, const CodecFrame& f, const Grid& grid, bool sized, Mode mode,
                const Window& win, State& s, SymbolSink& out) {
  int32_t q[3];
  for (int k = 0; k < 3; ++k) {
    const double t = std::clamp((d.x[k] - f.bbox_min[k]) / std::max(grid.ext[k], 1e-30), 0.0, 1.0);
    q[k] = int32_t(std::lround(t * 65535.0));
  }
  const int back = win.size() > 0 && !(mode & kPrevious) ? nearest_in_window(win, q) : 0;
  if (win.size() > 0 && !(mode & kPrevious)) out.put(kRef, uint32_t(back));
  const State r = win.size() > 0 ? win.back(back) : State();
  s = r;
  int64_t dq[3];
  for (int k = 0; k < 3; ++k) dq[k] = q[k] - r.q[k], s.q[k] = q[k];
  double g[3];
  const int axis = normal_axis(r, grid, g);
  for (int k = 0, t = 0; k < 3; ++k)
    if (k != axis) out.put(Context(kPosT1 + t++), zigzag(dq[k]));
  out.put(kPosN, zigzag(dq[axis] - along_normal(r, grid, g, axis, dq, mode)));
  int32_t turn[3], predicted[3];
  frame_step(r, d.frame, turn);
  predicted_turn(r, grid, dq, mode, predicted);
  for (int k = 0; k < 3; ++k) out.put(Context(kRotU + k), zigzag(int64_t(turn[k]) - predicted[k]));
  s.step_frame(turn);
  const int32_t curv = curvature_code(d.frame.ku, grid.diagonal);
  const bool negative = curv != 0 ? d.frame.ku < 0 : r.negative;
  out.put(kCurv, 2 * zigzag(curv - r.curv) + (negative != r.negative));
  s.curv = curv;
  s.negative = negative;
  const int32_t rho = encode_rho(shape_ratio(d.frame));
  out.put(kRho, zigzag(rho - r.rho));
  s.rho = rho;
  s.ku = curvature_of(curv, negative, grid.diagonal);
  s.kv = decode_rho(uint8_t(rho)) * s.ku;
  if (!sized) return;
  const int32_t w = d.explicit_size ? encode_extent(d.a, f.delta) : 0;
  out.put(kWidth, zigzag(w - r.w));
  s.w = w;
  if (w == 0) return;
  const int32_t h = encode_extent(d.b, f.delta);
  out.put(kHeight, zigzag(h - r.h));
  s.h = h;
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
// Whole bytes go into a 64-bit buffer, so a read is a shift and a mask.
class BitReader {
 public:
  BitReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint32_t get(int n) {  // n ≤ 32
    while (count_ < n) {
      buffer_ |= uint64_t(byte_ < size_ ? data_[byte_] : 0) << count_;
      ++byte_;
      count_ += 8;
    }
    const uint32_t v = uint32_t(buffer_ & ((uint64_t(1) << n) - 1));
    buffer_ >>= n;
    count_ -= n;
    bit_ += size_t(n);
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
  size_t size_, byte_ = 0, bit_ = 0;
  uint64_t buffer_ = 0;
  int count_ = 0;
};

uint32_t value_of(uint8_t token, BitReader& bits) {
  if (token < 16) return token;
  const int b = 4 + (token - 16) / 2;
  return ((2u | ((token - 16) & 1u)) << (b - 1)) | bits.get(b - 1);
}

}  // namespace

namespace {

std::vector<uint8_t> encode_in_mode(const std::vector<const DifferentialPoint*>& dps, const std::vector<uint32_t>& src,
                                    const CodecFrame& f, bool sized, Mode mode) {
  const Grid grid(f);
  Window win;
  SymbolSink sink;
  for (size_t k = 0; k < dps.size(); ++k) {
    if (k > 0) sink.put(kStep, src[k] - src[k - 1] - 1);
    State s;
    encode_one(*dps[k], f, grid, sized, mode, win, s, sink);
    win.push(s);
  }
  std::vector<std::vector<uint32_t>> counts(kContexts, std::vector<uint32_t>(kTokens, 0));
  for (const RansSymbol& s : sink.symbols) ++counts[s.context][s.symbol];
  std::vector<RansTable> tables(kContexts);
  std::vector<uint8_t> out{kModel, mode};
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

}  // namespace

std::vector<uint8_t> encode_compressed_chunk(const std::vector<const DifferentialPoint*>& dps,
                                             const std::vector<uint32_t>& src, const CodecFrame& f, bool sized) {
  std::vector<uint8_t> best;
  for (uint8_t mode = 0; mode < kModes; ++mode) {
    std::vector<uint8_t> payload = encode_in_mode(dps, src, f, sized, mode);
    if (best.empty() || payload.size() < best.size()) best = std::move(payload);
  }
  return best;
}

void decode_compressed_chunk(const uint8_t* data, size_t size, uint32_t count, uint32_t first_src,
                             uint32_t sample_count, const CodecFrame& f, bool sized, std::vector<uint32_t>& src,
                             std::vector<CompressedRecord>& out, const ChunkFail& fail) {
  if (size < (size_t(count) + 7) / 8) fail(0, "compressed chunk shorter than a bit a DP");
  PayloadReader r(data, size, fail);
  if (r.u8() != kModel) fail(0, "unknown compressed chunk model");
  const uint8_t mode = r.u8();
  if (mode >= kModes) fail(1, "unknown compressed chunk mode");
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

  const Grid grid(f);
  Window win;
  src.resize(count);
  out.resize(count);
  uint32_t source = first_src;
  for (uint32_t k = 0; k < count; ++k) {
    if (k > 0) {
      const uint64_t next_source = uint64_t(source) + next(kStep) + 1;
      if (next_source >= sample_count) fail(stream_at, "bad source index");
      source = uint32_t(next_source);
    }
    src[k] = source;
    uint32_t back = 0;
    if (win.size() > 0 && !(mode & kPrevious)) {
      back = next(kRef);
      if (back >= uint32_t(win.size())) fail(stream_at, "compressed reference before the chunk's first DP");
    }
    const State r = win.size() > 0 ? win.back(int(back)) : State();
    State s = r;
    CompressedRecord& rec = out[k];
    // Tables kPosT1 … kRho are coded in every DP, in this order: read, then used (as the JS
    // decoder does, so both meet a damaged stream's errors in the same order).
    uint32_t fields[kRho - kPosT1 + 1];
    for (int c = kPosT1; c <= kRho; ++c) fields[c - kPosT1] = next(Context(c));
    double g[3];
    const int axis = normal_axis(r, grid, g);
    int64_t dq[3];
    for (int c = 0, t = 0; c < 3; ++c)
      if (c != axis) dq[c] = unzigzag(fields[t++]);
    dq[axis] = 0;
    dq[axis] = unzigzag(fields[kPosN - kPosT1]) + along_normal(r, grid, g, axis, dq, mode);
    for (int c = 0; c < 3; ++c) {
      const int64_t q = r.q[c] + dq[c];
      if (q < 0 || q > 65535) fail(stream_at, "compressed position off the 16-bit grid");
      s.q[c] = int32_t(q);
      rec.d.x[c] = grid.lo[c] + s.q[c] / 65535.0 * grid.ext[c];
    }
    int32_t predicted[3], turn[3];
    predicted_turn(r, grid, dq, mode, predicted);
    for (int c = 0; c < 3; ++c) {
      const int64_t v = predicted[c] + unzigzag(fields[kRotU + c - kPosT1]);
      if (v < -kRotMax || v > kRotMax) fail(stream_at, "compressed frame step out of range");
      turn[c] = int32_t(v);
    }
    s.step_frame(turn);
    frame_of(s.frame, rec.d.frame);
    const uint32_t cv = fields[kCurv - kPosT1];
    const int64_t curv = r.curv + unzigzag(cv >> 1);
    if (curv < 0 || curv > kCurvCodes) fail(stream_at, "compressed curvature code out of range");
    if (curv == 0 && (cv & 1)) fail(stream_at, "compressed curvature: a sign on a flat DP");
    s.curv = int32_t(curv);
    s.negative = r.negative != bool(cv & 1);
    const int64_t rho = r.rho + unzigzag(fields[kRho - kPosT1]);
    if (rho < 0 || rho > 255) fail(stream_at, "compressed rho code out of range");
    s.rho = int32_t(rho);
    s.ku = curvature_of(s.curv, s.negative, grid.diagonal);
    s.kv = decode_rho(uint8_t(s.rho)) * s.ku;
    rec.d.frame.ku = s.ku;
    rec.d.frame.kv = s.kv;
    if (sized) {
      const int64_t w = r.w + unzigzag(next(kWidth));
      if (w < 0 || w > 255) fail(stream_at, "compressed width code out of range");
      s.w = int32_t(w);
      rec.w = uint8_t(w);
      if (w != 0) {
        const int64_t h = r.h + unzigzag(next(kHeight));
        if (h < 1 || h > 255) fail(stream_at, "compressed height code out of range");
        s.h = int32_t(h);
        rec.h = uint8_t(h);
      }
    }
    win.push(s);
  }
  if (!rans.finished() || !bits.finished()) fail(stream_at, "compressed chunk stream disagrees with its DP count");
}

}  // namespace dp
