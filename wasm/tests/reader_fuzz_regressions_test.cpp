// Inputs the reader fuzzer (wasm/tools/reader_fuzz.cpp, bench/fuzz_readers.sh) found or
// aimed at, one test each: every one is refused with an InputError or read with defined
// values, never a crash, undefined behaviour or an allocation the file cannot back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "input_error.h"
#include "mesh_reader.h"
#include "patch_readers.h"

namespace dp {
namespace {

std::string refusal(const std::string& bytes, const std::string& name) {
  try {
    MeshReadReport r;
    read_mesh(bytes, name, &r);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

const char* const kPlyAsciiHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";

TEST(MeshReaderFuzzed, AsciiPlyListLengthsBeyondAnyIntegerAreRefused) {
  // the length was converted to an integer before its range was checked: undefined for 1e300
  for (const char* length : {"1e300", "-1e300", "nan", "inf", "2.5"}) {
    const std::string why = refusal(std::string(kPlyAsciiHead) + length + " 0 1 2\n", "t.ply");
    EXPECT_NE(why.find("t.ply: face 0"), std::string::npos) << length << ": " << why;
  }
}

TEST(MeshReaderFuzzed, NanColoursBecomeBlack) {
  // a NaN channel survived the clamp to [0, 1] and was then converted to a byte (undefined)
  for (const std::string& file : {std::string("v 0 0 0 nan nan nan\nv 1 0 0 1 1 1\nv 0 1 0 1 1 1\nf 1 2 3\n"),
                                  std::string("COFF\n3 1 0\n0 0 0 nan 0 0 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n")}) {
    MeshReadReport r;
    const std::string name = file[0] == 'v' ? "t.obj" : "t.off";
    TriMesh mesh = read_mesh(file, name, &r);
    ASSERT_TRUE(r.has_colors) << name;
    const TriMesh::Color c = mesh.color(mesh.vertex_handle(0));
    EXPECT_EQ(int(c[0]), 0) << name;
  }
}

TEST(MeshReaderFuzzed, DuplicatesInAFanAreFoundAmongAllItsFaces) {
  // every face of a fan shares its smallest vertex: one bucket of the duplicate search,
  // which compared each face with every earlier one (quadratic in the file's size)
  const int n = 3000;
  std::string obj = "v 0 0 0\n";
  for (int k = 0; k <= n; ++k) obj += "v " + std::to_string(std::cos(k * 0.002)) + " " + std::to_string(std::sin(k * 0.002)) + " 0.1\n";
  for (int k = 0; k < n; ++k) obj += "f 1 " + std::to_string(k + 2) + " " + std::to_string(k + 3) + "\n";
  for (int k = 0; k < n; k += 3) obj += "f " + std::to_string(k + 3) + " " + std::to_string(k + 2) + " 1\n";  // reversed
  MeshReadReport r;
  const TriMesh mesh = read_mesh(obj, "fan.obj", &r);
  EXPECT_EQ(r.duplicate_faces, size_t(n / 3));
  EXPECT_EQ(mesh.n_faces(), size_t(n));
  // the first of each pair is the one kept: its orientation, (1, k+2, k+3)
  const auto f = *mesh.faces_begin();
  std::vector<int> corners;
  for (auto v : mesh.fv_range(f)) corners.push_back(v.idx());
  std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
  EXPECT_EQ(corners, (std::vector<int>{0, 1, 2}));
}

}  // namespace
}  // namespace dp
