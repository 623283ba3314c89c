// The compressed encoding (dp_compressed_chunk.h, FORMAT.md "Compressed chunk"): built
// models and random DPs decode within the bounds (position half a 16-bit step, u as an axis
// and n within 0.6°, ku within 0.1%) and to the packed encoding's positions, rho and sizes;
// hierarchy nodes are coded on their own and a partial download opens up to its last whole
// node; damaged payloads that get past the checksums are refused or decode to valid DPs.
#include "dp_compressed_chunk.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>
#include <tuple>

#include "analytic_meshes.h"
#include "dp_file.h"
#include "dp_file_v2.h"
#include "dp_mutations.h"
#include "input_error.h"
#include "mesh_text.h"
#include "rectangle_size.h"
#include "test_files.h"

namespace dp {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

std::string_view view(const std::vector<uint8_t>& bytes, size_t size) {
  return std::string_view(reinterpret_cast<const char*>(bytes.data()), size);
}

using Key = std::tuple<int, int, int>;
Key key_of(const DifferentialPoint& d) { return {d.src.patch, d.src.i, d.src.j}; }

struct Worst {
  double position = 0, u = 0, n = 0, ku = 0;
};

// Decoded against built (matched by source) and against the packed decode of the same build.
Worst check_against(const std::vector<DifferentialPoint>& built, const std::vector<DifferentialPoint>& decoded,
                    const std::vector<DifferentialPoint>& packed, const BuildResult& b) {
  std::map<Key, const DifferentialPoint*> truth, as_packed;
  for (const auto& d : built) truth[key_of(d)] = &d;
  for (const auto& d : packed) as_packed[key_of(d)] = &d;
  EXPECT_EQ(decoded.size(), built.size());
  const Vec3 lo = b.bbox_min.cast<float>().cast<double>(), hi = b.bbox_max.cast<float>().cast<double>();
  const Vec3 step = (hi - lo) / 65535.0;
  Worst w;
  for (const auto& d : decoded) {
    const DifferentialPoint& t = *truth.at(key_of(d));
    const DifferentialPoint& p = *as_packed.at(key_of(d));
    for (int c = 0; c < 3; ++c) {
      // both encodings clamp a built position outside the f32 box (the jittered torus has
      // some) to it: the bound is for the others
      if (step[c] > 0 && t.x[c] >= lo[c] && t.x[c] <= hi[c]) w.position = std::max(w.position, std::abs(d.x[c] - t.x[c]) / step[c]);
      EXPECT_EQ(d.x[c], p.x[c]);  // the same 16-bit grid
    }
    w.u = std::max(w.u, std::atan2(d.frame.u.cross(t.frame.u).norm(), std::abs(d.frame.u.dot(t.frame.u))) * kDeg);
    w.n = std::max(w.n, std::atan2(d.frame.n.cross(t.frame.n).norm(), d.frame.n.dot(t.frame.n)) * kDeg);
    if (t.frame.ku != 0) w.ku = std::max(w.ku, std::abs(d.frame.ku - t.frame.ku) / std::abs(t.frame.ku));
    EXPECT_EQ(d.frame.ku == 0, p.frame.ku == 0);
    if (d.frame.ku != 0) EXPECT_DOUBLE_EQ(d.frame.kv / d.frame.ku, p.frame.kv / p.frame.ku);  // one rho code
    EXPECT_EQ(d.explicit_size, p.explicit_size);
    if (d.explicit_size) {
      EXPECT_EQ(d.a, p.a);
      EXPECT_EQ(d.b, p.b);
    }
    EXPECT_TRUE(d.material == p.material);
  }
  return w;
}

void expect_within_bounds(const Worst& w) {
  EXPECT_LE(w.position, 0.5 + 1e-6);
  EXPECT_LE(w.u, kCompressedAngleBound);
  EXPECT_LE(w.n, kCompressedAngleBound);
  EXPECT_LE(w.ku, kCompressedCurvatureBound);
}

std::vector<DifferentialPoint> decode(const BuildResult& b, DpEncoding encoding) {
  const std::vector<uint8_t> file = write_dp_file(b, encoding);
  return read_dp_file(view(file, file.size()), "t.dp").dps;
}

const BuildResult& torus_build() {
  static const BuildResult b = [] {
    BuildOptions options;
    options.fit = true;
    return build_differential_points(obj_text(analytic::torus(1.0, 0.4, 6000, true, 3).mesh), "torus.obj", options);
  }();
  return b;
}

TEST(DpFileCompressed, MeshRoundTripsWithinTheBounds) {
  const BuildResult& b = torus_build();
  const std::vector<DifferentialPoint> got = decode(b, DpEncoding::Compressed);
  const Worst w = check_against(b.dps, got, decode(b, DpEncoding::Packed), b);
  expect_within_bounds(w);
  const size_t compressed = write_dp_file(b, DpEncoding::Compressed).size(), packed = write_dp_file(b, DpEncoding::Packed).size();
  EXPECT_LT(compressed, packed * 2 / 3);
  std::printf("[compressed] torus: %zu DPs, %.2f B/DP (packed %.2f); worst position %.3f steps, u %.3f°, n %.3f°, ku %.5f\n",
              b.dps.size(), double(compressed) / b.dps.size(), double(packed) / b.dps.size(), w.position, w.u, w.n, w.ku);
}

// The position along the normal and the frame are predicted from the reference's osculating
// paraboloid: on a torus (both curvature signs, ku ≠ kv) the DPs cost well under the same DPs
// with their curvatures' signs turned, which bend every prediction the wrong way (each DP
// codes the same curvature magnitudes and sign changes, so only the predictions differ).
TEST(DpFileCompressed, PredictionsFollowTheReferencesSecondOrderSurface) {
  const BuildResult& b = torus_build();
  BuildResult turned = b;
  for (DifferentialPoint& d : turned.dps) d.frame.ku = -d.frame.ku, d.frame.kv = -d.frame.kv;
  const size_t right = write_dp_file(b, DpEncoding::Compressed).size(), wrong = write_dp_file(turned, DpEncoding::Compressed).size();
  std::printf("[compressed] torus: %zu bytes, %zu with the curvatures' signs turned\n", right, wrong);
  EXPECT_LT(right, wrong * 9 / 10);
}

// Model 1, mode 0, twelve empty tables and a stream whose state 2^23 has slot 0: the first
// DP's first field has no table (the JS decoder once hung on it; tests/dp_compressed.test.js).
TEST(DpFileCompressed, AFieldWhoseTableIsLeftOutIsRefused) {
  std::vector<uint8_t> payload{1, 0};
  payload.insert(payload.end(), 12, 0);
  payload.insert(payload.end(), {4, 0x00, 0x80, 0x00, 0x00});
  const CodecFrame f{Vec3::Zero(), Vec3::Ones(), 0.1};
  std::vector<uint32_t> src;
  std::vector<CompressedRecord> out;
  try {
    decode_compressed_chunk(payload.data(), payload.size(), 1, 0, 10, f, false, src, out,
                            [](size_t, const std::string& why) { throw std::runtime_error(why); });
    FAIL() << "decoded";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "compressed chunk codes a field its tables leave out");
  }
}

