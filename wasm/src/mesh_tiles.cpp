#include "mesh_tiles.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "dp_hierarchy.h"
#include "mesh_curvature.h"
#include "rectangle_size.h"
#include "simplify.h"
#include "tile_pool.h"

namespace dp {

namespace {

Vec3 point_of(const MeshSoup& soup, uint32_t v) {
  const OpenMesh::Vec3d p = soup.points[v];
  return {p[0], p[1], p[2]};
}

// For each tile, ascending, the faces whose three corners lie within `reach` of its cube
// (per axis): a counting sort over the tiles each face's box reaches.
std::vector<std::vector<uint32_t>> tile_faces(const MeshSoup& soup, const TileGrid& grid, double reach) {
  const size_t n_faces = soup.corners.size() / 3;
  auto cell_range = [&](size_t f, int64_t lo_cell[3], int64_t hi_cell[3]) {
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (int k = 0; k < 3; ++k) {
      const Vec3 x = point_of(soup, soup.corners[3 * f + k]);
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    for (int a = 0; a < 3; ++a) {
      // Cube i spans [lo + i·size, lo + (i + 1)·size]: it reaches the box when
      // i·size − reach <= box_lo and box_hi <= (i + 1)·size + reach.
      const double first = std::ceil((hi[a] - grid.lo[a] - reach) / grid.size - 1.0);
      const double last = std::floor((lo[a] - grid.lo[a] + reach) / grid.size);
      lo_cell[a] = std::max<int64_t>(0, int64_t(first));
      hi_cell[a] = std::min<int64_t>(grid.cells[a] - 1, int64_t(last));
    }
  };
  // Counted first, so that each list is allocated once at its size: the lists hold more
  // entries than the model has faces, and growing them by doubling held up to twice that.
  auto each_tile = [&](size_t f, auto&& visit) {
    int64_t lo[3], hi[3];
    cell_range(f, lo, hi);
    for (int64_t k = lo[2]; k <= hi[2]; ++k)
      for (int64_t j = lo[1]; j <= hi[1]; ++j)
        for (int64_t i = lo[0]; i <= hi[0]; ++i) visit(size_t(i + grid.cells[0] * (j + grid.cells[1] * k)));
  };
  std::vector<size_t> count(grid.count(), 0);
  for (size_t f = 0; f < n_faces; ++f) each_tile(f, [&](size_t t) { ++count[t]; });
  std::vector<std::vector<uint32_t>> out(grid.count());
  for (size_t t = 0; t < out.size(); ++t) out[t].reserve(count[t]);
  for (size_t f = 0; f < n_faces; ++f) each_tile(f, [&](size_t t) { out[t].push_back(uint32_t(f)); });
  return out;
}

// tile_members' rule: a tile holds a vertex when it is its own (tile_of) or lies within `ring`
// of the cube.
bool holds(const TileGrid& grid, size_t tile, const Vec3& x, double ring) {
  if (grid.tile_of(x) == tile) return true;
  const Vec3 lo = grid.box_min(tile) - Vec3::Constant(ring), hi = grid.box_max(tile) + Vec3::Constant(ring);
  return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
}

struct TileOutcome {
  TileKept kept;
  std::vector<size_t> own_per_step;  // DPs of its own it kept, per step
  std::vector<double> ms_per_step;
  size_t nonmanifold = 0;
  size_t border_edges = 0;    // edges of the model's border whose midpoints the tile holds
  double volume = 0.0;        // 6 × the signed volume of its own faces about the centroid
  double abs_volume = 0.0;
};

TileOutcome build_tile(const MeshSoup& soup, const std::vector<uint32_t>& faces, const TileGrid& grid, size_t tile,
                       double ring, const Vec3& centroid, const MeshTileOptions& o) {
  TileOutcome out;
  // The tile's soup: its faces over its vertices, numbered in ascending order of the model's.
  std::vector<uint32_t> global;
  global.reserve(faces.size());
  for (uint32_t f : faces)
    for (int k = 0; k < 3; ++k) global.push_back(soup.corners[3 * f + k]);
  std::sort(global.begin(), global.end());
  global.erase(std::unique(global.begin(), global.end()), global.end());
  MeshSoup part;
  part.points.store_floats(soup.points.floats());
  part.points.reserve(global.size());
  for (uint32_t v : global) part.points.push_back(soup.points[v]);
  if (!soup.colors.empty())
    for (uint32_t v : global) part.colors.push_back(soup.colors[v]);
  part.corners.reserve(3 * faces.size());
  for (uint32_t f : faces)
    for (int k = 0; k < 3; ++k)
      part.corners.push_back(
          uint32_t(std::lower_bound(global.begin(), global.end(), soup.corners[3 * f + k]) - global.begin()));

  MeshReadReport report;
  std::vector<uint32_t> source;
  std::vector<char> split;
  TriMesh mesh = mesh_from_repaired_soup(part, report, &source, &split);
  std::vector<uint32_t>().swap(part.corners);
  orient_outward(mesh, OpenGroups::kKeepWinding);
  const std::vector<PrincipalFrame> frames = o.taubin ? taubin_curvature(mesh) : quadric_curvature(mesh);

  // The DPs it holds: vertices of the model (not copies made at a non-manifold vertex, whose
  // original stands for them), within the ring of its cube.
  std::vector<DifferentialPoint> dps;
  std::vector<uint32_t> vertices, ids;
  dps.reserve(mesh.n_vertices());
  vertices.reserve(mesh.n_vertices());
  ids.reserve(mesh.n_vertices());
  for (auto vh : mesh.vertices()) {
    const uint32_t v = uint32_t(vh.idx());
    if (v >= global.size() || source[v] != v) continue;
    DifferentialPoint d = mesh_vertex_dp(mesh, vh, frames[v], o.eps, o.delta);
    if (!holds(grid, tile, d.x, ring)) continue;
    d.src = {-1, int32_t(global[v]), 0};
    dps.push_back(d);
    vertices.push_back(v);
    ids.push_back(global[v]);
  }
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  out.kept.ids = std::move(ids);
  out.kept.dps = std::move(dps);
  // Each step keeps a subset of the DPs the last one kept.
  auto keep = [&](const std::vector<uint32_t>& kept) {
    // Sized exactly: every tile's kept DPs are held until the stitch, a big model's millions.
    TileKept next;
    next.ids.reserve(kept.size());
    next.dps.reserve(kept.size());
    size_t own = 0;
    for (uint32_t k : kept) {
      next.ids.push_back(out.kept.ids[k]);
      next.dps.push_back(out.kept.dps[k]);
      own += grid.tile_of(next.dps.back().x) == tile;
    }
    out.kept = std::move(next);
    out.own_per_step.push_back(own);
    const auto now = Clock::now();
    out.ms_per_step.push_back(std::chrono::duration<double, std::milli>(now - t0).count());
    t0 = now;
  };
  keep(simplify_mesh(out.kept.dps, vertices, mesh, o.shrink));
  // The later steps on what the tile kept, as build_hierarchy makes them.
  for (int j = 1; j < o.steps; ++j) {
    grow_rectangles(out.kept.dps, o.eps, o.eps, std::ldexp(o.delta, j));
    keep(simplify_level(out.kept.dps, o.shrink));
  }

  // What the whole model's orientation is decided from: its own faces (by centroid) and the
  // border edges whose midpoints are its own (their faces all lie within the margin).
  auto point = [&](TriMesh::VertexHandle vh) { return Eigen::Map<const Vec3>(mesh.point(vh).data()); };
  for (auto fh : mesh.faces()) {
    auto h = mesh.halfedge_handle(fh);
    const Vec3 a = point(mesh.from_vertex_handle(h)), b = point(mesh.to_vertex_handle(h)),
               c = point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
    if (grid.tile_of((a + b + c) / 3.0) != tile) continue;
    Eigen::Matrix3d m;
    m << a - centroid, b - centroid, c - centroid;
    const double det = m.determinant();
    out.volume += det;
    out.abs_volume += std::abs(det);
  }
  for (size_t f = 0; f < split.size(); ++f) {
    if (!split[f]) continue;
    const uint32_t* c = &soup.corners[3 * faces[f]];
    if (grid.tile_of((point_of(soup, c[0]) + point_of(soup, c[1]) + point_of(soup, c[2])) / 3.0) == tile)
      ++out.nonmanifold;
  }
  for (auto eh : mesh.edges())
    if (mesh.is_boundary(eh)) {
      const auto h = mesh.halfedge_handle(eh, 0);
      const Vec3 mid = 0.5 * (point(mesh.from_vertex_handle(h)) + point(mesh.to_vertex_handle(h)));
      const Vec3 lo = grid.box_min(tile), hi = grid.box_max(tile);
      if (grid.tile_of(mid) == tile && (mid.array() >= lo.array()).all() && (mid.array() <= hi.array()).all())
        ++out.border_edges;
    }
  return out;
}

// The area centroid of the soup's faces (orient_outward's c).
Vec3 area_centroid(const MeshSoup& soup) {
  Vec3 sum = Vec3::Zero();
  double area = 0.0;
  for (size_t f = 0; 3 * f < soup.corners.size(); ++f) {
    const Vec3 a = point_of(soup, soup.corners[3 * f]), b = point_of(soup, soup.corners[3 * f + 1]),
               c = point_of(soup, soup.corners[3 * f + 2]);
    const double w = (b - a).cross(c - a).norm();
    sum += w * (a + b + c) / 3.0;
    area += w;
  }
  return area > 0.0 ? Vec3(sum / area) : Vec3::Zero();
}

void reverse(DifferentialPoint& d) {
  // n → −n keeps (u, v, n) right-handed with v → −v; curvatures are signed along n.
  d.frame.n = -d.frame.n;
  d.frame.v = -d.frame.v;
  d.frame.ku = -d.frame.ku;
  d.frame.kv = -d.frame.kv;
}

}  // namespace

double mesh_tile_ring(double delta, int steps) {
  double ring = 0.0;
  for (int j = 0; j < steps; ++j) ring += tile_ring(std::ldexp(delta, j));
  return ring;
}

TileKept mesh_first_steps(const MeshSoup& soup, const TileGrid& grid, double margin, const MeshTileOptions& options,
                          const CheckSamples& checks, const std::function<void(size_t done, size_t total)>& progress,
                          MeshTileFacts& facts, const BeforeUnion& before_union) {
  const double ring = mesh_tile_ring(options.delta, options.steps);
  const Vec3 centroid = area_centroid(soup);
  std::vector<std::vector<uint32_t>> faces = tile_faces(soup, grid, ring + margin);
  std::vector<size_t> busy;
  size_t largest = 0;
  for (size_t t = 0; t < faces.size(); ++t)
    if (!faces[t].empty()) {
      busy.push_back(t);
      largest = std::max(largest, faces[t].size());
    }
  std::vector<TileOutcome> outcomes(faces.size());
  run_jobs(busy.size(), options.workers, [&](size_t job) {
    const size_t t = busy[job];
    outcomes[t] = build_tile(soup, faces[t], grid, t, ring, centroid, options);
    std::vector<uint32_t>().swap(faces[t]);
  }, progress);

  facts = MeshTileFacts{};
  facts.own_per_step.assign(size_t(options.steps), 0);
  facts.ms_per_step.assign(size_t(options.steps), 0.0);
  facts.largest_tile_faces = largest;
  double volume = 0.0, abs_volume = 0.0;
  size_t border_edges = 0;
  std::vector<TileKept> kept(outcomes.size());
  for (size_t t = 0; t < outcomes.size(); ++t) {
    facts.nonmanifold_faces += outcomes[t].nonmanifold;
    border_edges += outcomes[t].border_edges;
    volume += outcomes[t].volume;
    abs_volume += outcomes[t].abs_volume;
    for (size_t j = 0; j < outcomes[t].own_per_step.size(); ++j) {
      facts.own_per_step[j] += outcomes[t].own_per_step[j];
      facts.ms_per_step[j] += outcomes[t].ms_per_step[j];
    }
    kept[t] = std::move(outcomes[t].kept);
  }
  std::vector<TileOutcome>().swap(outcomes);
  TileKept out = stitch_tiles(grid, tile_ring(std::ldexp(options.delta, options.steps - 1)), kept, checks, facts.step, before_union);
  facts.flip = border_edges == 0 ? volume < 0.0 : volume < -0.5 * abs_volume;
  if (facts.flip)
    for (DifferentialPoint& d : out.dps) reverse(d);
  return out;
}

}  // namespace dp
