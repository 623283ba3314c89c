// Files whose fields are finite and whose checksums hold, but whose decoded values are not
// drawable (issue 13, defect 3): each is refused, naming what is wrong.
#include <gtest/gtest.h>

#include <cfloat>
#include <cstring>

#include "crc32.h"
#include "dp_file.h"
#include "input_error.h"
#include "rectangle_size.h"

namespace {

using Bytes = std::vector<uint8_t>;

// A unit-box mesh build: a saddle's DPs (ku = 2, kv = -1) on a 4 x 4 grid, every frame the
// coordinate axes, the last one enlarged.
dp::BuildResult saddle_build() {
  dp::BuildResult b;
  b.kind = dp::SourceKind::Mesh;
  b.samples = 16;
  b.eps = 0.02;
  b.delta = 0.02 * std::sqrt(3.0);
  b.bbox_min = {0, 0, 0};
  b.bbox_max = {1, 1, 1};
  for (int k = 0; k < 16; ++k) {
    dp::DifferentialPoint d;
    d.x = {(k % 4) / 3.0, (k / 4) / 3.0, 0.5};
    d.frame.ku = 2.0;
    d.frame.kv = -1.0;
    const Eigen::Vector2d ab = dp::error_bound_extents(d.frame.ku, d.frame.kv, b.eps, b.delta);
    d.a = ab[0];
    d.b = ab[1];
    d.src = {-1, k, 0};
    b.dps.push_back(d);
  }
  b.dps.back().explicit_size = true;
  b.dps.back().a = 0.3;
  b.dps.back().b = 0.2;
  return b;
}

uint32_t u32_at(const Bytes& f, size_t at) {
  uint32_t v;
  std::memcpy(&v, &f[at], 4);
  return v;
}
void put_u32(Bytes& f, size_t at, uint32_t v) { std::memcpy(&f[at], &v, 4); }
void put_f32(Bytes& f, size_t at, float v) { std::memcpy(&f[at], &v, 4); }

// Recomputes every checksum, so that only the decoded values are wrong.
void reseal(Bytes& f) {
  const size_t header = u32_at(f, 60);
  put_u32(f, header - 4, dp::crc32(f.data(), header - 4));
  for (size_t at = header; at < f.size();) {
    const size_t payload = u32_at(f, at);
    put_u32(f, at + 16, dp::crc32(f.data() + at + 20, payload, dp::crc32(f.data() + at, 16)));
    at += 20 + payload;
  }
}

dp::DpFile read(const Bytes& f) { return dp::read_dp_file({reinterpret_cast<const char*>(f.data()), f.size()}, "v.dp"); }

std::string refusal(const Bytes& f) {
  try {
    read(f);
  } catch (const dp::InputError& e) {
    return e.what();
  }
  return "accepted";
}

// Byte offset of record k of the raw saddle file: after the 68-byte header, the chunk
// header and the source coding, which take what the 16 records (one enlarged) leave.
size_t raw_record(size_t k) {
  const Bytes f = dp::write_dp_file(saddle_build(), dp::DpEncoding::Raw);
  return 68 + 20 + (u32_at(f, 68) - (63 * 16 + 8)) + 63 * k;
}

TEST(DpFileValues, TheSaddleFilesAreValid) {
  for (auto enc : {dp::DpEncoding::Raw, dp::DpEncoding::Packed}) {
    const Bytes f = dp::write_dp_file(saddle_build(), enc);
    EXPECT_EQ(read(f).dps.size(), 16u);
  }
}

TEST(DpFileValues, APackedFileWithAZeroBoxIsRefused) {
  // max = min makes the packed curvature's scale 1/diagonal infinite: ku = Infinity
  Bytes f = dp::write_dp_file(saddle_build(), dp::DpEncoding::Packed);
  for (int k = 0; k < 3; ++k) put_f32(f, 36 + 4 * k, 0.f);
  reseal(f);
  EXPECT_NE(refusal(f).find("the bounding box has no extent"), std::string::npos) << refusal(f);
}

TEST(DpFileValues, AHugeDeltaIsRefused) {
  // delta = 3.4e38: the enlarged DP's half-extents decode past the largest float
  for (auto enc : {dp::DpEncoding::Raw, dp::DpEncoding::Packed}) {
    Bytes f = dp::write_dp_file(saddle_build(), enc);
    put_f32(f, 52, 3.4e38f);
    reseal(f);
    EXPECT_NE(refusal(f).find("delta is more than 256 bounding-box diagonals"), std::string::npos) << refusal(f);
  }
}

TEST(DpFileValues, ABoxWhoseDiagonalOverflowsIsRefused) {
  Bytes f = dp::write_dp_file(saddle_build(), dp::DpEncoding::Raw);
  for (int k = 0; k < 3; ++k) {
    put_f32(f, 24 + 4 * k, -3.4e38f);
    put_f32(f, 36 + 4 * k, 3.4e38f);
  }
  reseal(f);
  EXPECT_NE(refusal(f).find("diagonal overflows"), std::string::npos) << refusal(f);
}

TEST(DpFileValues, ARawPositionOutsideTheBoxIsRefused) {
  Bytes f = dp::write_dp_file(saddle_build(), dp::DpEncoding::Raw);
  put_f32(f, raw_record(3) + 6, 3.4e38f);
  reseal(f);
  const std::string why = refusal(f);
  EXPECT_NE(why.find("chunk 0, DP 3: position outside the bounding box"), std::string::npos) << why;
  EXPECT_NE(why.find("at byte " + std::to_string(raw_record(3))), std::string::npos) << why;
}

TEST(DpFileValues, DegenerateRawFramesAreRefused) {
  // zero frames, frames at ±3.4e38, and u = v (n = u x v = 0)
  for (const float value : {0.f, 3.4e38f, -3.4e38f}) {
    Bytes f = dp::write_dp_file(saddle_build(), dp::DpEncoding::Raw);
    for (int c = 0; c < 9; ++c) put_f32(f, raw_record(5) + 18 + 4 * c, value);
    reseal(f);
    EXPECT_NE(refusal(f).find("DP 5: degenerate frame"), std::string::npos) << value << ": " << refusal(f);
  }
  Bytes f = dp::write_dp_file(saddle_build(), dp::DpEncoding::Raw);
  std::memcpy(&f[raw_record(5) + 30], &f[raw_record(5) + 18], 12);
  reseal(f);
  EXPECT_NE(refusal(f).find("DP 5: degenerate frame"), std::string::npos) << refusal(f);
}

TEST(DpFileValues, RawExtentsBeyondTheBoundAreRefused) {
  // the enlarged DP's stored half-extent; 256 max(delta, diagonal) is 443 here
  for (const float a : {3.4e38f, 500.f}) {
    Bytes f = dp::write_dp_file(saddle_build(), dp::DpEncoding::Raw);
    put_f32(f, raw_record(15) + 63, a);
    reseal(f);
    EXPECT_NE(refusal(f).find("DP 15: rectangle half-extent outside"), std::string::npos) << a << ": " << refusal(f);
  }
  Bytes f = dp::write_dp_file(saddle_build(), dp::DpEncoding::Raw);
  put_f32(f, raw_record(15) + 63, 400.f);  // within the bound: accepted
  reseal(f);
  EXPECT_FLOAT_EQ(float(read(f).dps[15].a), 400.f);
}

TEST(DpFileValues, AFlatDpOfAHugeDeltaIsRefused) {
  // ku = kv = 0 takes a = b = delta: a delta at the bound passes, a larger one does not
  dp::BuildResult b = saddle_build();
  for (auto& d : b.dps) d.frame.ku = d.frame.kv = 0;
  Bytes f = dp::write_dp_file(b, dp::DpEncoding::Raw);
  const float largest = float(256 * std::sqrt(3.0));
  put_f32(f, 52, largest);
  reseal(f);
  EXPECT_FLOAT_EQ(float(read(f).dps[0].a), largest);
  put_f32(f, 52, largest * 1.01f);
  reseal(f);
  EXPECT_NE(refusal(f).find("delta is more than 256"), std::string::npos) << refusal(f);
}

TEST(DpFileValues, TheBuildRefusesADeltaTheReadersWould) {
  dp::BuildOptions o;
  o.simplify = false;
  o.delta = 1000;  // the triangle's diagonal is sqrt(2)
  EXPECT_THROW(dp::build_differential_points("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "tri.obj", o), dp::InputError);
  o.delta = 300;
  EXPECT_EQ(dp::build_differential_points("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "tri.obj", o).dps.size(), 3u);
}

}  // namespace