TEST(DpFileCompressed, FittedPatchesRoundTripWithinTheBounds) {
  BuildOptions options;
  options.fit = true;
  options.grid = 12;
  const BuildResult b = build_differential_points(read_test_model("teapot.bpt"), "teapot.bpt", options);
  ASSERT_TRUE(std::any_of(b.dps.begin(), b.dps.end(), [](const DifferentialPoint& d) { return d.explicit_size; }));
  const std::vector<DifferentialPoint> got = decode(b, DpEncoding::Compressed);
  expect_within_bounds(check_against(b.dps, got, decode(b, DpEncoding::Packed), b));
}

// No neighbour predicts anything: frames, curvatures (flat ones, both signs, the ends of the
// log scale), sizes and sources at random, several materials and chunks.
TEST(DpFileCompressed, RandomDpsRoundTripWithinTheBounds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> g;
  BuildResult b;
  b.kind = SourceKind::Mesh;
  b.eps = 0.02;
  b.delta = 0.05;
  b.bbox_min = {-1, -2, 0};
  b.bbox_max = {3, 1, 0.5};
  b.samples = 40000;
  std::vector<uint32_t> sources(b.samples);
  std::iota(sources.begin(), sources.end(), 0u);
  std::shuffle(sources.begin(), sources.end(), rng);
  for (int k = 0; k < 9000; ++k) {
    DifferentialPoint d;
    d.x = b.bbox_min + (b.bbox_max - b.bbox_min).cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng)));
    d.frame.u = Vec3(g(rng), g(rng), g(rng)).normalized();
    d.frame.v = d.frame.u.cross(Vec3(g(rng), g(rng), g(rng))).normalized();
    d.frame.n = d.frame.u.cross(d.frame.v);
    const int kind = k % 10;
    d.frame.ku = kind == 0 ? 0.0 : (unit(rng) < 0.5 ? -1 : 1) * std::exp(kind == 1 ? 20.0 * (unit(rng) - 0.5) : 12 * unit(rng) - 6);
    d.frame.kv = d.frame.ku * (2 * unit(rng) - 1);
    const Eigen::Vector2d ab = error_bound_extents(d.frame.ku, d.frame.kv, b.eps, b.delta);
    d.explicit_size = k % 3 == 0;
    d.a = d.explicit_size ? b.delta * std::exp2(6 * unit(rng) - 3) : ab[0];
    d.b = d.explicit_size ? b.delta * std::exp2(6 * unit(rng) - 3) : ab[1];
    d.src = {-1, int32_t(sources[k]), 0};
    d.material.diffuse = {uint8_t(k % 3), 0, 0};
    b.dps.push_back(d);
  }
  const std::vector<DifferentialPoint> got = decode(b, DpEncoding::Compressed);
  // the extremes of the log scale are clamped alike in both encodings: bound the rest
  std::vector<DifferentialPoint> in_range;
  for (const DifferentialPoint& d : b.dps)
    if (d.frame.ku == 0 || std::abs(std::log(std::abs(d.frame.ku) * (b.bbox_max - b.bbox_min).norm())) < 15.9) in_range.push_back(d);
  const Worst w = check_against(b.dps, got, decode(b, DpEncoding::Packed), b);
  EXPECT_LE(w.position, 0.5 + 1e-6);
  EXPECT_LE(w.u, kCompressedAngleBound);
  EXPECT_LE(w.n, kCompressedAngleBound);
  BuildResult bounded = b;
  bounded.dps = in_range;
  EXPECT_LE(check_against(bounded.dps, decode(bounded, DpEncoding::Compressed), decode(bounded, DpEncoding::Packed), bounded).ku,
            kCompressedCurvatureBound);
}

