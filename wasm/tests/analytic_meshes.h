// Test meshes sampled from surfaces with known curvature, and the error measures the
// curvature tests and tools/curvature_bench share.
//
// Every vertex lies exactly on its surface. Exact curvatures come from an implicit form
// F(x) = 0 with ∇F pointing outward: along a unit tangent t the normal curvature is
//   k(t) = <c'', n> = −tᵀ ∇²F t / |∇F|
// (differentiate ∇F·c' = 0 along a curve c), which is the sign rule of the estimators:
// a sphere with outward normal has k = −1/R.
// "Regular" meshes triangulate a structured grid with one diagonal throughout; "jittered"
// ones move every vertex by up to `jitter` grid cells in parameter space (along the border
// or cube edge only, on one; cube corners stay) and pick each quad's diagonal at random,
// so valences range over about 4..8. The default, kJitter = 0.3, folds no triangle;
// kIrregular = 0.7 lets neighbours swap places, so some triangles fold and many are
// slivers: the irregular meshes on which a curvature fit must stay robust.
#pragma once
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "mesh_curvature.h"
#include "triangle_mesh.h"

namespace dp::analytic {

struct ExactCurvature {
  double kmax = 0.0;              // signed maximum
  double kmin = 0.0;              // signed minimum
  Vec3 dmax = Vec3::UnitX();      // direction of kmax
  Vec3 n = Vec3::UnitZ();         // outward unit normal
};

struct AnalyticMesh {
  std::string shape;
  bool jittered = false;
  TriMesh mesh;
  std::vector<ExactCurvature> exact;  // per vertex
};

// k(t) = −tᵀ H t / |∇F| restricted to the tangent plane, diagonalised.
inline ExactCurvature implicit_curvature(const Vec3& grad, const Eigen::Matrix3d& hess) {
  ExactCurvature e;
  const double g = grad.norm();
  e.n = grad / g;
  const Vec3 helper = std::abs(e.n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 t1 = (helper - helper.dot(e.n) * e.n).normalized();
  const Vec3 t2 = e.n.cross(t1);
  Eigen::Matrix2d s;
  s << t1.dot(hess * t1), t1.dot(hess * t2), t2.dot(hess * t1), t2.dot(hess * t2);
  s *= -1.0 / g;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(s);  // ascending
  e.kmin = es.eigenvalues()(0);
  e.kmax = es.eigenvalues()(1);
  e.dmax = (es.eigenvectors()(0, 1) * t1 + es.eigenvectors()(1, 1) * t2).normalized();
  return e;
}

struct SurfacePoint {
  Vec3 x;
  ExactCurvature exact;
};

// Jitter radii, in grid cells.
inline constexpr double kJitter = 0.3;
inline constexpr double kIrregular = 0.7;

namespace detail {

inline void add_vertex(AnalyticMesh& m, const SurfacePoint& p) {
  m.mesh.add_vertex(TriMesh::Point(p.x.x(), p.x.y(), p.x.z()));
  m.exact.push_back(p.exact);
}

// Triangles of one consistently wound grid, added wound counter-clockwise seen from the
// exact outward normal: the whole grid is reversed if most of its triangles disagree
// (deciding per triangle could split a jittered grid into two windings).
struct GridFaces {
  std::vector<std::array<int, 3>> tris;
  void quad(int a, int b, int c, int d, bool other_diagonal) {  // a-b-c-d in cyclic order
    if (other_diagonal) {
      tris.push_back({a, b, d});
      tris.push_back({b, c, d});
    } else {
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    }
  }
  void add_to(AnalyticMesh& m) const {
    auto point = [&](int i) { return Eigen::Map<const Vec3>(m.mesh.point(TriMesh::VertexHandle(i)).data()); };
    long agree = 0;
    for (const auto& t : tris) {
      const Vec3 fn = (point(t[1]) - point(t[0])).cross(point(t[2]) - point(t[0]));
      agree += fn.dot(m.exact[t[0]].n + m.exact[t[1]].n + m.exact[t[2]].n) >= 0.0 ? 1 : -1;
    }
    for (const auto& t : tris) {
      const int b = agree >= 0 ? t[1] : t[2], c = agree >= 0 ? t[2] : t[1];
      m.mesh.add_face(TriMesh::VertexHandle(t[0]), TriMesh::VertexHandle(b), TriMesh::VertexHandle(c));
    }
  }
};

// Uniform offset in the disc of radius `radius`.
inline Eigen::Vector2d jitter(std::mt19937& rng, double radius) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (;;) {
    const Eigen::Vector2d d(u(rng), u(rng));
    if (d.squaredNorm() <= 1.0) return radius * d;
  }
}

}  // namespace detail

// A (ns × nt)-vertex grid over (s, t) in [0, 1]², periodic in s and/or t; `surf(s, t)`.
template <class Surface>
AnalyticMesh grid_mesh(const std::string& shape, int ns, int nt, bool periodic_s, bool periodic_t,
                       bool jittered, unsigned seed, double jitter, Surface surf) {
  AnalyticMesh m;
  m.shape = shape;
  m.jittered = jittered;
  std::mt19937 rng(seed);
  std::bernoulli_distribution coin(0.5);
  const double ds = periodic_s ? 1.0 / ns : 1.0 / (ns - 1);
  const double dt = periodic_t ? 1.0 / nt : 1.0 / (nt - 1);
  for (int j = 0; j < nt; ++j) {
    for (int i = 0; i < ns; ++i) {
      double s = i * ds, t = j * dt;
      if (jittered) {
        const Eigen::Vector2d d = detail::jitter(rng, jitter);
        const bool s_border = !periodic_s && (i == 0 || i == ns - 1);
        const bool t_border = !periodic_t && (j == 0 || j == nt - 1);
        if (!s_border) s += d.x() * ds;
        if (!t_border) t += d.y() * dt;
      }
      detail::add_vertex(m, surf(s, t));
    }
  }
  const int cs = periodic_s ? ns : ns - 1;
  const int ct = periodic_t ? nt : nt - 1;
  auto id = [&](int i, int j) { return (j % nt) * ns + (i % ns); };
  detail::GridFaces faces;
  for (int j = 0; j < ct; ++j)
    for (int i = 0; i < cs; ++i)
      faces.quad(id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1), jittered && coin(rng));
  faces.add_to(m);
  return m;
}

