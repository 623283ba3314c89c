#include "build_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dp_file.h"
#include "fit_levels.h"
#include "input_error.h"
#include "mesh_curvature.h"
#include "mesh_soup.h"
#include "mesh_tiles.h"
#include "parametric_sampling.h"
#include "peak_memory.h"
#include "patch_readers.h"
#include "rectangle_size.h"
#include "simplify.h"
#include "tile_pool.h"

namespace dp {

namespace {

using Clock = std::chrono::steady_clock;

class StageClock {
 public:
  explicit StageClock(std::vector<StageTiming>& out) : out_(out) {}
  void lap(const char* stage) {
    const auto now = Clock::now();
    out_.push_back({stage, std::chrono::duration<double, std::milli>(now - start_).count()});
    start_ = now;
  }

 private:
  std::vector<StageTiming>& out_;
  Clock::time_point start_ = Clock::now();
};

std::string lower_extension(const std::string& name) {
  const auto dot = name.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : name.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void check_options(const BuildOptions& o, const std::string& name) {
  if (!(o.eps > 0.0 && o.eps <= 1.0))
    throw InputError(name + ": eps must be in (0, 1], got " + std::to_string(o.eps));
  if (!std::isfinite(o.delta) || !(o.delta_fraction > 0.0) || !std::isfinite(o.delta_fraction))
    throw InputError(name + ": delta must be a finite positive number");
  if (o.neighbour_ring != 1 && o.neighbour_ring != 2)
    throw InputError(name + ": the neighbour ring must be 1 (8 neighbours) or 2 (24)");
  if (o.grid < 2 || o.grid > 4096)
    throw InputError(name + ": grid must be in [2, 4096], got " + std::to_string(o.grid));
  if (o.levels < kLevelsBySize || o.levels > kMaxLevels)
    throw InputError(name + ": levels must be in [1, 16] (0: automatic, -1: by size), got " + std::to_string(o.levels));
  if (o.levels > 1 && !o.simplify)
    throw InputError(name + ": a hierarchy (levels > 1) is built by simplification");
  if (!std::isfinite(o.tile_size))
    throw InputError(name + ": the tile size must be a finite number");
  if (o.workers < 0 || o.workers > 256)
    throw InputError(name + ": workers must be in [0, 256], got " + std::to_string(o.workers));
}

// §IV-C: prunes the DPs their neighbours already cover; `kept` is ascending.
void keep_only(std::vector<DifferentialPoint>& dps, const std::vector<uint32_t>& kept) {
  std::vector<DifferentialPoint> out;
  out.reserve(kept.size());
  for (uint32_t k : kept) out.push_back(dps[k]);
  dps.swap(out);
}

// build --fit: the flat build's DPs, or each level of a hierarchy (fit_levels.h), whose
// finest level then becomes r.dps again.
void fit_and_drop(BuildResult& r, const std::vector<OrientedPoint>& pieces,
                  const std::vector<OrientedPoint>& check, bool simplified) {
  if (r.levels.empty()) {
    r.fit_dropped = fit_and_drop(r.dps, pieces, check, simplified);
    return;
  }
  r.level_fit_dropped = fit_levels(r.levels, pieces, check);
  r.fit_dropped = r.level_fit_dropped.front();
  r.dps = r.levels.front().dps;
}

// A hierarchy: simplified (build_hierarchy), of o.levels levels, or as many as its rule
// gives where o.levels is 0.
bool hierarchical(const BuildOptions& o) { return o.simplify && o.levels != 1; }

// The options with kLevelsBySize decided for a model of `vertices` (0: patches).
BuildOptions levels_for(const BuildOptions& o, size_t vertices) {
  BuildOptions out = o;
  if (o.levels == kLevelsBySize) out.levels = o.simplify && vertices > kFlatMaxVertices ? 0 : 1;
  return out;
}

// Hierarchical builds size the samples for the first step of the hierarchy, a few sample
// spacings wide (dp_hierarchy.h), and cut it into tiles of about kTileSamples samples (or as
// asked); flat builds at delta.
double first_step_delta(const BuildOptions& o, const std::vector<Vec3>& points, BuildResult& r,
                        TileOptions& tiles) {
  if (!hierarchical(o)) return r.delta;
  const double spacing = median_spacing(points);
  r.start_doublings = start_doublings(r.delta, spacing);
  const double delta_0 = std::ldexp(r.delta, -r.start_doublings);
  tiles.size = o.tile_size > 0.0 ? o.tile_size : auto_tile_size(spacing > 0.0 ? spacing : delta_0);
  tiles.workers = resolve_workers(o.workers);
  return delta_0;
}

// The hierarchy from the sized samples in r.dps; its finest level becomes r.dps. Each step's
// time is a stage of its own, "simplify_step_<j>" (step j at delta_0 · 2^j). With no
// first_step, steps 0 … built.size() − 1 are made already (mesh_first_steps, their facts in
// `built`) and r.dps are the last one's DPs.
void simplify_hierarchy(BuildResult& r, const BuildOptions& o, const TileSimplify& first_step,
                        const TileOptions& tiles, const CheckSamples& checks, const ProgressFn& progress,
                        const std::vector<HierarchyStep>& built = {}) {
  const size_t made = built.empty() ? 0 : built.size() - 1;  // steps before build_hierarchy's first
  std::vector<std::string> names;
  const LevelProgress step_progress = [&](size_t step, size_t steps, size_t done, size_t n) {
    if (!progress) return;
    while (names.size() <= step) names.push_back("simplify_step_" + std::to_string(made + names.size()));
    progress(names[step].c_str(), done, n);
    if (done == n) progress("simplify", made + step + 1, made + steps);
  };
  r.workers = tiles.workers;
  r.levels = build_hierarchy(std::move(r.dps), r.eps, r.delta, r.start_doublings - int(made), o.levels, first_step,
                             kSimplifyShrink, tiles, checks, step_progress, &r.steps);
  if (!built.empty()) {
    r.steps[0] = built.back();
    r.steps.insert(r.steps.begin(), built.begin(), built.end() - 1);
  }
  r.dps = r.levels[0].dps;
  for (size_t j = 0; j < r.steps.size(); ++j)
    r.timings_ms.push_back({"simplify_step_" + std::to_string(j), r.steps[j].ms});
}

SimplifyProgress simplify_progress(const ProgressFn& progress) {
  if (!progress) return {};
  return [progress](size_t done, size_t total) { progress("simplify", done, total); };
}

void bounding_box(const std::vector<Vec3>& points, Vec3& lo, Vec3& hi) {
  lo = Vec3::Constant(INFINITY);
  hi = Vec3::Constant(-INFINITY);
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
}

// A delta beyond kDpMaxExtentScale diagonals makes a file that readers refuse.
double resolve_delta(const BuildOptions& o, const Vec3& lo, const Vec3& hi, const std::string& name) {
  const double diagonal = (hi - lo).norm();
  if (o.delta > kDpMaxExtentScale * diagonal)
    throw InputError(name + ": delta " + std::to_string(o.delta) + " is more than 256 bounding-box diagonals (" +
                     std::to_string(diagonal) + ")");
  if (o.delta > 0.0) return o.delta;
  return o.delta_fraction * (diagonal > 0.0 ? diagonal : 1.0);
}

void build_parametric(std::string_view bytes, const std::string& name, const std::string& ext,
                      const BuildOptions& o, const ProgressFn& progress, BuildResult& r) {
  StageClock clock(r.timings_ms);
  const std::vector<NurbsSurface> patches =
      ext == "bpt" ? read_bpt(bytes, name) : read_obj_freeform(bytes, name);
  if (patches.empty()) throw InputError(name + ": no surface patches");
  clock.lap("parse");
  if (progress) progress("parse", 1, 1);

  const std::vector<SurfaceSample> samples = sample_patches(
      patches, o.grid, [&](size_t done, size_t total) { if (progress) progress("curvature", done, total); });
  clock.lap("curvature");

  std::vector<Vec3> points(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) points[i] = samples[i].x;
  bounding_box(points, r.bbox_min, r.bbox_max);
  r.delta = resolve_delta(o, r.bbox_min, r.bbox_max, name);
  TileOptions tiles;
  const double sizing_delta = first_step_delta(o, points, r, tiles);
  r.dps.resize(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    DifferentialPoint& d = r.dps[i];
    d.x = samples[i].x;
    d.frame = samples[i].frame;
    d.src = samples[i].src;
    const Eigen::Vector2d ab = error_bound_extents(d.frame.ku, d.frame.kv, o.eps, sizing_delta);
    d.a = ab[0];
    d.b = ab[1];
  }
  clock.lap("sizing");
  if (progress) progress("sizing", samples.size(), samples.size());
  if (hierarchical(o)) {
    simplify_hierarchy(r, o, [&](const std::vector<DifferentialPoint>& dps, const std::vector<uint32_t>&) {
      return simplify_parametric(dps, o.grid, o.neighbour_ring, kSimplifyShrink); }, tiles,
      [&](const SampleFilter& keep) { return dense_patch_samples(patches, 3 * o.grid, keep); }, progress);
    clock.lap("simplify");
  } else if (o.simplify) {
    keep_only(r.dps, simplify_parametric(r.dps, o.grid, o.neighbour_ring, kSimplifyShrink,
                                         simplify_progress(progress)));
    clock.lap("simplify");
  }
  if (o.fit) {
    // Pieces twice as fine as the grid, so every DP gets pieces of its own; checked on a
    // lattice of three a cell.
    fit_and_drop(r, dense_patch_samples(patches, 2 * o.grid), dense_patch_samples(patches, 3 * o.grid), o.simplify);
    clock.lap("fit");
    if (progress) progress("fit", r.dps.size(), r.dps.size());
  }
  if (o.reference) r.reference = patch_reference_geometry(patches);
  r.kind = SourceKind::Parametric;
  r.patches = patches.size();
  r.grid = o.grid;
  r.samples = samples.size();
}

// Margin of a mesh tile beyond its ring, in median sample spacings: room for the quadric
// fit's four rings around a ring vertex on irregular meshes, whose edges run to ~2 spacings.
constexpr double kMeshTileMarginSpacings = 8.0;
// Steps after step 0 built inside the mesh tiles: after step 1 a torus's DPs are 12–15% of
// its vertices (bench/scale.js). A second step in the tiles kept 4M vertices no smaller
// (661 MB against 663) for 22% more CPU: its ring makes every tile larger.
constexpr int kMeshTileLaterSteps = 1;
// A mesh tile's side in median spacings: about 2^15 vertices where the surface crosses it
// flat, plus its ring and margin. A tile's mesh, frames and one-ring simplification take about
// 1.5 kB a vertex; on the 1M-vertex torus, tiles of this side peaked at 293 MB where tiles of
// auto_tile_size (2^17 vertices) took 542 MB, for 25% more CPU time (the rings).
constexpr double kMeshTileSide = 181.0;

// A hierarchical build of a mesh too big for one tile (mesh_tiles.h): the first steps made
// tile by tile from the repaired soup, which stands in for the mesh in every seam check; the
// rest of the hierarchy from the last of those steps' DPs, as build_hierarchy makes it. Returns false (nothing done) where
// the model fits in one tile: the mesh is then made whole and built as always.
bool build_mesh_in_tiles(MeshSoup& soup, const std::string& name, const BuildOptions& o, const ProgressFn& progress,
                         StageClock& clock, BuildResult& r) {
  if (!hierarchical(o)) return false;
  std::vector<uint32_t> used;
  {
    std::vector<char> is_used(soup.points.size(), 0);
    for (uint32_t c : soup.corners) is_used[c] = 1;
    for (uint32_t v = 0; v < is_used.size(); ++v)
      if (is_used[v]) used.push_back(v);
  }
  auto point = [&](size_t k) {
    const OpenMesh::Vec3d p = soup.points[used[k]];
    return Vec3(p[0], p[1], p[2]);
  };
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (size_t k = 0; k < used.size(); ++k) {
    lo = lo.cwiseMin(point(k));
    hi = hi.cwiseMax(point(k));
  }
  const double spacing = median_spacing(used.size(), point);
  const double delta = resolve_delta(o, lo, hi, name);
  const int start = start_doublings(delta, spacing);
  const double delta_0 = std::ldexp(delta, -start);
  TileOptions tiles;
  tiles.size = o.tile_size > 0.0 ? o.tile_size : kMeshTileSide * (spacing > 0.0 ? spacing : delta_0);
  tiles.workers = resolve_workers(o.workers);
  const TileGrid grid = tile_grid(lo, hi, tiles.size);
  {
    std::vector<char> busy(grid.count(), 0);
    size_t n_busy = 0;
    for (size_t k = 0; k < used.size() && n_busy < 2; ++k) {
      char& b = busy[grid.tile_of(point(k))];
      n_busy += !b;
      b = 1;
    }
    if (n_busy < 2) return false;
  }
  r.bbox_min = lo;
  r.bbox_max = hi;
  r.delta = delta;
  r.start_doublings = start;
  r.samples = used.size();
  r.mesh_report.vertices = used.size();
  r.mesh_report.faces = soup.corners.size() / 3;
  r.mesh_report.has_colors = !soup.colors.empty();
  std::vector<uint32_t>().swap(used);
  clock.lap("parse");
  if (progress) progress("parse", 1, 1);

  MeshTileOptions mo;
  mo.eps = o.eps;
  mo.delta = delta_0;
  mo.steps = 1 + std::min(start, kMeshTileLaterSteps);
  mo.shrink = kSimplifyShrink;
  mo.taubin = o.curvature == CurvatureEstimator::Taubin;
  mo.workers = tiles.workers;
  MeshTileFacts facts;
  bool flip = false;
  const CheckSamples checks = [&](const SampleFilter& keep) { return dense_soup_samples(soup, flip, keep); };
  // The soup's corners are packed before the stitch makes its union (tiled_step.h
  // BeforeUnion) and stay packed: from there on only the dense samples read them.
  TileKept first = mesh_first_steps(soup, grid, kMeshTileMarginSpacings * spacing, mo, checks,
      [&](size_t done, size_t total) { if (progress) progress("simplify_step_0", done, total); }, facts,
      [&] { pack_soup_corners(soup); });
  flip = facts.flip;
  r.mesh_report.nonmanifold_faces = facts.nonmanifold_faces;
  note_repairs(soup, r.mesh_report);
  // Both need the whole mesh (its faces cut into pieces, four a triangle and sixteen).
  if (o.reference) r.mesh_report.notes.push_back("no reference geometry: the model is built in tiles");
  if (o.fit) r.mesh_report.notes.push_back("not fitted (--fit): the model is built in tiles");
  clock.lap("tiles");
  std::vector<HierarchyStep> tile_steps(size_t(mo.steps));
  for (size_t j = 0; j < tile_steps.size(); ++j) {
    tile_steps[j].delta = std::ldexp(delta_0, int(j));
    tile_steps[j].dps = facts.own_per_step[j];
    tile_steps[j].ms = facts.ms_per_step[j];
    tile_steps[j].tile_size = grid.size;
    tile_steps[j].tiles.tiles = facts.step.tiles;
  }
  tile_steps.back().dps = first.dps.size();
  tile_steps.back().tiles = facts.step;
  r.dps = std::move(first.dps);
  simplify_hierarchy(r, o, {}, tiles, checks, progress, tile_steps);
  clock.lap("simplify");
  r.kind = SourceKind::Mesh;
  return true;
}

// What a mesh build of n vertices holds at its peak, measured on the jittered tori in
// WebAssembly (bench/heap_by_stage.js, bench/scale.js): about 120 bytes a vertex as a
// hierarchy built in tiles (1,048 MB at 10M vertices of float positions, which a double
// soup raises by 12 a vertex), 1.1 kB as one flat level, whose whole mesh is held (270 MB at
// 250k, --levels 1). A model that cannot fit is refused before its big allocations, with
// what it needs, rather than failing an hour in.
constexpr double kTiledBytesPerVertex = 120.0, kFlatBytesPerVertex = 1100.0;

std::string megabytes(double bytes) { return std::to_string(int64_t(std::ceil(bytes / 1e6))) + " MB"; }

void check_mesh_memory(size_t vertices, const BuildOptions& o, const std::string& name) {
  const double limit = double(o.memory_limit > 0 ? o.memory_limit : memory_limit_bytes());
  const double tiled = kTiledBytesPerVertex * double(vertices), flat = kFlatBytesPerVertex * double(vertices);
  const double need = hierarchical(o) ? tiled : flat;
  if (need <= limit) return;
  throw InputError(name + ": a mesh of " + std::to_string(vertices) + " vertices needs about " + megabytes(need) +
                   " to build" + (hierarchical(o) ? "" : " as one flat level (as a hierarchy, the default, about " +
                                                          megabytes(tiled) + ")") +
                   ", more than the " + megabytes(limit) + " this build may use");
}

// `read` makes the soup (from a file or from arrays), unrepaired.
template <class ReadSoup>
void build_mesh(ReadSoup&& read, const std::string& name, const BuildOptions& given, const ProgressFn& progress,
                BuildResult& r) {
  StageClock clock(r.timings_ms);
  TriMesh mesh;
  BuildOptions o = given;
  {
    MeshSoup soup = read();
    o = levels_for(given, soup.points.size());
    check_mesh_memory(soup.points.size(), o, name);
    repair_soup(soup, name, r.mesh_report);
    if (build_mesh_in_tiles(soup, name, o, progress, clock, r)) return;
    mesh = mesh_from_repaired_soup(soup, r.mesh_report);
    note_repairs(soup, r.mesh_report);
  }
  orient_outward(mesh);
  if (o.reference) r.reference = mesh_reference_geometry(mesh);
  clock.lap("parse");
  if (progress) progress("parse", 1, 1);

  TileOptions tiles;
  {  // The frames and points live as long as sizing needs them, not through simplification.
    const std::vector<PrincipalFrame> frames = o.curvature == CurvatureEstimator::Taubin
                                                   ? taubin_curvature(mesh)
                                                   : quadric_curvature(mesh);
    clock.lap("curvature");
    if (progress) progress("curvature", mesh.n_vertices(), mesh.n_vertices());

    std::vector<Vec3> points(mesh.n_vertices());
    for (auto vh : mesh.vertices()) {
      const auto& p = mesh.point(vh);
      points[vh.idx()] = {p[0], p[1], p[2]};
    }
    bounding_box(points, r.bbox_min, r.bbox_max);
    r.delta = resolve_delta(o, r.bbox_min, r.bbox_max, name);
    const double sizing_delta = first_step_delta(o, points, r, tiles);
    r.dps.resize(mesh.n_vertices());
    for (auto vh : mesh.vertices()) r.dps[vh.idx()] = mesh_vertex_dp(mesh, vh, frames[vh.idx()], o.eps, sizing_delta);
  }
  clock.lap("sizing");
  if (progress) progress("sizing", r.dps.size(), r.dps.size());
  r.samples = r.dps.size();
  if (hierarchical(o)) {
    simplify_hierarchy(r, o, [&](const std::vector<DifferentialPoint>& dps, const std::vector<uint32_t>& ids) {
      return simplify_mesh(dps, ids, mesh, kSimplifyShrink); }, tiles,
      [&](const SampleFilter& keep) { return dense_mesh_samples(mesh, SampleSide::kUnfolded, keep); }, progress);
    clock.lap("simplify");
  } else if (o.simplify) {
    keep_only(r.dps, simplify_mesh(r.dps, mesh, kSimplifyShrink, simplify_progress(progress)));
    clock.lap("simplify");
  }
  if (o.fit) {
    // Four pieces a triangle, checked on sixteen.
    fit_and_drop(r, mesh_pieces(mesh, 2), mesh_pieces(mesh, 4), o.simplify);
    clock.lap("fit");
    if (progress) progress("fit", mesh.n_faces(), mesh.n_faces());
  }
  r.kind = SourceKind::Mesh;
}

// `release` frees the bytes once the mesh is read (the caller's copy of a file in
// WebAssembly memory, which a big mesh's build should not carry).
BuildResult build_from_file(ByteSource& src, const std::function<void()>& release, const std::string& name,
                            const BuildOptions& options, const ProgressFn& progress) {
  check_options(options, name);
  if (src.size() == 0) throw InputError(name + ": file is empty");
  BuildResult r;
  r.eps = options.eps;
  r.node_dps = options.node_dps;
  const std::string ext = lower_extension(name);
  if (ext == "bpt" || (ext == "obj" && obj_has_freeform(src))) {
    std::string storage;
    build_parametric(read_all(src, storage), name, ext, levels_for(options, 0), progress, r);
  } else if (ext == "ply" || ext == "obj" || ext == "off" || ext == "stl") {
    build_mesh([&] {
      MeshSoup soup = read_mesh_soup(src, name, [&](size_t vertices) {  // a PLY's, before its soup
        check_mesh_memory(vertices, levels_for(options, vertices), name);
      });
      release();
      return soup;
    }, name, options, progress, r);
  } else {
    throw InputError(name + ": unsupported format '." + ext +
                     "' (expected .bpt, .obj, .ply, .off or .stl)");
  }
  if (r.dps.empty()) throw InputError(name + ": the model has no points");
  return r;
}

}  // namespace

BuildResult build_differential_points(std::string_view bytes, const std::string& name,
                                      const BuildOptions& options, const ProgressFn& progress) {
  MemorySource src(bytes);
  return build_from_file(src, [] {}, name, options, progress);
}

BuildResult build_differential_points_owning(std::string&& bytes, const std::string& name,
                                             const BuildOptions& options, const ProgressFn& progress) {
  std::string owned = std::move(bytes);
  MemorySource src(owned);
  return build_from_file(src, [&] { std::string().swap(owned); }, name, options, progress);
}

BuildResult build_differential_points(ByteSource& src, const std::string& name, const BuildOptions& options,
                                      const ProgressFn& progress) {
  return build_from_file(src, [] {}, name, options, progress);
}

BuildResult build_differential_points(const std::vector<float>& position, const std::vector<uint32_t>& index,
                                      const std::string& name, const BuildOptions& options,
                                      const ProgressFn& progress) {
  check_options(options, name);
  BuildResult r;
  r.eps = options.eps;
  r.node_dps = options.node_dps;
  build_mesh([&] { return read_mesh_arrays_soup(position, index, name); }, name, options, progress, r);
  if (r.dps.empty()) throw InputError(name + ": the model has no points");
  return r;
}

}  // namespace dp
