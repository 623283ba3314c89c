#include "coverage.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "dp_centre_tree.h"

namespace dp {

namespace {

// A radius search that stops at the first DP covering the sample.
class FirstCover {
 public:
  FirstCover(const std::vector<DifferentialPoint>& dps, const OrientedPoint& y, double depth,
             double radius_sq)
      : dps_(dps), y_(y), depth_(depth), radius_sq_(radius_sq) {}
  bool found() const { return found_; }
  // The nanoflann result-set interface.
  double worstDist() const { return radius_sq_; }
  bool full() const { return true; }
  bool addPoint(double, size_t i) {
    found_ = covers(dps_[i], y_, depth_);
    return !found_;
  }

 private:
  const std::vector<DifferentialPoint>& dps_;
  const OrientedPoint& y_;
  double depth_, radius_sq_;
  bool found_ = false;
};

std::array<Vec3, 3> face_corners(const TriMesh& mesh, TriMesh::FaceHandle fh) {
  std::array<Vec3, 3> c;
  int k = 0;
  for (auto vh : mesh.fv_range(fh)) {
    const auto& p = mesh.point(vh);
    c[k++] = Vec3(p[0], p[1], p[2]);
  }
  return c;
}

// The dense samples' barycentric weights in a triangle: the centroid, then halfway from it
// to the midpoint of each edge (e, e + 1), 5/12 on that edge's two ends.
const std::array<Vec3, 4>& dense_weights() {
  static const std::array<Vec3, 4> w = [] {
    std::array<Vec3, 4> out;
    out[0] = Vec3::Constant(1.0 / 3.0);
    for (int e = 0; e < 3; ++e) {
      out[e + 1] = Vec3::Constant(1.0 / 6.0);
      out[e + 1][e] = out[e + 1][(e + 1) % 3] = 5.0 / 12.0;
    }
    return out;
  }();
  return w;
}

}  // namespace

bool covers(const DifferentialPoint& p, const OrientedPoint& y, double depth) {
  const PrincipalFrame& f = p.frame;
  const Vec3 d = y.x - p.x;
  return y.n.dot(f.n) > 0.0 && std::abs(d.dot(f.u)) <= p.a && std::abs(d.dot(f.v)) <= p.b &&
         std::abs(d.dot(f.n)) <= depth * std::max(p.a, p.b);
}

double cover_radius_sq(const std::vector<DifferentialPoint>& dps, double depth) {
  // A covered sample is within sqrt(a² + b² + (depth·max(a, b))²) of the centre.
  double radius_sq = 0.0;
  for (const DifferentialPoint& p : dps) {
    const double h = depth * std::max(p.a, p.b);
    radius_sq = std::max(radius_sq, p.a * p.a + p.b * p.b + h * h);
  }
  // nanoflann keeps distances strictly below worstDist: nudge the boundary out.
  return std::nextafter(radius_sq, INFINITY);
}

struct CoverTest::Index {
  DpCentreCloud cloud;
  DpCentreTree tree;
  explicit Index(const std::vector<DifferentialPoint>& dps)
      : cloud{dps}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
};

CoverTest::CoverTest(const std::vector<DifferentialPoint>& dps, double depth)
    : dps_(dps), depth_(depth), radius_sq_(dps.empty() ? 0.0 : cover_radius_sq(dps, depth)),
      index_(dps.empty() ? nullptr : std::make_unique<Index>(dps)) {}

CoverTest::~CoverTest() = default;

bool CoverTest::covered(const OrientedPoint& y) const {
  if (!index_) return false;
  FirstCover search(dps_, y, depth_, radius_sq_);
  index_->tree.findNeighbors(search, y.x.data(), {});
  return search.found();
}

std::vector<size_t> uncovered_samples(const std::vector<DifferentialPoint>& dps,
                                      const std::vector<OrientedPoint>& samples, double depth) {
  std::vector<size_t> out;
  const CoverTest test(dps, depth);
  for (size_t k = 0; k < samples.size(); ++k)
    if (!test.covered(samples[k])) out.push_back(k);
  return out;
}

std::vector<OrientedPoint> dense_patch_samples(const std::vector<NurbsSurface>& patches,
                                               int per_side, const SampleFilter& keep) {
  std::vector<OrientedPoint> out;
  if (!keep) out.reserve(patches.size() * size_t(per_side) * size_t(per_side));
  for (const NurbsSurface& s : patches) {
    const double du = (s.u1 - s.u0) / per_side, dv = (s.v1 - s.v0) / per_side;
    for (int j = 0; j < per_side; ++j) {
      const double v = s.v0 + (j + 0.5) / per_side * (s.v1 - s.v0);
      for (int i = 0; i < per_side; ++i) {
        const double u = s.u0 + (i + 0.5) / per_side * (s.u1 - s.u0);
        const SurfaceDerivatives d = nurbs_derivatives(s, u, v);
        const Vec3 n = d.Su.cross(d.Sv);
        // Parallel or vanishing derivatives: no tangent plane to orient by.
        if (!(n.norm() > 1e-12 * d.Su.norm() * d.Sv.norm())) continue;
        const double r = 0.5 * (d.Su.norm() * du + d.Sv.norm() * dv);
        const OrientedPoint y{d.S, n.normalized(), r};
        if (!keep || keep(y)) out.push_back(y);
      }
    }
  }
  return out;
}

std::vector<OrientedPoint> mesh_pieces(const TriMesh& mesh, int k) {
  std::vector<OrientedPoint> out;
  out.reserve(size_t(k) * k * mesh.n_faces());
  for (auto fh : mesh.faces()) {
    const std::array<Vec3, 3> c = face_corners(mesh, fh);
    const Vec3 n = (c[1] - c[0]).cross(c[2] - c[0]);
    if (!(n.norm() > 0.0)) continue;
    const Vec3 unit = n.normalized();
    auto at = [&](int i, int j) { return c[0] + (double(i) / k) * (c[1] - c[0]) + (double(j) / k) * (c[2] - c[0]); };
    auto piece = [&](const Vec3& p, const Vec3& q, const Vec3& r) {
      const Vec3 centroid = (p + q + r) / 3.0;
      const double radius = std::max({(p - centroid).norm(), (q - centroid).norm(), (r - centroid).norm()});
      out.push_back({centroid, unit, radius});
    };
    for (int j = 0; j < k; ++j)
      for (int i = 0; i + j < k; ++i) {
        piece(at(i, j), at(i + 1, j), at(i, j + 1));
        if (i + j + 2 <= k) piece(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
      }
  }
  return out;
}

std::vector<OrientedPoint> dense_mesh_samples(const TriMesh& mesh, SampleSide side, const SampleFilter& keep) {
  std::vector<OrientedPoint> out;
  if (!keep) out.reserve(4 * mesh.n_faces());
  for (auto fh : mesh.faces()) {
    const std::array<Vec3, 3> c = face_corners(mesh, fh);
    const Vec3 n = (c[1] - c[0]).cross(c[2] - c[0]);
    if (!(n.norm() > 0.0)) continue;
    const Vec3 unit = n.normalized();
    std::array<Vec3, 3> vertex_n;
    int k = 0;
    for (auto vh : mesh.fv_range(fh)) {
      const auto& vn = mesh.normal(vh);
      vertex_n[k++] = Vec3(vn[0], vn[1], vn[2]);
    }
    const int opposed = (unit.dot(vertex_n[0]) < 0.0) + (unit.dot(vertex_n[1]) < 0.0) + (unit.dot(vertex_n[2]) < 0.0);
    const bool folded = side == SampleSide::kUnfolded && opposed >= 2;
    for (const Vec3& w : dense_weights()) {
      const Vec3 x = w[0] * c[0] + w[1] * c[1] + w[2] * c[2];
      const Vec3 shading = w[0] * vertex_n[0] + w[1] * vertex_n[1] + w[2] * vertex_n[2];
      const OrientedPoint y{x, folded && shading.norm() > 0.0 ? Vec3(shading.normalized()) : unit};
      if (!keep || keep(y)) out.push_back(y);
    }
  }
  return out;
}

std::vector<OrientedPoint> dense_soup_samples(const MeshSoup& soup, bool flip, const SampleFilter& keep) {
  std::vector<OrientedPoint> out;
  for_each_triangle(soup, [&](const uint32_t* corner) {
    std::array<Vec3, 3> c;
    for (int k = 0; k < 3; ++k) {
      const OpenMesh::Vec3d p = soup.points[corner[k]];
      c[k] = Vec3(p[0], p[1], p[2]);
    }
    const Vec3 n = (c[1] - c[0]).cross(c[2] - c[0]);
    if (!(n.norm() > 0.0)) return;
    const Vec3 unit = flip ? Vec3(-n.normalized()) : Vec3(n.normalized());
    for (const Vec3& w : dense_weights()) {
      const OrientedPoint y{w[0] * c[0] + w[1] * c[1] + w[2] * c[2], unit};
      if (!keep || keep(y)) out.push_back(y);
    }
  });
  return out;
}

}  // namespace dp
