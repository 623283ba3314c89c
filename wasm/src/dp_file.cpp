#include "dp_file.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cfloat>
#include <cstring>
#include <numeric>

#include "crc32.h"
#include "dp_codec.h"
#include "dp_compressed_chunk.h"
#include "input_error.h"
#include "rectangle_size.h"

namespace dp {

namespace {

constexpr char kMagic[4] = {'D', 'P', 'T', 'S'};
constexpr size_t kRawRecordBytes = 62;
constexpr uint32_t kNoMaterial = 0xFFFFFFFFu;
enum SourceCoding : uint8_t { kSourceSteps = 0, kSourceBitmask = 1 };

class ByteWriter {
 public:
  std::vector<uint8_t> bytes;
  void u8(uint8_t v) { bytes.push_back(v); }
  void u16(uint16_t v) { raw(&v, 2); }
  void u32(uint32_t v) { raw(&v, 4); }
  void f32(float v) { raw(&v, 4); }
  void vec(const Vec3& v) { for (int k = 0; k < 3; ++k) f32(float(v[k])); }
  void varint(uint32_t v) {
    while (v >= 0x80) { u8(uint8_t(v | 0x80)); v >>= 7; }
    u8(uint8_t(v));
  }
  void put_u32(size_t at, uint32_t v) { std::memcpy(&bytes[at], &v, 4); }
  uint32_t crc_from(size_t from) const { return crc32(bytes.data() + from, bytes.size() - from); }

 private:
  // The format is little-endian, like every target we build for (x86-64, wasm32).
  void raw(const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    bytes.insert(bytes.end(), b, b + n);
  }
};

class ByteReader {
 public:
  ByteReader(std::string_view bytes, const std::string& name) : b_(bytes), name_(name) {}
  size_t pos() const { return pos_; }
  size_t left() const { return b_.size() - pos_; }
  uint32_t crc_of(size_t from, size_t to, uint32_t seed = 0) const {
    return crc32(reinterpret_cast<const uint8_t*>(b_.data()) + from, to - from, seed);
  }
  [[noreturn]] void fail(const std::string& what) const { fail_at(pos_, what); }
  [[noreturn]] void fail_at(size_t at, const std::string& what) const {
    throw InputError(name_ + ": " + what + " (at byte " + std::to_string(at) + ")");
  }
  void need(size_t n, const char* what) const {
    if (left() < n) fail(std::string("truncated ") + what);
  }
  uint8_t u8() { need(1, "data"); return uint8_t(b_[pos_++]); }
  uint16_t u16() { uint16_t v; raw(&v, 2); return v; }
  uint32_t u32() { uint32_t v; raw(&v, 4); return v; }
  float f32() {
    float v;
    raw(&v, 4);
    if (!std::isfinite(v)) fail("non-finite number");
    return v;
  }
  Vec3 vec() { float x = f32(), y = f32(), z = f32(); return {x, y, z}; }
  uint32_t varint() {
    uint64_t v = 0;
    for (int shift = 0; shift < 35; shift += 7) {
      const uint8_t c = u8();
      v |= uint64_t(c & 0x7F) << shift;
      if (!(c & 0x80)) {
        if (v > 0xFFFFFFFFu) fail("source index out of range");
        return uint32_t(v);
      }
    }
    fail("malformed varint");
  }
  const uint8_t* here() const { return reinterpret_cast<const uint8_t*>(b_.data()) + pos_; }
  void skip(size_t n) {
    need(n, "data");
    pos_ += n;
  }
  void raw(void* p, size_t n) {
    need(n, "data");
    std::memcpy(p, b_.data() + pos_, n);
    pos_ += n;
  }

