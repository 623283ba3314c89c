// The reference geometry: a bilinear patch tessellated at exactly known points with its
// exact normal; meshes given back repaired and outward; arrays welded like an STL.
#include "reference_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "build_pipeline.h"
#include "input_error.h"
#include "test_files.h"

namespace dp {
namespace {

// S(u, v) = (u, v, u·v): a saddle through the corners (0,0,0) (1,0,0) (0,1,0) (1,1,1).
// A .bpt row's points run along u (bpt_reader.cpp): rows v = 0, then v = 1.
const std::string kSaddleBpt = "1\n1 1\n0 0 0\n1 0 0\n0 1 0\n1 1 1\n";

TEST(ReferenceGeometry, PatchTessellationIsExact) {
  const ReferenceGeometry g = read_reference_geometry(kSaddleBpt, "saddle.bpt");
  const int n = kReferenceGrid;
  ASSERT_EQ(g.positions.size(), size_t(3 * n * n));
  ASSERT_EQ(g.indices.size(), size_t(6 * (n - 1) * (n - 1)));
  EXPECT_TRUE(g.double_sided);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = double(i) / (n - 1), v = double(j) / (n - 1);
      const size_t k = size_t(j) * n + i;
      EXPECT_NEAR(g.positions[3 * k], u, 1e-6);
      EXPECT_NEAR(g.positions[3 * k + 1], v, 1e-6);
      EXPECT_NEAR(g.positions[3 * k + 2], u * v, 1e-6);
      // n = Su × Sv / |…| = (−v, −u, 1) / √(1 + u² + v²)
      const double len = std::sqrt(1 + u * u + v * v);
      EXPECT_NEAR(g.normals[3 * k], -v / len, 1e-6);
      EXPECT_NEAR(g.normals[3 * k + 1], -u / len, 1e-6);
      EXPECT_NEAR(g.normals[3 * k + 2], 1 / len, 1e-6);
    }
  // every triangle winds counter-clockwise seen from the normal's side
  for (size_t t = 0; t < g.indices.size(); t += 3) {
    const float* a = &g.positions[3 * g.indices[t]];
    const float* b = &g.positions[3 * g.indices[t + 1]];
    const float* c = &g.positions[3 * g.indices[t + 2]];
    const double cz = double(b[0] - a[0]) * (c[1] - a[1]) - double(b[1] - a[1]) * (c[0] - a[0]);
    ASSERT_GT(cz, 0.0) << "triangle " << t / 3;
  }
}

// A tetrahedron written inside out, with a duplicate face and an unused vertex.
const std::string kInsideOutTetra =
    "OFF\n5 5 0\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n9 9 9\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 1 2 3\n";

double signed_volume(const ReferenceGeometry& g) {
  double v = 0;
  for (size_t t = 0; t < g.indices.size(); t += 3) {
    const float* a = &g.positions[3 * g.indices[t]];
    const float* b = &g.positions[3 * g.indices[t + 1]];
    const float* c = &g.positions[3 * g.indices[t + 2]];
    v += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) - double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
          double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) / 6;
  }
  return v;
}

TEST(ReferenceGeometry, MeshIsRepairedAndOutward) {
  const ReferenceGeometry g = read_reference_geometry(kInsideOutTetra, "tetra.off");
  EXPECT_FALSE(g.double_sided);
  EXPECT_EQ(g.positions.size(), 12u);  // the unused vertex removed
  EXPECT_EQ(g.indices.size(), 12u);    // the duplicate face dropped
  EXPECT_NEAR(signed_volume(g), 8.0 / 3.0, 1e-6);  // a regular tetrahedron of edge 2√2, outward
  for (size_t v = 0; v < 4; ++v) {     // vertex normals point away from the centre
    const float* p = &g.positions[3 * v];
    const float* n = &g.normals[3 * v];
    EXPECT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-6);
    EXPECT_GT(p[0] * n[0] + p[1] * n[1] + p[2] * n[2], 0.f);
  }
}

TEST(ReferenceGeometry, BuildReturnsTheSameGeometry) {
  BuildOptions o;
  o.reference = true;
  for (const auto& [bytes, name] : {std::pair{kSaddleBpt, "saddle.bpt"}, std::pair{kInsideOutTetra, "tetra.off"}}) {
    const BuildResult r = build_differential_points(bytes, name, o);
    const ReferenceGeometry g = read_reference_geometry(bytes, name);
    EXPECT_EQ(r.reference.positions, g.positions) << name;
    EXPECT_EQ(r.reference.normals, g.normals) << name;
    EXPECT_EQ(r.reference.indices, g.indices) << name;
  }
  EXPECT_TRUE(build_differential_points(kSaddleBpt, "saddle.bpt", BuildOptions{}).reference.positions.empty());
}

TEST(ReferenceGeometry, ArraysAreWeldedLikeAFile) {
  // the tetrahedron as glTF leaves a mesh split at seams: every corner its own vertex
  const float v[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  const int faces[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  std::vector<float> position;
  std::vector<uint32_t> index;
  for (const auto& f : faces)
    for (int c : f) {
      index.push_back(uint32_t(position.size() / 3));
      position.insert(position.end(), v[c], v[c] + 3);
    }
  BuildOptions o;
  o.reference = true;
  o.simplify = false;
  const BuildResult r = build_differential_points(position, index, "tetra.glb", o);
  EXPECT_EQ(r.mesh_report.vertices, 4u);
  EXPECT_EQ(r.dps.size(), 4u);
  EXPECT_EQ(r.reference.indices.size(), 12u);
  EXPECT_NEAR(signed_volume(r.reference), 8.0 / 3.0, 1e-6);
  index[5] = 12;
  EXPECT_THROW(build_differential_points(position, index, "tetra.glb", o), InputError);
  position.pop_back();
  EXPECT_THROW(build_differential_points(position, index, "tetra.glb", o), InputError);
}

}  // namespace
}  // namespace dp
