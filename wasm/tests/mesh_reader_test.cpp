// read_mesh: the real models with exact counts, every format from small in-memory files,
// every malformed input refused with a one-line InputError, and each repair counted.
#include "mesh_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "byte_source.h"
#include "input_error.h"
#include "mesh_soup.h"
#include "test_files.h"

namespace dp {
namespace {

TriMesh load(const std::string& bytes, const std::string& name, MeshReadReport& r) {
  return read_mesh(bytes, name, &r);
}

// The reason must be one line, name the file and say what is wrong.
void expect_refused(const std::string& bytes, const std::string& name, const std::string& what) {
  MeshReadReport r;
  try {
    read_mesh(bytes, name, &r);
    ADD_FAILURE() << name << ": accepted, expected an error mentioning '" << what << "'";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(name), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

// Little-endian binary helpers for building PLY and STL files in memory.
template <class T>
void put(std::string& s, T v, bool big_endian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

// ---- the real models -------------------------------------------------------------------

struct Model {
  const char* file;
  size_t vertices, faces, degenerate, duplicate, nonmanifold, isolated;
};
void PrintTo(const Model& m, std::ostream* os) { *os << m.file; }

class MeshReaderModels : public ::testing::TestWithParam<Model> {};

TEST_P(MeshReaderModels, LoadsWithExactCounts) {
  const Model& m = GetParam();
  const std::string bytes = read_test_model(m.file);
  MeshReadReport r;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const TriMesh mesh = load(bytes, m.file, r);
  const double cpu_ms = 1e3 * double(std::clock() - c0) / CLOCKS_PER_SEC;
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ MeshReader ] %-20s %7zu vertices %7zu faces, loaded in %6.1f ms wall, %6.1f ms cpu (%.1f MB)\n",
              m.file, r.vertices, r.faces, ms, cpu_ms, bytes.size() / 1e6);
  for (const auto& n : r.notes) std::printf("[ MeshReader ]   note: %s\n", n.c_str());
  ASSERT_EQ(r.vertices, m.vertices);
  ASSERT_EQ(r.faces, m.faces);
  EXPECT_EQ(mesh.n_vertices(), m.vertices);
  EXPECT_EQ(mesh.n_faces(), m.faces);
  EXPECT_EQ(r.degenerate_faces, m.degenerate);
  EXPECT_EQ(r.duplicate_faces, m.duplicate);
  EXPECT_EQ(r.nonmanifold_faces, m.nonmanifold);
  EXPECT_EQ(r.isolated_vertices, m.isolated);
  EXPECT_FALSE(r.has_colors);
  for (auto f : mesh.faces()) ASSERT_NEAR(mesh.normal(f).norm(), 1.0, 1e-9);
}

// Counts checked against an independent count of the files (Python, by hand):
//  - the bunny file lists 1113 vertices that no face uses;
//  - Igea's one strip list of 373,830 indices (35,048 restarts at -1) decodes to 268,686
//    triangles, no duplicates, all 134,345 vertices used;
//  - Suzanne has 32 triangles and 468 quads (968 triangles), but two quads fold onto each
//    other sharing three vertices, so their fans give one triangle twice (dropped) and one
//    whose edge is already used in the same direction (kept on 3 vertex copies: 507 + 3).
INSTANTIATE_TEST_SUITE_P(MeshReader, MeshReaderModels,
                         ::testing::Values(Model{"stanford-bunny.obj", 34834, 69451, 0, 0, 0, 1113},
                                           Model{"igea.ply", 134345, 268686, 0, 0, 0, 0},
                                           Model{"fandisk.obj", 6475, 12946, 0, 0, 0, 0},
                                           Model{"spot.obj", 2930, 5856, 0, 0, 0, 0},
                                           Model{"suzanne.obj", 510, 967, 0, 1, 1, 0}),
                         [](const auto& info) {
                           std::string s = info.param.file;
                           return s.substr(0, s.find_first_of(".-"));
                         });

// ---- each format -----------------------------------------------------------------------

TEST(MeshReaderObj, QuadBecomesTwoTriangles) {
  MeshReadReport r;
  const TriMesh m = load("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", "quad.obj", r);
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.faces, 2u);
  EXPECT_TRUE(r.notes.empty());
  EXPECT_DOUBLE_EQ(m.point(m.vertex_handle(2))[1], 1.0);
}

TEST(MeshReaderObj, CornerFormsNegativeIndicesAndIgnoredStatements) {
  const std::string obj =
      "# comment\nmtllib a.mtl\no thing\ng group\ns 1\nusemtl red\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1.0\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
      "f 1/1 2/2 3/3\n"
      "f 1//1 3//1 4//1\n"
      "f -4/1/1 -2/3/1 -1/2/1\n"  // 1 3 4 again: a duplicate
      "l 1 2\np 1\n"
      "cstype bezier\ndeg 3\ncurv 0 1 1 2 3 4\nparm u 0 1\nend\n";
  MeshReadReport r;
  load(obj, "forms.obj", r);
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.faces, 2u);
  EXPECT_EQ(r.duplicate_faces, 1u);
}

TEST(MeshReaderObj, VertexColoursKept) {
  MeshReadReport r;
  const TriMesh m = load("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n", "rgb.obj", r);
  ASSERT_TRUE(r.has_colors);
  ASSERT_TRUE(m.has_vertex_colors());
  EXPECT_EQ(m.color(m.vertex_handle(0)), TriMesh::Color(255, 0, 0));
  EXPECT_EQ(m.color(m.vertex_handle(2)), TriMesh::Color(0, 0, 255));
}

TEST(MeshReaderObj, PartialVertexColoursDroppedWithNote) {
  MeshReadReport r;
  const TriMesh m = load("v 0 0 0\nv 1 0 0 0 1 0\nv 0 1 0\nf 1 2 3\n", "some.obj", r);
  EXPECT_FALSE(r.has_colors);
  EXPECT_FALSE(m.has_vertex_colors());
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("colours ignored"), std::string::npos);
}

