// kth_neighbour_distances against brute force (exact equality: both take the square root
// of the same double sum), on a lattice whose distances are known, and the edge cases.
#include "neighbour_distances.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace dp {
namespace {

std::vector<float> brute_force(const std::vector<float>& p, int k) {
  const size_t n = p.size() / 3;
  std::vector<float> out(n);
  for (size_t i = 0; i < n; ++i) {
    std::vector<double> d2;
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = double(p[3 * j]) - p[3 * i], dy = double(p[3 * j + 1]) - p[3 * i + 1],
                   dz = double(p[3 * j + 2]) - p[3 * i + 2];
      d2.push_back(dx * dx + dy * dy + dz * dz);
    }
    std::sort(d2.begin(), d2.end());
    out[i] = float(std::sqrt(d2[std::min<size_t>(k, n - 1) - 1]));
  }
  return out;
}

TEST(KthNeighbourDistances, EqualsBruteForceOnASphere) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<float> p;
  for (int i = 0; i < 700; ++i) {  // points on a surface, as DPs are
    const double z = 2 * u(rng) - 1, t = 2 * M_PI * u(rng), r = std::sqrt(1 - z * z);
    p.insert(p.end(), {float(r * std::cos(t)), float(r * std::sin(t)), float(z)});
  }
  for (int k : {1, 6, 8, 24}) EXPECT_EQ(kth_neighbour_distances(p, k), brute_force(p, k)) << "k = " << k;
}

TEST(KthNeighbourDistances, UnitLattice) {
  // A 5 × 5 grid of spacing 1: an interior point has 4 neighbours at 1, then 4 at √2.
  std::vector<float> p;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) p.insert(p.end(), {float(i), float(j), 0.f});
  const std::vector<float> d4 = kth_neighbour_distances(p, 4), d8 = kth_neighbour_distances(p, 8);
  const size_t centre = 12;
  EXPECT_EQ(d4[centre], 1.f);
  EXPECT_EQ(d8[centre], float(std::sqrt(2.0)));
  EXPECT_EQ(kth_neighbour_distances(p, 3)[0], float(std::sqrt(2.0)));  // a corner: 1, 1, √2, then 2, 2
  EXPECT_EQ(d4[0], 2.f);
}

TEST(KthNeighbourDistances, TwinsCountAtZeroAndKIsClamped) {
  const std::vector<float> twins = {0, 0, 0, 0, 0, 0, 3, 4, 0};
  EXPECT_EQ(kth_neighbour_distances(twins, 1), (std::vector<float>{0.f, 0.f, 5.f}));
  EXPECT_EQ(kth_neighbour_distances(twins, 99), (std::vector<float>{5.f, 5.f, 5.f}));
  EXPECT_EQ(kth_neighbour_distances({1, 2, 3}, 8), (std::vector<float>{0.f}));
  EXPECT_TRUE(kth_neighbour_distances({}, 8).empty());
}

}  // namespace
}  // namespace dp
