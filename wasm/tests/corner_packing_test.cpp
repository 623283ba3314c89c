// A soup's corners packed for the stitch (corner_packing.h, mesh_soup.h): what they unpack to
// is what they were, and the dense samples read from the packed form are the same.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "coverage.h"
#include "mesh_soup.h"

namespace dp {
namespace {

// A grid of w × h points in two triangles a cell, in the order a scan or generator writes them.
MeshSoup grid_soup(int w, int h) {
  MeshSoup soup;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) soup.points.push_back(OpenMesh::Vec3d(i, j, 0.1 * std::sin(i + j)));
  for (int j = 0; j + 1 < h; ++j)
    for (int i = 0; i + 1 < w; ++i) {
      const uint32_t a = uint32_t(j * w + i), b = a + 1, c = a + uint32_t(w), d = c + 1;
      soup.corners.insert(soup.corners.end(), {a, b, d, a, d, c});
    }
  return soup;
}

TEST(CornerPacking, RoundTripsAnyCornersExactly) {
  std::mt19937 rng(7);
  std::vector<uint32_t> corners = {0, UINT32_MAX, 1, UINT32_MAX, 0, 0x80000000u, 5, 5, 5};
  for (int k = 0; k < 3000; ++k) corners.push_back(uint32_t(rng()));
  std::vector<uint32_t> back;
  for_each_packed_triangle(pack_corners(corners), [&](const uint32_t* c) { back.insert(back.end(), c, c + 3); });
  EXPECT_EQ(back, corners);
}

TEST(CornerPacking, PackedCornersGiveTheSameTrianglesAndSamples) {
  MeshSoup soup = grid_soup(120, 80);
  const std::vector<uint32_t> corners = soup.corners;
  const std::vector<OrientedPoint> before = dense_soup_samples(soup, false, {});
  pack_soup_corners(soup);
  EXPECT_TRUE(soup.corners.empty());
  EXPECT_LT(soup.packed_corners.size(), corners.size() * sizeof(uint32_t) / 2) << "a grid packs to under half";
  std::vector<uint32_t> back;
  for_each_triangle(soup, [&](const uint32_t* c) { back.insert(back.end(), c, c + 3); });
  EXPECT_EQ(back, corners);
  const std::vector<OrientedPoint> packed = dense_soup_samples(soup, false, {});
  ASSERT_EQ(packed.size(), before.size());
  for (size_t i = 0; i < packed.size(); ++i) {
    EXPECT_EQ(packed[i].x, before[i].x);
    EXPECT_EQ(packed[i].n, before[i].n);
  }
}

TEST(CornerPacking, CornersThatDoNotPackAreKept) {
  // Random corners take about 5 bytes each: more than three quarters of 4, so nothing is lent.
  MeshSoup soup;
  std::mt19937 rng(3);
  for (int k = 0; k < 3000; ++k) soup.corners.push_back(uint32_t(rng()));
  const std::vector<uint32_t> corners = soup.corners;
  pack_soup_corners(soup);
  EXPECT_EQ(soup.corners, corners);
  EXPECT_TRUE(soup.packed_corners.empty());
}

}  // namespace
}  // namespace dp