TEST(MeshReaderPly, AsciiWithColours) {
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 10 20 30\n4 0 1 2 3\n";
  MeshReadReport r;
  const TriMesh m = load(ply, "a.ply", r);
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.faces, 2u);
  ASSERT_TRUE(r.has_colors);
  EXPECT_EQ(m.color(m.vertex_handle(3)), TriMesh::Color(10, 20, 30));
}

std::string binary_ply(bool big_endian) {
  std::string s = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                  "property uchar intensity\n"
                  "element face 2\nproperty list uchar uint vertex_indices\nproperty float quality\nend_header\n";
  const double p[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.123456789012345}};
  for (const auto& v : p) {
    for (double c : v) put(s, c, big_endian);
    put<uint8_t>(s, 7);
  }
  const uint32_t f[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& t : f) {
    put<uint8_t>(s, 3);
    for (uint32_t i : t) put(s, i, big_endian);
    put(s, 0.5f, big_endian);
  }
  return s;
}

TEST(MeshReaderPly, BinaryBothByteOrders) {
  for (bool be : {false, true}) {
    MeshReadReport r;
    const TriMesh m = load(binary_ply(be), "b.ply", r);
    EXPECT_EQ(r.vertices, 4u) << be;
    EXPECT_EQ(r.faces, 2u) << be;
    EXPECT_FALSE(r.has_colors);
    EXPECT_EQ(m.point(m.vertex_handle(3))[2], 0.123456789012345) << "doubles kept exactly";
  }
}

// A source that hands out its bytes as read() asks, and remembers the largest read.
class CountingSource final : public ByteSource {
 public:
  explicit CountingSource(const std::string& bytes) : bytes_(bytes) {}
  size_t size() const override { return bytes_.size(); }
  void read(size_t offset, size_t n, char* dst) override {
    largest = std::max(largest, n);
    total += n;
    bytes_.copy(dst, n, offset);
  }
  size_t largest = 0, total = 0;

 private:
  const std::string& bytes_;
};