 private:
  std::string_view b_;
  const std::string& name_;
  size_t pos_ = 0;
};

uint32_t linear_source(const SampleSource& s, int grid) {
  return s.patch < 0 ? uint32_t(s.i) : uint32_t((int64_t(s.patch) * grid + s.i) * grid + s.j);
}

SampleSource source_from_linear(uint32_t k, SourceKind kind, int grid) {
  if (kind == SourceKind::Mesh) return {-1, int32_t(k), 0};
  const uint32_t g = uint32_t(grid);
  return {int32_t(k / (g * g)), int32_t(k / g % g), int32_t(k % g)};
}

void write_raw_record(ByteWriter& w, const DifferentialPoint& d) {
  for (uint8_t c : d.material.diffuse) w.u8(c);
  for (uint8_t c : d.material.specular) w.u8(c);
  w.vec(d.x);
  w.vec(d.frame.u);
  w.vec(d.frame.v);
  w.vec(d.frame.n);
  w.f32(float(d.frame.ku));
  w.f32(float(d.frame.kv));
  // §VI: one 0 byte when the size follows from eps/delta, else the stored size.
  if (d.explicit_size) {
    w.u8(1);
    w.f32(float(d.a));
    w.f32(float(d.b));
  } else {
    w.u8(0);
  }
}

CodecFrame codec_frame(const DpFileHeader& h) {
  return {h.bbox_min.cast<double>(), h.bbox_max.cast<double>(), double(h.delta)};
}

// §VI: parametric DPs need no size; mesh DPs (and fitted parametric ones) add 0, or two
// non-zero extent bytes.
void write_packed_record(ByteWriter& w, const DifferentialPoint& d, const CodecFrame& f, bool sized) {
  uint8_t record[kPackedRecordBytes];
  encode_packed(d, f, record);
  w.bytes.insert(w.bytes.end(), record, record + kPackedRecordBytes);
  if (!sized) return;
  if (d.explicit_size) {
    w.u8(encode_extent(d.a, f.delta));
    w.u8(encode_extent(d.b, f.delta));
  } else {
    w.u8(0);
  }
}

void resolve_size_from_bounds(DifferentialPoint& d, const DpFileHeader& h) {
  const Eigen::Vector2d ab = error_bound_extents(d.frame.ku, d.frame.kv, h.eps, h.delta);
  d.a = ab[0];
  d.b = ab[1];
}

// The size bytes of the packed and compressed encodings: w = 0 the eps/delta rectangle.
void resolve_size_codes(DifferentialPoint& d, uint8_t w, uint8_t h_code, const DpFileHeader& h) {
  if (w == 0) {
    resolve_size_from_bounds(d, h);
    return;
  }
  d.explicit_size = true;
  d.a = decode_extent(w, h.delta);
  d.b = decode_extent(h_code, h.delta);
}

DifferentialPoint read_packed_record(ByteReader& r, const DpFileHeader& h) {
  uint8_t record[kPackedRecordBytes];
  r.raw(record, kPackedRecordBytes);
  DifferentialPoint d = decode_packed(record, codec_frame(h));
  const uint8_t first = sized_records(h) ? r.u8() : 0;
  const uint8_t second = first == 0 ? 0 : r.u8();
  if (first != 0 && second == 0) r.fail("enlarged DP with a zero height byte");
  resolve_size_codes(d, first, second, h);
  return d;
}

DifferentialPoint read_raw_record(ByteReader& r, const DpFileHeader& h) {
  DifferentialPoint d;
  for (uint8_t& c : d.material.diffuse) c = r.u8();
  for (uint8_t& c : d.material.specular) c = r.u8();
  d.x = r.vec();
  d.frame.u = r.vec();
  d.frame.v = r.vec();
  d.frame.n = r.vec();
  d.frame.ku = r.f32();
  d.frame.kv = r.f32();
  const uint8_t size_tag = r.u8();
  if (size_tag == 1) {
    d.explicit_size = true;
    d.a = r.f32();
    d.b = r.f32();
    if (!(d.a > 0) || !(d.b > 0)) r.fail("non-positive rectangle size");
  } else if (size_tag == 0) {
    resolve_size_from_bounds(d, h);
  } else {
    r.fail("bad size tag " + std::to_string(size_tag));
  }
  return d;
}

}  // namespace

std::string dp_material_count_problem(uint32_t materials) {
  return "material_count " + std::to_string(materials) + " is more than a file may hold (" +
         std::to_string(kDpMaxMaterials) + ")";
}

namespace {

DpFileHeader parse_header(ByteReader& r, size_t file_size) {
  DpFileHeader h;
  r.need(kDpHeaderBytes, "header");
  char magic[4];
  r.raw(magic, 4);
  if (std::memcmp(magic, kMagic, 4) != 0) r.fail("not a .dp file (bad magic)");
  h.version = r.u16();
  if (h.version != 1) r.fail("unsupported version " + std::to_string(h.version));
  const uint8_t enc = r.u8();
  if (enc > uint8_t(DpEncoding::Compressed)) r.fail("unknown encoding " + std::to_string(enc));
  h.encoding = DpEncoding(enc);
  const uint8_t src = r.u8();
  if (src > 1) r.fail("unknown source kind " + std::to_string(src));
  h.source = src == 0 ? SourceKind::Mesh : SourceKind::Parametric;
  h.dp_count = r.u32();
  h.sample_count = r.u32();
  h.chunk_count = r.u32();
  h.grid = r.u16();
  h.flags = r.u16();
  if (h.flags & ~kDpFlagSizedRecords) r.fail("unknown flags " + std::to_string(h.flags));
  if (h.flags != 0 && (h.encoding == DpEncoding::Raw || h.source != SourceKind::Parametric))
    r.fail("the sized-records flag is for packed or compressed parametric files");
  const Vec3 lo = r.vec(), hi = r.vec();
  h.bbox_min = lo.cast<float>();
  h.bbox_max = hi.cast<float>();
  h.eps = r.f32();
  h.delta = r.f32();
  const uint32_t materials = r.u32();
  if (materials > kDpMaxMaterials) r.fail_at(56, dp_material_count_problem(materials));
  const uint32_t header_bytes = r.u32();
  if (!(h.eps > 0 && h.eps <= 1) || !(h.delta > 0)) r.fail("eps or delta out of range");
  if (!(h.bbox_min.array() <= h.bbox_max.array()).all()) r.fail("inverted bounding box");
  if (h.source == SourceKind::Parametric && h.grid < 2) r.fail("parametric file with grid < 2");
  if (const char* problem = dp_header_value_problem(h)) r.fail_at(24, problem);
  if (h.dp_count > h.sample_count) r.fail("more DPs than samples");
  // Every DP needs at least a record (a compressed one a bit), every chunk its header: bound
  // counts by size.
  const uint64_t most_dps = h.encoding == DpEncoding::Raw      ? file_size / kRawRecordBytes
                            : h.encoding == DpEncoding::Packed ? file_size / kPackedRecordBytes
                                                               : uint64_t(file_size) * kDpCompressedDpsPerByte;
  if (h.dp_count > most_dps || h.chunk_count > file_size / kDpChunkHeaderBytes) r.fail("counts larger than the file");
  if (uint64_t(header_bytes) != kDpHeaderBytes + 6ull * materials + 4 || header_bytes > file_size)
    r.fail("inconsistent header size");
  h.materials.resize(materials);
  for (Material& m : h.materials) {
    for (uint8_t& c : m.diffuse) c = r.u8();
    for (uint8_t& c : m.specular) c = r.u8();
  }
  const uint32_t expected = r.crc_of(0, r.pos());
  if (r.u32() != expected) r.fail("header checksum mismatch (corrupted file)");
  return h;
}


size_t varint_bytes(uint32_t v) {
  size_t n = 1;
  while (v >= 0x80) { v >>= 7; ++n; }
  return n;
}

// Source indices of one chunk: LEB128 steps, or a bitmask over their span where that is
// smaller (dense parametric runs).
void write_sources(ByteWriter& w, const std::vector<uint32_t>& src) {
  const uint32_t span = src.back() - src.front() + 1;
  size_t step_bytes = 0;
  for (size_t k = 1; k < src.size(); ++k) step_bytes += varint_bytes(src[k] - src[k - 1]);
  if (varint_bytes(span) + (span + 7) / 8 < step_bytes) {
    w.u8(kSourceBitmask);
    w.varint(span);
    std::vector<uint8_t> mask((span + 7) / 8, 0);
    for (uint32_t s : src) mask[(s - src.front()) / 8] |= uint8_t(1u << ((s - src.front()) % 8));
    w.bytes.insert(w.bytes.end(), mask.begin(), mask.end());
  } else {
    w.u8(kSourceSteps);
    for (size_t k = 1; k < src.size(); ++k) w.varint(src[k] - src[k - 1]);
  }
}

std::vector<uint32_t> read_sources(ByteReader& r, uint32_t first, uint32_t count, uint32_t sample_count) {
  if (first >= sample_count) r.fail("bad source index");
  std::vector<uint32_t> src;
  src.reserve(count);
  src.push_back(first);
  const uint8_t coding = r.u8();
  if (coding == kSourceSteps) {
    for (uint32_t k = 1; k < count; ++k) {
      const uint32_t step = r.varint();
      if (step == 0 || uint64_t(src.back()) + step >= sample_count) r.fail("bad source index");
      src.push_back(src.back() + step);
    }
  } else if (coding == kSourceBitmask) {
    const uint32_t span = r.varint();
    if (span == 0 || uint64_t(first) + span > sample_count) r.fail("bad source span");
    r.need((span + 7) / 8, "source bitmask");
    std::vector<uint8_t> mask((span + 7) / 8);
    r.raw(mask.data(), mask.size());
    if (!(mask[0] & 1)) r.fail("source bitmask does not start at the first source");
    for (uint32_t k = 1; k < span; ++k) {
      if (!(mask[k / 8] >> (k % 8) & 1)) continue;
      if (src.size() == count) r.fail("source bitmask holds more DPs than the chunk");
      src.push_back(first + k);
    }
    if (src.size() != count) r.fail("source bitmask holds fewer DPs than the chunk");
  } else {
    r.fail("unknown source coding " + std::to_string(coding));
  }
  return src;
}

// Within the range of the format's f32 numbers (NaN is not).
bool f32_finite(double x) { return std::abs(x) <= double(FLT_MAX); }

bool unit(const Vec3& a) { return a.allFinite() && std::abs(a.norm() - 1.0) <= kDpFrameTolerance; }

// A compressed chunk's payload (the reader at its start): its DPs, each checked as a packed
// record is, appended to `dps`; returns the last source index.
uint32_t read_compressed_chunk(ByteReader& r, const DpFileHeader& h, uint32_t c, uint32_t payload, uint32_t count,
                           uint32_t first_src, uint32_t material, std::vector<DifferentialPoint>& dps) {
  const size_t at = r.pos();
  std::vector<uint32_t> sources;
  std::vector<CompressedRecord> records;
  decode_compressed_chunk(r.here(), payload, count, first_src, h.sample_count, codec_frame(h), sized_records(h), sources,
                          records, [&](size_t offset, const std::string& what) {
                            r.fail_at(at + offset, "chunk " + std::to_string(c) + ": " + what);
                          });
  for (uint32_t k = 0; k < count; ++k) {
    DifferentialPoint& d = records[k].d;
    resolve_size_codes(d, records[k].w, records[k].h, h);
    if (const char* problem = dp_value_problem(d, h))
      r.fail_at(at, "chunk " + std::to_string(c) + ", DP " + std::to_string(k) + ": " + problem);
    d.src = source_from_linear(sources[k], h.source, h.grid);
    d.material = h.materials[material];
    dps.push_back(d);
  }
  r.skip(payload);
  return sources.back();
}

}  // namespace

const char* dp_header_value_problem(const DpFileHeader& h) {
  const double diagonal = (h.bbox_max - h.bbox_min).cast<double>().norm();
  if (!(diagonal > 0)) return "the bounding box has no extent (its maximum equals its minimum)";
  if (!f32_finite(diagonal)) return "the bounding box's diagonal overflows a 32-bit float";
  if (!(h.delta <= kDpMaxExtentScale * diagonal)) return "delta is more than 256 bounding-box diagonals";
  return nullptr;
}

const char* dp_value_problem(const DifferentialPoint& d, const DpFileHeader& h) {
  const Vec3 lo = h.bbox_min.cast<double>(), hi = h.bbox_max.cast<double>();
  const double diagonal = (hi - lo).norm();
  // packed positions are lo + q/65535 · (hi − lo) in double: inside up to rounding
  const double slack = 1e-6 * diagonal;
  if (!d.x.allFinite() || ((d.x - lo).array() < -slack).any() || ((hi - d.x).array() < -slack).any())
    return "position outside the bounding box";
  const PrincipalFrame& f = d.frame;
  if (!unit(f.u) || !unit(f.v) || !unit(f.n) || !(std::abs(f.u.dot(f.v)) <= kDpFrameTolerance) ||
      !(f.n.dot(f.u.cross(f.v)) >= 1.0 - kDpFrameTolerance))
    return "degenerate frame (u, v and n = u x v must be orthonormal)";
  if (!f32_finite(f.ku) || !f32_finite(f.kv)) return "non-finite curvature";
  const double bound = kDpMaxExtentScale * std::max(double(h.delta), diagonal);
  if (!(d.a > 0 && d.a <= bound && d.b > 0 && d.b <= bound))
    return "rectangle half-extent outside (0, 256 max(delta, diagonal)]";
  return nullptr;
}

std::vector<uint8_t> write_dp_file(const BuildResult& build, DpEncoding encoding, bool sized) {
  const int grid = build.kind == SourceKind::Parametric ? build.grid : 0;
  const bool packed = encoding != DpEncoding::Raw;  // packed or compressed: a material table
  const bool mesh = build.kind == SourceKind::Mesh;
  const bool fitted = packed && !mesh && (sized ||
      std::any_of(build.dps.begin(), build.dps.end(), [](const DifferentialPoint& d) { return d.explicit_size; }));
  std::vector<uint32_t> src(build.dps.size());
  for (size_t i = 0; i < build.dps.size(); ++i) src[i] = linear_source(build.dps[i].src, grid);

  // §VI: colours are written once per group of DPs that share them (packed encoding).
  std::vector<Material> materials;
  std::vector<uint32_t> material_of(build.dps.size(), kNoMaterial);
  if (packed) {
    for (size_t i = 0; i < build.dps.size(); ++i) {
      auto it = std::find(materials.begin(), materials.end(), build.dps[i].material);
      material_of[i] = uint32_t(it - materials.begin());
      if (it == materials.end()) materials.push_back(build.dps[i].material);
    }
    if (materials.size() > kDpMaxMaterials)
      throw InputError(std::to_string(materials.size()) + " distinct colours: a .dp file holds at most " +
                       std::to_string(kDpMaxMaterials) + " materials");
  }
  std::vector<uint32_t> order(build.dps.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return material_of[a] != material_of[b] ? material_of[a] < material_of[b] : src[a] < src[b];
  });
  std::vector<std::pair<size_t, size_t>> chunks;  // [first, end) in order
  for (size_t first = 0; first < order.size();) {
    size_t end = first + 1;
    while (end < order.size() && end - first < kDpMaxChunk && material_of[order[end]] == material_of[order[first]]) ++end;
    chunks.emplace_back(first, end);
    first = end;
  }

