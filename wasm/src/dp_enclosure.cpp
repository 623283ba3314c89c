#include "dp_enclosure.h"

#include <Eigen/Core>
#include <array>

#include "dp_overlap.h"
#include "prefetch.h"

namespace dp {

namespace {

using Vec2 = Eigen::Vector2d;

// n_p·n_q at or below this (about 84°): projecting along n_p onto τ_q grazes the plane.
constexpr double kMinCosine = 0.1;
// Leftovers shorter than this fraction of a segment are round-off where two rectangles'
// edges meet exactly, not holes.
constexpr double kMinPiece = 1e-9;

// Fig. 5 in units of the half-extents (a, b): A..H counter-clockwise from (−1, −1).
enum { A, B, C, D, E, F, G, H };
constexpr int kPoints[8][2] = {{-1, -1}, {0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}};
constexpr int kSegments[8][2] = {{A, E}, {C, G}, {B, F}, {H, D}, {B, H}, {H, F}, {F, D}, {D, B}};

struct Piece {
  int segment;
  double t0, t1;
};

}  // namespace

bool enclosed(const std::vector<TangentRect>& rects, uint32_t p_index,
              const std::vector<uint32_t>& neighbours) {
  if (neighbours.empty()) return false;
  // Both cache lines of every neighbour fetched at once (they are scattered in memory on
  // large meshes).
  for (uint32_t q : neighbours) {
    prefetch(&rects[q]);
    prefetch(&rects[q].frame.u);
  }
  const TangentRect& p = rects[p_index];
  const PrincipalFrame& fp = p.frame;
  std::array<Vec2, 8> points;
  for (int k = 0; k < 8; ++k) points[k] = Vec2(kPoints[k][0] * p.a, kPoints[k][1] * p.b);

  // Reused: the simplification calls this once a pop, and allocating would dominate.
  thread_local std::vector<Piece> left, next;
  left.clear();
  for (int s = 0; s < 8; ++s) left.push_back({s, 0.0, 1.0});
  unsigned alive = 0xff;  // bit s: segment s has pieces left

  for (uint32_t q_index : neighbours) {
    const TangentRect& q = rects[q_index];
    const PrincipalFrame& fq = q.frame;
    const double c = fp.n.dot(fq.n);
    if (c <= kMinCosine) continue;
    // y ↦ y − ((y − x_q)·n_q / c)·n_p takes τ_p onto τ_q along n_p; from p's (s1, s2) to q's
    // (u, v) coordinates it is the affine map s ↦ M·s + o.
    const auto to_q = [&](const Vec3& y) {
      const Vec3 along = y - (y.dot(fq.n) / c) * fp.n;
      return Vec2(along.dot(fq.u), along.dot(fq.v));
    };
    const Vec2 o = to_q(p.x - q.x), mu = to_q(fp.u), mv = to_q(fp.v);
    std::array<Vec2, 8> image;
    for (int k = 0; k < 8; ++k) image[k] = o + points[k].x() * mu + points[k].y() * mv;
    const Vec2 half_q(q.a, q.b);

    std::array<bool, 8> hit{};
    std::array<double, 8> c0{}, c1{};
    for (int s = 0; s < 8; ++s)
      if (alive >> s & 1)
        hit[s] = clip_to_rectangle(image[kSegments[s][0]], image[kSegments[s][1]], half_q, c0[s], c1[s]);
    next.clear();
    alive = 0;
    for (const Piece& piece : left) {
      const int s = piece.segment;
      if (!hit[s] || c1[s] <= piece.t0 || c0[s] >= piece.t1) {
        next.push_back(piece);
      } else {
        if (c0[s] - piece.t0 > kMinPiece) next.push_back({s, piece.t0, c0[s]});
        if (piece.t1 - c1[s] > kMinPiece) next.push_back({s, c1[s], piece.t1});
      }
    }
    for (const Piece& piece : next) alive |= 1u << piece.segment;
    left.swap(next);
    if (left.empty()) return true;
  }
  return false;
}

}  // namespace dp