// A grid of n × n vertices (doubles, so values land across window borders at odd offsets;
// or the floats nearest them) with a colour byte between x and z, and its quads as triangles
// in lists of uchar/int.
std::string grid_ply(int n, const std::string& format, bool floats = false) {
  const bool ascii = format == "ascii";
  const std::string type = floats ? "float" : "double";
  std::string s = "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(n * n) + "\nproperty " + type +
                  " x\nproperty uchar flags\nproperty " + type + " y\nproperty " + type + " z\nelement face " +
                  std::to_string(2 * (n - 1) * (n - 1)) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double x = i * 0.1 + 1e-9 * j, y = j * 0.1, z = std::sin(0.01 * i * j);
      if (floats) {
        x = float(x);
        y = float(y);
        z = float(z);
      }
      if (ascii) {
        char line[96];
        std::snprintf(line, sizeof line, "%.17g 7 %.17g %.17g\n", x, y, z);
        s += line;
      } else {
        auto put_value = [&](double v) { floats ? put(s, float(v), false) : put(s, v, false); };
        put_value(x);
        s += char(7);
        put_value(y);
        put_value(z);
      }
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      for (const auto& t : {std::array<int, 3>{a, b, d}, std::array<int, 3>{a, d, c}}) {
        if (ascii) {
          s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
        } else {
          s += char(3);
          for (int k : t) put(s, int32_t(k), false);
        }
      }
    }
  return s;
}

// A binary body bigger than the reader's window (4 MB) comes through in slices no bigger
// than the window, and reads into the same soup as the same mesh in ASCII (read whole).
TEST(MeshReaderPly, BinaryBodyReadThroughAWindow) {
  const int n = 420;  // 176k vertices of 25 bytes and 350k faces of 13: 9 MB
  const std::string binary = grid_ply(n, "binary_little_endian"), ascii = grid_ply(n, "ascii");
  ASSERT_GT(binary.size(), size_t(8) << 20);
  CountingSource src(binary);
  const MeshSoup a = read_mesh_soup(src, "grid.ply");
  EXPECT_LE(src.largest, size_t(4) << 20) << "no read bigger than the window";
  EXPECT_EQ(src.total, binary.size()) << "every byte read once";
  const MeshSoup b = read_mesh_soup(ascii, "grid.ply");
  ASSERT_EQ(a.points.size(), size_t(n) * n);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]) << "point " << i;
  EXPECT_TRUE(a.corners == b.corners);
  EXPECT_EQ(a.corners.size(), size_t(6) * (n - 1) * (n - 1));
  // cut short in the second window: refused as truncated, with the item it stopped at
  const std::string cut = binary.substr(0, (size_t(6) << 20) + 3);
  CountingSource cut_src(cut);
  try {
    read_mesh_soup(cut_src, "cut.ply");
    ADD_FAILURE() << "a truncated file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("face "), std::string::npos) << e.what();
  }
}

// A binary PLY of float32 positions is held as floats (half the bytes of a scan's soup) and
// reads back exactly the file's values; doubles and text stay doubles.
TEST(MeshReaderPly, FloatPositionsHeldAsFloatsLosingNothing) {
  const int n = 40;
  const MeshSoup f = read_mesh_soup(grid_ply(n, "binary_little_endian", true), "f.ply");
  const MeshSoup d = read_mesh_soup(grid_ply(n, "binary_little_endian", false), "d.ply");
  const MeshSoup t = read_mesh_soup(grid_ply(n, "ascii", true), "t.ply");
  EXPECT_TRUE(f.points.floats());
  EXPECT_FALSE(d.points.floats());
  EXPECT_FALSE(t.points.floats()) << "a text value may hold more digits than a float";
  ASSERT_EQ(f.points.size(), size_t(n) * n);
  size_t differ = 0;
  for (size_t i = 0; i < f.points.size(); ++i) {
    const OpenMesh::Vec3d p = d.points[i], q = f.points[i];
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(q[k], double(float(p[k])));
      differ += q[k] != p[k];
    }
  }
  EXPECT_GT(differ, 0u) << "the double grid holds values a float cannot";
}

// Eight vertices on the plane z = 0 in a zigzag; one strip of two triangles, a restart,
// then a strip whose repeated index makes two degenerate joint triangles.
std::string strip_ply(const std::string& format) {
  const bool ascii = format == "ascii", be = format == "binary_big_endian";
  const std::vector<int> strip = {0, 1, 2, 3, -1, 4, 5, 6, 6, 7};
  std::string s = "ply\nformat " + format + " 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
                  "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n";
  for (int i = 0; i < 8; ++i) {
    const float x = float(i / 2 + (i >= 4 ? 5 : 0)), y = float(i % 2);
    if (ascii) s += std::to_string(x) + " " + std::to_string(y) + " 0\n";
    else for (float c : {x, y, 0.f}) put(s, c, be);
  }
  if (ascii) {
    s += std::to_string(strip.size());
    for (int i : strip) s += " " + std::to_string(i);
    s += "\n";
  } else {
    put(s, int32_t(strip.size()), be);
    for (int i : strip) put(s, int32_t(i), be);
  }
  return s;
}