  ByteWriter w;
  w.bytes.insert(w.bytes.end(), kMagic, kMagic + 4);
  w.u16(1);
  w.u8(uint8_t(encoding));
  w.u8(mesh ? 0 : 1);
  w.u32(uint32_t(build.dps.size()));
  w.u32(uint32_t(build.samples));
  w.u32(uint32_t(chunks.size()));
  w.u16(uint16_t(grid));
  w.u16(fitted ? kDpFlagSizedRecords : 0);
  w.vec(build.bbox_min);
  w.vec(build.bbox_max);
  w.f32(float(build.eps));
  w.f32(float(build.delta));
  w.u32(uint32_t(materials.size()));
  w.u32(uint32_t(kDpHeaderBytes + 6 * materials.size() + 4));
  for (const Material& m : materials) {
    for (uint8_t c : m.diffuse) w.u8(c);
    for (uint8_t c : m.specular) w.u8(c);
  }
  w.u32(w.crc_from(0));
  // Quantise against the box as the reader will see it: the f32 numbers just written (the
  // compressed coding predicts from the box, so writer and reader must hold the same numbers;
  // GCC 12's -O2 vectoriser dropped the float rounding of double(float(x)) on some components).
  float box[6], delta;
  std::memcpy(box, w.bytes.data() + 24, sizeof box);
  std::memcpy(&delta, w.bytes.data() + 52, sizeof delta);
  const CodecFrame frame{Vec3(box[0], box[1], box[2]), Vec3(box[3], box[4], box[5]), double(delta)};