// A cube's 6 faces, n × n quads each, pushed onto the unit sphere with the equal-angle
// map tan(π/4·c), c in [−1, 1] (6n² + 2 vertices); `surf(unit_sphere_point)`.
template <class Surface>
AnalyticMesh cube_sphere_mesh(const std::string& shape, int n, bool jittered, unsigned seed, double jitter,
                              Surface surf) {
  AnalyticMesh m;
  m.shape = shape;
  m.jittered = jittered;
  std::mt19937 rng(seed);
  std::bernoulli_distribution coin(0.5);
  std::vector<int> index((n + 1) * (n + 1) * (n + 1), -1);
  auto vertex = [&](int i, int j, int k) {
    int& id = index[(k * (n + 1) + j) * (n + 1) + i];
    if (id < 0) {
      // Jitter the lattice coordinates that are free (off the cube's edges: on an edge,
      // along it; corners stay), then map: no triangle folds, as on a flat grid.
      double c[3] = {double(i), double(j), double(k)};
      if (jittered) {
        const Eigen::Vector2d d = detail::jitter(rng, jitter);
        int used = 0;
        for (double& a : c)
          if (a != 0.0 && a != n) a += d(used++);
      }
      for (double& a : c) a = std::tan(M_PI / 4.0 * (2.0 * a / n - 1.0));
      const Vec3 p = Vec3(c[0], c[1], c[2]).normalized();
      id = int(m.exact.size());
      detail::add_vertex(m, surf(p));
    }
    return id;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {0, n}) {
      detail::GridFaces faces;
      for (int q = 0; q < n; ++q) {
        for (int p = 0; p < n; ++p) {
          auto at = [&](int a, int b) {
            int ijk[3];
            ijk[axis] = side;
            ijk[(axis + 1) % 3] = a;
            ijk[(axis + 2) % 3] = b;
            return vertex(ijk[0], ijk[1], ijk[2]);
          };
          const int a = at(p, q), b = at(p + 1, q), c = at(p + 1, q + 1), d = at(p, q + 1);
          faces.quad(a, b, c, d, jittered && coin(rng));
        }
      }
      faces.add_to(m);
    }
  }
  return m;
}

inline int cube_n(int target_vertices) {
  return std::max(2, int(std::lround(std::sqrt((target_vertices - 2) / 6.0))));
}

inline AnalyticMesh sphere(double radius, int target_vertices, bool jittered, unsigned seed = 1,
                           double jitter = kJitter) {
  return cube_sphere_mesh("sphere", cube_n(target_vertices), jittered, seed, jitter, [&](const Vec3& p) {
    const Vec3 x = radius * p;
    return SurfacePoint{x, implicit_curvature(2.0 * x, 2.0 * Eigen::Matrix3d::Identity())};
  });
}