TEST(DpFileCompressed, HierarchyNodesAreCodedOnTheirOwnAndOpenUpToTheLastWholeNode) {
  BuildOptions options;
  options.eps = 0.05;
  options.delta = 0.06;
  options.levels = 3;
  const BuildResult b = build_differential_points(obj_text(analytic::torus(1.0, 0.4, 12000, true, 9).mesh), "torus.obj", options);
  size_t nodes = 0;
  const std::vector<uint8_t> file = write_dp_hierarchy_file(b, DpEncoding::Compressed, &nodes);
  const std::vector<uint8_t> packed = write_dp_hierarchy_file(b, DpEncoding::Packed);
  ASSERT_GT(nodes, 4u);
  EXPECT_LT(file.size(), packed.size() * 2 / 3);
  const DpHierarchyFile full = read_dp_hierarchy_file(view(file, file.size()), "t.dp");
  const DpHierarchyFile as_packed = read_dp_hierarchy_file(view(packed, packed.size()), "t.dp");
  ASSERT_TRUE(full.incomplete.empty()) << full.incomplete;
  for (size_t i = 0; i < full.nodes.size(); ++i) {
    ASSERT_EQ(full.node_dps[i].size(), as_packed.node_dps[i].size());
    for (size_t k = 0; k < full.node_dps[i].size(); ++k) {
      const DifferentialPoint &c = full.node_dps[i][k], &p = as_packed.node_dps[i][k];
      EXPECT_EQ(c.src.i, p.src.i);
      EXPECT_EQ(c.x, p.x);
      // sizes from eps/delta follow the decoded curvature (within 0.1%); stored ones are the same byte
      EXPECT_NEAR(c.a, p.a, (c.explicit_size ? 0.0 : 2 * kCompressedCurvatureBound) * p.a);
      EXPECT_GE(std::abs(full.node_dps[i][k].frame.n.dot(as_packed.node_dps[i][k].frame.n)), std::cos(1.2 / kDeg));
    }
  }
  // Cut inside every node: the nodes before it are whole and decode as in the full file.
  for (const DpNode& n : full.nodes) {
    if (n.bytes < 2) continue;
    const DpHierarchyFile f = read_dp_hierarchy_file(view(file, n.offset + n.bytes / 2), "t.dp");
    EXPECT_FALSE(f.incomplete.empty());
    for (size_t i = 0; i < f.nodes.size(); ++i) {
      const bool whole = f.nodes[i].offset + f.nodes[i].bytes <= n.offset + n.bytes / 2;
      EXPECT_EQ(bool(f.present[i]), whole);
      if (whole) EXPECT_EQ(f.node_dps[i].size(), full.node_dps[i].size());
    }
  }
}