  std::vector<uint32_t> chunk_src;
  for (const auto& [first, end] : chunks) {
    const size_t at = w.bytes.size();
    chunk_src.clear();
    for (size_t k = first; k < end; ++k) chunk_src.push_back(src[order[k]]);
    w.u32(0);  // payload size, patched below
    w.u32(uint32_t(end - first));
    w.u32(material_of[order[first]]);
    w.u32(chunk_src.front());
    w.u32(0);  // checksum, patched below
    if (encoding == DpEncoding::Compressed) {
      std::vector<const DifferentialPoint*> chunk_dps;
      for (size_t k = first; k < end; ++k) chunk_dps.push_back(&build.dps[order[k]]);
      const std::vector<uint8_t> payload = encode_compressed_chunk(chunk_dps, chunk_src, frame, mesh || fitted);
      w.bytes.insert(w.bytes.end(), payload.begin(), payload.end());
    } else {
      write_sources(w, chunk_src);
      for (size_t k = first; k < end; ++k) {
        if (packed) write_packed_record(w, build.dps[order[k]], frame, mesh || fitted);
        else write_raw_record(w, build.dps[order[k]]);
      }
    }
    w.put_u32(at, uint32_t(w.bytes.size() - at - kDpChunkHeaderBytes));
    // The checksum covers the chunk header before it and the payload after it.
    const uint32_t header_crc = crc32(w.bytes.data() + at, 16);
    w.put_u32(at + 16, crc32(w.bytes.data() + at + kDpChunkHeaderBytes,
                             w.bytes.size() - at - kDpChunkHeaderBytes, header_crc));
  }
  return std::move(w.bytes);
}