// A big OBJ comes through in slices of whole lines (never whole) and reads into the same
// soup as from memory; an error in a later slice names its line in the file.
TEST(MeshReaderObj, ReadInSlicesOfLines) {
  std::string text;
  const int n = 320;  // 102k vertices, 203k faces: about 5.5 MB
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) text += "v " + std::to_string(i * 0.01) + " " + std::to_string(j * 0.01) + " 0.5\n";
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i + 1;
      text += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " \\\n  " + std::to_string(a + n + 1) + " " +
              std::to_string(a + n) + "\n";
    }
  ASSERT_GT(text.size(), size_t(5) << 20);
  CountingSource src(text);
  const MeshSoup a = read_mesh_soup(src, "grid.obj");
  EXPECT_LE(src.largest, size_t(4) << 20);
  EXPECT_EQ(src.total, text.size()) << "every byte read once";
  const MeshSoup b = read_mesh_soup(std::string_view(text), "grid.obj");
  ASSERT_EQ(a.points.size(), size_t(n) * n);
  for (size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]) << "point " << i;
  EXPECT_TRUE(a.corners == b.corners);
  EXPECT_EQ(a.corners.size(), size_t(6) * (n - 1) * (n - 1));

  const size_t lines = size_t(std::count(text.begin(), text.end(), '\n'));
  const std::string bad = text + "v 1 2 x\n";
  CountingSource bad_src(bad);
  try {
    read_mesh_soup(bad_src, "bad.obj");
    ADD_FAILURE() << "a bad coordinate was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.obj: line " + std::to_string(lines + 1) + ": vertex coordinate"),
              std::string::npos)
        << e.what();
  }
}

TEST(MeshReaderPly, TristripsWithRestartAndDegenerateJoint) {
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    MeshReadReport r;
    const TriMesh m = load(strip_ply(format), "strips.ply", r);
    // (0,1,2) (2,1,3) | (4,5,6) then (6,5,6) and (6,6,7) skipped
    EXPECT_EQ(r.faces, 3u) << format;
    EXPECT_EQ(r.vertices, 7u) << format;  // vertex 7 only in skipped joints
    EXPECT_EQ(r.isolated_vertices, 1u) << format;
    EXPECT_EQ(r.degenerate_faces, 0u) << "strip joints are not defects";
    EXPECT_EQ(r.nonmanifold_faces, 0u) << format;
    for (auto f : m.faces()) EXPECT_NEAR(m.normal(f)[2], -1.0, 1e-12) << format << ": strip winding kept";
  }
}

TEST(MeshReaderOff, PlainAndColoured) {
  MeshReadReport r;
  load("OFF\n# a square\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n", "sq.off", r);
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.faces, 2u);
  EXPECT_FALSE(r.has_colors);

  MeshReadReport c;
  const TriMesh m = load("COFF 4 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n"
                         "0 1 0 255 255 255 255\n4 0 1 2 3\n", "sq.off", c);
  EXPECT_EQ(c.faces, 2u);
  ASSERT_TRUE(c.has_colors);
  EXPECT_EQ(m.color(m.vertex_handle(1)), TriMesh::Color(0, 255, 0));
}

TEST(MeshReaderStl, AsciiWeldsSharedCorners) {
  const std::string stl =
      "solid square\n"
      "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 1 1 0\n"
      "    endloop\n  endfacet\n"
      "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 1 0\n      vertex 0 1 0\n"
      "    endloop\n  endfacet\nendsolid square\n";
  MeshReadReport r;
  load(stl, "sq.stl", r);
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.faces, 2u);
}

std::string binary_stl(uint32_t claimed, const std::vector<std::vector<float>>& tris) {
  std::string s = "solid but binary, as some exporters write";
  s.resize(80, ' ');
  put(s, claimed);
  for (const auto& t : tris) {
    for (float n : {0.f, 0.f, 1.f}) put(s, n);
    for (float c : t) put(s, c);
    put<uint16_t>(s, 0);
  }
  return s;
}

TEST(MeshReaderStl, BinaryWeldsSharedCorners) {
  MeshReadReport r;
  load(binary_stl(2, {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, -0.f, 1, 0}}), "sq.stl", r);
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.faces, 2u);
}