// x²/a² + y²/b² + z²/c² = 1.
inline AnalyticMesh ellipsoid(const Vec3& axes, int target_vertices, bool jittered, unsigned seed = 1,
                              double jitter = kJitter) {
  return cube_sphere_mesh("ellipsoid", cube_n(target_vertices), jittered, seed, jitter, [&](const Vec3& p) {
    const Vec3 x = axes.cwiseProduct(p);
    const Vec3 inv2 = axes.cwiseProduct(axes).cwiseInverse();
    return SurfacePoint{x, implicit_curvature(2.0 * x.cwiseProduct(inv2), 2.0 * inv2.asDiagonal().toDenseMatrix())};
  });
}

// (ρ − R)² + z² = r², ρ = sqrt(x² + y²); cells about square on the outer equator.
inline AnalyticMesh torus(double R, double r, int target_vertices, bool jittered, unsigned seed = 1,
                          double jitter = kJitter) {
  const int nt = std::max(3, int(std::lround(std::sqrt(target_vertices * r / R))));
  const int ns = std::max(3, int(std::lround(double(target_vertices) / nt)));
  return grid_mesh("torus", ns, nt, true, true, jittered, seed, jitter, [&](double s, double t) {
    const double th = 2.0 * M_PI * s, ph = 2.0 * M_PI * t;
    const Vec3 x((R + r * std::cos(ph)) * std::cos(th), (R + r * std::cos(ph)) * std::sin(th), r * std::sin(ph));
    const double rho = std::hypot(x.x(), x.y());
    const Vec3 grad(2.0 * (rho - R) * x.x() / rho, 2.0 * (rho - R) * x.y() / rho, 2.0 * x.z());
    const double r3 = rho * rho * rho;
    Eigen::Matrix3d hess;
    hess << 2.0 - 2.0 * R * x.y() * x.y() / r3, 2.0 * R * x.x() * x.y() / r3, 0.0,
        2.0 * R * x.x() * x.y() / r3, 2.0 - 2.0 * R * x.x() * x.x() / r3, 0.0, 0.0, 0.0, 2.0;
    return SurfacePoint{x, implicit_curvature(grad, hess)};
  });
}

// Open tube x² + y² = R², |z| <= height/2, about square cells.
inline AnalyticMesh cylinder(double R, double height, int target_vertices, bool jittered, unsigned seed = 1,
                             double jitter = kJitter) {
  const int ns = std::max(3, int(std::lround(std::sqrt(target_vertices * 2.0 * M_PI * R / height))));
  const int nt = std::max(2, int(std::lround(double(target_vertices) / ns)));
  return grid_mesh("cylinder", ns, nt, true, false, jittered, seed, jitter, [&](double s, double t) {
    const double th = 2.0 * M_PI * s;
    const Vec3 x(R * std::cos(th), R * std::sin(th), height * (t - 0.5));
    return SurfacePoint{x, implicit_curvature(Vec3(2.0 * x.x(), 2.0 * x.y(), 0.0),
                                              Vec3(2.0, 2.0, 0.0).asDiagonal().toDenseMatrix())};
  });
}

// Height field z = c·(x² − y²)/2 over [−1, 1]², normal towards +z (c = 0: a plane).
inline AnalyticMesh saddle(double c, int target_vertices, bool jittered, unsigned seed = 1,
                           double jitter = kJitter) {
  const int n = std::max(2, int(std::lround(std::sqrt(double(target_vertices)))));
  return grid_mesh(c == 0.0 ? "plane" : "saddle", n, n, false, false, jittered, seed, jitter,
                   [&](double s, double t) {
    const double x = 2.0 * s - 1.0, y = 2.0 * t - 1.0;
    return SurfacePoint{Vec3(x, y, 0.5 * c * (x * x - y * y)),
                        implicit_curvature(Vec3(-c * x, c * y, 1.0), Vec3(-c, c, 0.0).asDiagonal().toDenseMatrix())};
  });
}

// The flat disc x² + y² <= R² on z = 0, normal +z: an n × n grid over the square mapped
// onto the disc by (x, y) → (x·sqrt(1 − y²/2), y·sqrt(1 − x²/2)), smooth inside.
inline AnalyticMesh flat_disk(double R, int target_vertices, bool jittered, unsigned seed = 1) {
  const int n = std::max(2, int(std::lround(std::sqrt(double(target_vertices)))));
  const ExactCurvature flat;
  return grid_mesh("disk", n, n, false, false, jittered, seed, kJitter, [&](double s, double t) {
    const double x = 2.0 * s - 1.0, y = 2.0 * t - 1.0;
    return SurfacePoint{R * Vec3(x * std::sqrt(1.0 - 0.5 * y * y), y * std::sqrt(1.0 - 0.5 * x * x), 0.0), flat};
  });
}

