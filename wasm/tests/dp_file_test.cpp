#include "dp_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "input_error.h"
#include "rectangle_size.h"

namespace {

dp::BuildResult small_parametric_build() {
  dp::BuildResult b;
  b.kind = dp::SourceKind::Parametric;
  b.grid = 3;
  b.patches = 2;
  b.samples = 18;
  b.eps = 0.05;
  b.delta = 0.5;
  b.bbox_min = {-2, -2, -2};  // holds every x below
  b.bbox_max = {2, 2, 2};
  for (int k : {17, 0, 4, 9, 10}) {  // out of order on purpose: the file sorts by source
    dp::DifferentialPoint d;
    d.x = {0.1 * k, -0.05 * k, 0.5};
    d.frame.ku = -2.0 + 0.1 * k;
    d.frame.kv = 0.5;
    const Eigen::Vector2d ab = dp::error_bound_extents(d.frame.ku, d.frame.kv, b.eps, b.delta);
    d.a = ab[0];
    d.b = ab[1];
    d.src = {k / 9, k / 3 % 3, k % 3};
    d.material.diffuse = {uint8_t(k), 2, 3};
    b.dps.push_back(d);
  }
  return b;
}

TEST(DpFile, RawRoundTripKeepsEveryField) {
  dp::BuildResult b = small_parametric_build();
  b.dps[2].explicit_size = true;
  b.dps[2].a = 0.123;
  b.dps[2].b = 0.456;
  const std::vector<uint8_t> bytes = dp::write_dp_file(b, dp::DpEncoding::Raw);
  const dp::DpFile f = dp::read_dp_file({reinterpret_cast<const char*>(bytes.data()), bytes.size()}, "t.dp");
  ASSERT_EQ(f.dps.size(), b.dps.size());
  EXPECT_EQ(f.header.grid, 3);
  EXPECT_EQ(f.header.sample_count, 18u);
  int previous = -1;
  for (const dp::DifferentialPoint& d : f.dps) {
    const int k = (d.src.patch * 3 + d.src.i) * 3 + d.src.j;
    EXPECT_GT(k, previous);
    previous = k;
    const auto& o = *std::find_if(b.dps.begin(), b.dps.end(), [&](const auto& e) {
      return e.src.patch == d.src.patch && e.src.i == d.src.i && e.src.j == d.src.j;
    });
    EXPECT_LT((d.x - o.x).norm(), 1e-6);
    EXPECT_NEAR(d.frame.ku, o.frame.ku, 1e-6);
    EXPECT_NEAR(d.a, o.a, 1e-6);
    EXPECT_NEAR(d.b, o.b, 1e-6);
    EXPECT_EQ(d.explicit_size, o.explicit_size);
    EXPECT_EQ(d.material.diffuse, o.material.diffuse);
  }
}

TEST(DpFile, PackedRoundTripGroupsMaterialsAndKeepsEnlargedSizes) {
  dp::BuildResult b = small_parametric_build();
  b.kind = dp::SourceKind::Mesh;
  b.grid = 0;
  for (size_t k = 0; k < b.dps.size(); ++k) {
    b.dps[k].src = {-1, int32_t(3 * k + 1), 0};
    b.dps[k].material.diffuse = {uint8_t(k % 2 ? 10 : 20), 0, 0};
    b.dps[k].frame.u = dp::Vec3(1, 1, 0).normalized();
    b.dps[k].frame.v = dp::Vec3(-1, 1, 0).normalized();
    b.dps[k].frame.n = dp::Vec3::UnitZ();
  }
  b.dps[1].explicit_size = true;
  b.dps[1].a = 0.7;
  b.dps[1].b = 0.05;
  const std::vector<uint8_t> bytes = dp::write_dp_file(b, dp::DpEncoding::Packed);
  // 5 DPs × (13 + 1) + 2 more size bytes for the enlarged one.
  const dp::DpFile f = dp::read_dp_file({reinterpret_cast<const char*>(bytes.data()), bytes.size()}, "p.dp");
  EXPECT_EQ(f.header.encoding, dp::DpEncoding::Packed);
  EXPECT_EQ(f.header.materials.size(), 2u);
  EXPECT_EQ(f.header.chunk_count, 2u);
  ASSERT_EQ(f.dps.size(), 5u);
  for (const dp::DifferentialPoint& d : f.dps) {
    const auto& o = b.dps[size_t(d.src.i - 1) / 3];
    EXPECT_EQ(d.material.diffuse, o.material.diffuse);
    EXPECT_LT((d.x - o.x).norm(), 4.0 / 65535);  // half a step (4/65535) per axis
    EXPECT_NEAR(d.frame.ku, o.frame.ku, 0.01 * std::abs(o.frame.ku));
    EXPECT_EQ(d.explicit_size, o.explicit_size);
    EXPECT_GE(d.a, o.a * (1 - 1e-3));
    EXPECT_LE(d.a, o.a * 1.05);
    EXPECT_LE(d.b, o.b * 1.05);
  }
  for (size_t n = 0; n < bytes.size(); ++n)
    EXPECT_THROW(dp::read_dp_file({reinterpret_cast<const char*>(bytes.data()), n}, "p.dp"), dp::InputError);
}

TEST(DpFile, EveryTruncationIsRefused) {
  const std::vector<uint8_t> bytes = dp::write_dp_file(small_parametric_build(), dp::DpEncoding::Raw);
  for (size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_THROW(dp::read_dp_file({reinterpret_cast<const char*>(bytes.data()), n}, "t.dp"), dp::InputError) << n;
  }
}

// Checksums on the header and on every chunk: no corrupted file is taken for a good one.
TEST(DpFile, CorruptedBytesAreAllRefused) {
  const std::vector<uint8_t> clean = dp::write_dp_file(small_parametric_build(), dp::DpEncoding::Raw);
  std::mt19937 rng(7);
  size_t accepted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<uint8_t> bytes = clean;
    for (int flips = 1 + trial % 4; flips > 0; --flips) bytes[rng() % bytes.size()] ^= uint8_t(1u << (rng() % 8));
    try {
      dp::read_dp_file({reinterpret_cast<const char*>(bytes.data()), bytes.size()}, "t.dp");
      ++accepted;
    } catch (const dp::InputError&) {
    }
  }
  EXPECT_EQ(accepted, 0u);
}

// At most kDpMaxMaterials: refused from material_count itself, before the header's size
// (2^24 + 1 materials would take 100 MB) is compared with the file's.
TEST(DpFile, AMaterialCountAboveTheCapIsRefused) {
  std::vector<uint8_t> bytes = dp::write_dp_file(small_parametric_build(), dp::DpEncoding::Packed);
  const uint32_t materials = dp::kDpMaxMaterials + 1, header_bytes = uint32_t(dp::kDpHeaderBytes + 6 * materials + 4);
  std::memcpy(&bytes[56], &materials, 4);
  std::memcpy(&bytes[60], &header_bytes, 4);
  const std::string_view file(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  for (auto read : {+[](std::string_view f) { dp::read_dp_header(f, "m.dp"); }, +[](std::string_view f) { dp::read_dp_file(f, "m.dp"); }}) {
    try {
      read(file);
      FAIL();
    } catch (const dp::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("material_count 16777217 is more than a file may hold (16777216) (at byte 56)"),
                std::string::npos) << e.what();
    }
  }
}

TEST(DpFile, BadMagicNamesTheFile) {
  const std::string junk = std::string(100, 'x');
  try {
    dp::read_dp_file(junk, "junk.dp");
    FAIL();
  } catch (const dp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.dp"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("magic"), std::string::npos);
  }
}

}  // namespace