// ---- malformed input -------------------------------------------------------------------

TEST(MeshReaderMalformed, EmptyAndUnknown) {
  expect_refused("", "empty.obj", "empty");
  expect_refused("", "empty.ply", "empty");
  expect_refused("v 0 0 0\n", "mesh.xyz", "unknown mesh format");
  expect_refused("v 0 0 0\n", "noextension", "unknown mesh format");
  expect_refused("garbage\x01\x02", "junk.obj", "no vertices");
  expect_refused("garbage", "junk.ply", "ply");
  expect_refused("garbage", "junk.off", "not an OFF file");
  expect_refused("garbage", "junk.stl", "not an STL file");
}

TEST(MeshReaderMalformed, TruncatedBinary) {
  const std::string ply = binary_ply(false);
  expect_refused(ply.substr(0, ply.size() - 5), "cut.ply", "truncated");
  const std::string strips = strip_ply("binary_little_endian");
  expect_refused(strips.substr(0, strips.size() - 8), "cut.ply", "truncated");
  const std::string stl = binary_stl(2, {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}});
  std::string cut = stl.substr(0, stl.size() - 10);
  cut[0] = 'x';  // no "solid", so it cannot pass for ASCII
  expect_refused(cut, "cut.stl", "truncated");
  expect_refused("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", "cut.stl", "truncated");
}

