#include "build_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dp_file.h"
#include "fit_levels.h"
#include "input_error.h"
#include "mesh_curvature.h"
#include "parametric_sampling.h"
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
  if (o.levels < 0 || o.levels > kMaxLevels)
    throw InputError(name + ": levels must be in [1, 16] (0: automatic), got " + std::to_string(o.levels));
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
// time is a stage of its own, "simplify_step_<j>" (step j at delta_0 · 2^j).
void simplify_hierarchy(BuildResult& r, const BuildOptions& o, const TileSimplify& first_step,
                        const TileOptions& tiles, const CheckSamples& checks, const ProgressFn& progress) {
  std::vector<std::string> names;
  const LevelProgress step_progress = [&](size_t step, size_t steps, size_t done, size_t n) {
    if (!progress) return;
    while (names.size() <= step) names.push_back("simplify_step_" + std::to_string(names.size()));
    progress(names[step].c_str(), done, n);
    if (done == n) progress("simplify", step + 1, steps);
  };
  r.workers = tiles.workers;
  r.levels = build_hierarchy(std::move(r.dps), r.eps, r.delta, r.start_doublings, o.levels, first_step,
                             kSimplifyShrink, tiles, checks, step_progress, &r.steps);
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

// `read` makes the mesh (from a file or from arrays), filling r.mesh_report.
template <class ReadMesh>
void build_mesh(ReadMesh&& read, const std::string& name, const BuildOptions& o, const ProgressFn& progress, BuildResult& r) {
  StageClock clock(r.timings_ms);
  TriMesh mesh = read();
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
    const bool colours = mesh.has_vertex_colors();
    r.dps.resize(mesh.n_vertices());
    for (auto vh : mesh.vertices()) {
      DifferentialPoint& d = r.dps[vh.idx()];
      d.x = points[vh.idx()];
      d.frame = frames[vh.idx()];
      d.src = {-1, vh.idx(), 0};
      const Eigen::Vector2d bound = error_bound_extents(d.frame.ku, d.frame.kv, o.eps, sizing_delta);
      const Eigen::Vector2d edges = vertex_cell_extents(mesh, vh, d.frame);
      // §IV-B: the smallest rectangle holding both; the file stores it where it grew.
      d.a = std::max(bound[0], edges[0]);
      d.b = std::max(bound[1], edges[1]);
      d.explicit_size = edges[0] > bound[0] || edges[1] > bound[1];
      if (colours) {
        const auto c = mesh.color(vh);
        d.material.diffuse = {c[0], c[1], c[2]};
      }
    }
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
BuildResult build_from_file(std::string_view bytes, const std::function<void()>& release, const std::string& name,
                            const BuildOptions& options, const ProgressFn& progress) {
  check_options(options, name);
  if (bytes.empty()) throw InputError(name + ": file is empty");
  BuildResult r;
  r.eps = options.eps;
  const std::string ext = lower_extension(name);
  if (ext == "bpt" || (ext == "obj" && obj_has_freeform(bytes))) {
    build_parametric(bytes, name, ext, options, progress, r);
  } else if (ext == "obj" || ext == "ply" || ext == "off" || ext == "stl") {
    build_mesh([&] {
      TriMesh mesh = read_mesh(bytes, name, &r.mesh_report);
      release();
      return mesh;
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
  return build_from_file(bytes, [] {}, name, options, progress);
}

BuildResult build_differential_points_owning(std::string&& bytes, const std::string& name,
                                             const BuildOptions& options, const ProgressFn& progress) {
  std::string owned = std::move(bytes);
  return build_from_file(owned, [&] { std::string().swap(owned); }, name, options, progress);
}

BuildResult build_differential_points(const std::vector<float>& position, const std::vector<uint32_t>& index,
                                      const std::string& name, const BuildOptions& options,
                                      const ProgressFn& progress) {
  check_options(options, name);
  BuildResult r;
  r.eps = options.eps;
  build_mesh([&] { return read_mesh_arrays(position, index, name, &r.mesh_report); }, name, options, progress, r);
  if (r.dps.empty()) throw InputError(name + ": the model has no points");
  return r;
}

}  // namespace dp