std::vector<uint8_t> encode_build(BuildResult& build, DpEncoding encoding) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<uint8_t> file = write_dp_file(build, encoding);
  build.timings_ms.push_back(
      {"encode", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()});
  return file;
}

DpFileHeader read_dp_header(std::string_view bytes, const std::string& name) {
  ByteReader r(bytes, name);
  return parse_header(r, bytes.size());
}

DpFile read_dp_file(std::string_view bytes, const std::string& name) {
  ByteReader r(bytes, name);
  DpFile f;
  f.header = parse_header(r, bytes.size());
  const DpFileHeader& h = f.header;
  f.dps.reserve(h.dp_count);
  uint32_t previous_material = kNoMaterial, last_source = 0;
  for (uint32_t c = 0; c < h.chunk_count; ++c) {
    r.need(kDpChunkHeaderBytes, "chunk header");
    const size_t start = r.pos();
    const uint32_t payload = r.u32();
    const uint32_t count = r.u32();
    const uint32_t material = r.u32();
    const uint32_t source = r.u32();
    const uint32_t checksum = r.u32();
    r.need(payload, "chunk");
    const size_t end = r.pos() + payload;
    if (r.crc_of(r.pos(), end, r.crc_of(start, start + 16)) != checksum)
      r.fail("chunk " + std::to_string(c) + " checksum mismatch (corrupted file)");
    if (count == 0 || count > kDpMaxChunk) r.fail("bad chunk DP count " + std::to_string(count));
    if (f.dps.size() + count > h.dp_count) r.fail("more DPs than the header says");
    if (h.encoding == DpEncoding::Raw ? material != kNoMaterial : material >= h.materials.size())
      r.fail("bad material index");
    if (!f.dps.empty() && material == previous_material && source <= last_source)
      r.fail("source indices out of order");
    if (h.encoding == DpEncoding::Compressed) {
      last_source = read_compressed_chunk(r, h, c, payload, count, source, material, f.dps);
      previous_material = material;
      continue;
    }
    const std::vector<uint32_t> sources = read_sources(r, source, count, h.sample_count);
    for (uint32_t k = 0; k < count; ++k) {
      const size_t at = r.pos();
      DifferentialPoint d = h.encoding == DpEncoding::Raw ? read_raw_record(r, h) : read_packed_record(r, h);
      if (const char* problem = dp_value_problem(d, h))
        r.fail_at(at, "chunk " + std::to_string(c) + ", DP " + std::to_string(k) + ": " + problem);
      d.src = source_from_linear(sources[k], h.source, h.grid);
      if (h.encoding == DpEncoding::Packed) d.material = h.materials[material];
      f.dps.push_back(d);
    }
    previous_material = material;
    last_source = sources.back();
    if (r.pos() != end) r.fail("chunk size does not match its contents");
  }
  if (f.dps.size() != h.dp_count) r.fail("fewer DPs than the header says");
  if (r.left() != 0) r.fail("trailing bytes after the last chunk");
  return f;
}

}  // namespace dp