TEST(MeshReaderMalformed, IndicesOutOfRange) {
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "bad.obj", "out of range");
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "bad.obj", "before the first vertex");
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "bad.obj", "index 0");
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "bad.obj", "line 4");
  expect_refused("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "bad.off", "out of range");
  expect_refused("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
                 "bad.ply", "face 0 (line 13): vertex index 7 is out of range");
  expect_refused("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                 "3 0 1 1e30\n", "float.ply", "vertex index 1e+30 is out of range");
  std::string strips = strip_ply("ascii");
  strips.replace(strips.rfind(" 7\n"), 3, " 9\n");
  expect_refused(strips, "bad.ply", "out of range");
}

TEST(MeshReaderMalformed, NonFiniteCoordinates) {
  expect_refused("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "nan.obj", "line 2");
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n", "inf.obj", "not finite");
  expect_refused("OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n", "nan.off", "not finite");
  std::string ply = binary_ply(false);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const size_t body = ply.find("end_header\n") + 11;
  std::memcpy(&ply[body + 25 + 8], &nan, 8);  // vertex 1's y
  expect_refused(ply, "nan.ply", "vertex 1");
  const float inf = std::numeric_limits<float>::infinity();
  expect_refused(binary_stl(1, {{0, 0, 0, inf, 0, 0, 1, 1, 0}}), "inf.stl", "not finite");
  expect_refused("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 nan\nvertex 1 1 0\nendloop\n",
                 "nan.stl", "line 5");
}

TEST(MeshReaderMalformed, AbsurdCountsRefusedWithoutAllocating) {
  expect_refused("ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                 "property float y\nproperty float z\nend_header\n" + std::string(36, '\0'),
                 "huge.ply", "4000000000");
  expect_refused("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 4000000000\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
                 "huge.ply", "4000000000");
  expect_refused("OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "huge.off", "counts");
  expect_refused("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n", "huge.off", "vertex count");
  std::string stl = binary_stl(0xFFFFFFFFu, {{0, 0, 0, 1, 0, 0, 1, 1, 0}});
  stl[0] = 'x';
  expect_refused(stl, "huge.stl", "4294967295");
  // A list length far beyond the data (OpenMesh's reader would push 2e9 indices).
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n";
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(ply, c);
  put(ply, int32_t(2000000000));
  for (int32_t i : {0, 1, 2}) put(ply, i);
  expect_refused(ply, "list.ply", "truncated");
}

TEST(MeshReaderMalformed, BrokenPlyHeaders) {
  // OpenMesh's reader loops forever on the first of these.
  expect_refused("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n", "nohead.ply", "end_header");
  expect_refused("ply\nformat ascii 9\nend_header\n", "noel.ply", "no vertex element");
  expect_refused("ply\nformat utf8 1.0\nend_header\n", "fmt.ply", "unknown format");
  expect_refused("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n0\n", "type.ply", "quad");
  expect_refused("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n", "xyz.ply", "x, y or z");
}

TEST(MeshReaderMalformed, VerticesButNoFaces) {
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "cloud.obj", "no faces");
  expect_refused("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 "end_header\n0 0 0\n1 0 0\n0 1 0\n", "cloud.ply", "no faces");
  expect_refused("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "cloud.off", "no faces");
  expect_refused("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n", "flat.obj", "no usable faces (2 degenerate");
}

// ---- repairs ---------------------------------------------------------------------------

TEST(MeshReaderRepair, NonManifoldEdgeKeepsAllFaces) {
  // Three triangles on the edge 0-1 (a "book" with three pages).
  MeshReadReport r;
  const TriMesh m = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n", "book.obj", r);
  EXPECT_EQ(r.faces, 3u);
  EXPECT_EQ(m.n_faces(), 3u);
  EXPECT_GE(r.nonmanifold_faces, 1u);
  EXPECT_EQ(r.nonmanifold_faces, 1u);
  EXPECT_EQ(r.vertices, 7u) << "the third page's own corner is not copied";
  EXPECT_EQ(r.isolated_vertices, 0u);
  EXPECT_EQ(r.notes.size(), 1u);
}

TEST(MeshReaderRepair, DegenerateDuplicateAndIsolatedCounted) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 9 9 9\n"
      "f 1 2 3\nf 1 3 4\n"
      "f 3 1 2\n"    // same vertex set as the first: duplicate
      "f 1 2 2\n"    // repeated index: degenerate
      "f 1 2 5\n"    // collinear: zero area
      "f 1 2\n";     // too few corners: degenerate
  MeshReadReport r;
  load(obj, "messy.obj", r);
  EXPECT_EQ(r.faces, 2u);
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_EQ(r.degenerate_faces, 3u);
  EXPECT_EQ(r.isolated_vertices, 2u);  // 5 (only in the zero-area face) and 6
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.notes.size(), 3u);
  for (const auto& n : r.notes) std::printf("[ MeshReader ]   note: %s\n", n.c_str());
}

TEST(MeshReaderRepair, NullReportAllowed) {
  const TriMesh m = read_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "t.obj", nullptr);
  EXPECT_EQ(m.n_faces(), 1u);
}

// Random damage to valid files of every format: each result is a mesh or an InputError,
// never another exception, a crash or a hang (ASan/UBSan builds check memory too).
TEST(MeshReaderFuzz, DamagedFilesGiveMeshOrInputError) {
  const std::vector<std::pair<std::string, std::string>> seeds = {
      {"f.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 1 1 1\nf 1/1/1 2/2/2 3/3/3 4\nf -1 -2 -3\n"},
      {"f.ply", binary_ply(false)},
      {"f.ply", binary_ply(true)},
      {"f.ply", strip_ply("ascii")},
      {"f.ply", strip_ply("binary_little_endian")},
      {"f.off", "COFF\n4 2 0\n0 0 0 255 0 0 1\n1 0 0 0 255 0 1\n1 1 0 0 0 255 1\n0 1 0 9 9 9 1\n3 0 1 2\n4 0 1 2 3\n"},
      {"f.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n"},
      {"f.stl", binary_stl(2, {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}})},
  };
  std::mt19937 rng(12345);
  size_t meshes = 0, refused = 0;
  for (const auto& [name, seed] : seeds)
    for (int trial = 0; trial < 1500; ++trial) {
      std::string b = seed;
      for (int k = 1 + int(rng() % 3); k > 0 && !b.empty(); --k) {
        const size_t at = rng() % b.size();
        switch (rng() % 4) {
          case 0: b[at] = char(rng()); break;
          case 1: b.resize(at); break;
          case 2: b.insert(at, std::to_string(int(rng() % 100000) - 50000)); break;
          case 3: b.insert(at, b.substr(at, rng() % 16)); break;
        }
      }
      try {
        MeshReadReport r;
        const TriMesh m = read_mesh(b, name, &r);
        ASSERT_GT(r.faces, 0u);
        ASSERT_EQ(r.faces, m.n_faces());
        ASSERT_EQ(r.vertices, m.n_vertices());
        ++meshes;
      } catch (const InputError& e) {
        ASSERT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        ++refused;
      }
    }
  std::printf("[ MeshReader ] damaged files: %zu read, %zu refused\n", meshes, refused);
}

}  // namespace
}  // namespace dp