// The flat annulus r <= |(x, y)| <= R on z = 0, normal +z; cells about square at R.
inline AnalyticMesh annulus(double r, double R, int target_vertices, bool jittered, unsigned seed = 1) {
  const int nt = std::max(2, int(std::lround(std::sqrt(target_vertices * (R - r) / (2.0 * M_PI * R)))));
  const int ns = std::max(3, int(std::lround(double(target_vertices) / nt)));
  const ExactCurvature flat;
  return grid_mesh("annulus", ns, nt, true, false, jittered, seed, kJitter, [&](double s, double t) {
    const double th = 2.0 * M_PI * s, rho = r + (R - r) * t;
    return SurfacePoint{Vec3(rho * std::cos(th), rho * std::sin(th), 0.0), flat};
  });
}

// The mesh as OBJ text (v and f lines), for the readers and tools that take files.
inline std::string obj_text(const TriMesh& mesh) {
  std::string out;
  char line[96];
  for (auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
    out += line;
  }
  for (auto fh : mesh.faces()) {
    out += 'f';
    for (auto vh : mesh.fv_range(fh)) out += ' ' + std::to_string(vh.idx() + 1);
    out += '\n';
  }
  return out;
}

// Vertices within `rings` edges of a border (none on a closed mesh).
inline std::vector<bool> near_border(const TriMesh& mesh, int rings) {
  std::vector<bool> mark(mesh.n_vertices(), false);
  std::vector<TriMesh::VertexHandle> front;
  for (auto vh : mesh.vertices())
    if (mesh.is_boundary(vh)) {
      mark[vh.idx()] = true;
      front.push_back(vh);
    }
  for (int r = 0; r < rings; ++r) {
    std::vector<TriMesh::VertexHandle> next;
    for (auto vh : front)
      for (auto w : mesh.vv_range(vh))
        if (!mark[w.idx()]) {
          mark[w.idx()] = true;
          next.push_back(w);
        }
    front.swap(next);
  }
  return mark;
}

// Signed (max, min) of an estimated frame and the direction of the max.
inline void max_min(const PrincipalFrame& f, double& kmax, double& kmin, Vec3& dmax) {
  const bool u_is_max = f.ku >= f.kv;
  kmax = u_is_max ? f.ku : f.kv;
  kmin = u_is_max ? f.kv : f.ku;
  dmax = u_is_max ? f.u : f.v;
}

struct CurvatureError {
  double rel_rms = 0.0;         // sqrt(Σ (Δkmax² + Δkmin²) / Σ (kmax*² + kmin*²)); absolute on a plane
  double rel_max = 0.0;         // max over vertices of max(|Δkmax|, |Δkmin|) / max(|kmax*|, |kmin*|)
                                // (absolute where flat): the gross outliers
  double median_dir_deg = NAN;  // angle between kmax lines where kmax* − kmin* is clear
  size_t vertices = 0;          // measured (border neighbourhoods excluded on open meshes)
  size_t dir_vertices = 0;
};

// Direction error counts where kmax* − kmin* > 0.2·max(|kmax*|, |kmin*|): there the
// direction of the signed maximum is well defined (a saddle point with kmax = −kmin too).
inline constexpr double kClearAnisotropy = 0.2;
// Border vertices and those whose 2-ring (the default estimator's stencil) reaches a border.
inline constexpr int kBorderRings = 2;

inline CurvatureError curvature_error(const AnalyticMesh& m, const std::vector<PrincipalFrame>& frames) {
  const std::vector<bool> skip = near_border(m.mesh, kBorderRings);
  CurvatureError e;
  double num = 0.0, den = 0.0;
  std::vector<double> angles;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (skip[i]) continue;
    const ExactCurvature& x = m.exact[i];
    double kmax, kmin;
    Vec3 dmax;
    max_min(frames[i], kmax, kmin, dmax);
    num += (kmax - x.kmax) * (kmax - x.kmax) + (kmin - x.kmin) * (kmin - x.kmin);
    den += x.kmax * x.kmax + x.kmin * x.kmin;
    const double size = std::max(std::abs(x.kmax), std::abs(x.kmin));
    const double off = std::max(std::abs(kmax - x.kmax), std::abs(kmin - x.kmin));
    e.rel_max = std::max(e.rel_max, size > 0.0 ? off / size : off);
    ++e.vertices;
    if (x.kmax - x.kmin > kClearAnisotropy * std::max(std::abs(x.kmax), std::abs(x.kmin)) && x.kmax - x.kmin > 0.0)
      angles.push_back(std::acos(std::min(1.0, std::abs(dmax.dot(x.dmax)))) * 180.0 / M_PI);
  }
  e.rel_rms = den > 0.0 ? std::sqrt(num / den) : std::sqrt(num / std::max<size_t>(1, e.vertices));
  e.dir_vertices = angles.size();
  if (!angles.empty()) {
    std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
    e.median_dir_deg = angles[angles.size() / 2];
  }
  return e;
}

}  // namespace dp::analytic