TEST(DpFileCompressed, EveryTruncationIsRefused) {
  const std::vector<uint8_t> file = write_dp_file(torus_build(), DpEncoding::Compressed);
  for (size_t size = 0; size < file.size(); size += 1 + size / 64)
    EXPECT_THROW(read_dp_file(view(file, size), "t.dp"), InputError) << size;
}

// What bench/fuzz_decoders.sh does with 10^5 files, a few thousand here (under ASan + UBSan
// in scripts/test.sh): with the checksums resealed a damaged payload reaches the entropy
// decoder, which refuses it or decodes DPs that pass every value check.
TEST(DpFileCompressed, MutatedFilesAreRefusedOrDecodeToValidDps) {
  BuildResult b = torus_build();
  b.dps.resize(1500);  // a file of one chunk and one of several, both small
  BuildResult two = b;
  for (size_t k = 0; k < two.dps.size(); k += 2) two.dps[k].material.diffuse = {9, 9, 9};
  std::vector<std::string> seeds;
  for (const BuildResult* build : {&b, &two}) {
    const std::vector<uint8_t> file = write_dp_file(*build, DpEncoding::Compressed);
    seeds.emplace_back(file.begin(), file.end());
  }
  std::mt19937_64 rng(16);
  size_t refused = 0, decoded = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string s = mutate_dp_bytes(seeds[i % 2], rng);
    reseal_dp_checksums(s);
    try {
      const DpFile f = read_dp_file(s, "fuzz.dp");
      for (const DifferentialPoint& d : f.dps) ASSERT_EQ(dp_value_problem(d, f.header), nullptr);
      ++decoded;
    } catch (const InputError&) {
      ++refused;
    }
  }
  EXPECT_GT(refused, 2000u);
  std::printf("[compressed] 3000 resealed mutations: %zu refused, %zu decoded\n", refused, decoded);
}

}  // namespace
}  // namespace dp
