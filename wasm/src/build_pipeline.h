// The one way from a model file to differential points, shared by the browser worker,
// the node CLI and the native tools: input → samples → DPs (→ simplified DPs).
#pragma once
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "byte_source.h"
#include "differential_point.h"
#include "dp_hierarchy.h"
#include "mesh_reader.h"
#include "reference_geometry.h"

namespace dp {

enum class SourceKind { Mesh, Parametric };
enum class CurvatureEstimator { Quadric, Taubin };

// Defaults, chosen to be hole-free on every model in tests/fixtures/models (docs/PARAMETERS.md).
struct BuildOptions {
  double eps = 0.02;              // maximum principal error, 0 < eps <= 1
  double delta = 0.0;             // maximum principal width; <= 0: delta_fraction × diagonal
  double delta_fraction = 0.02;   // of the bounding-box diagonal
  int grid = 70;                  // samples per patch side (parametric inputs)
  CurvatureEstimator curvature = CurvatureEstimator::Quadric;
  bool simplify = true;           // §IV-C
  int neighbour_ring = 1;         // initial N(p) on patches: 1 → the 8 grid neighbours, 2 → 24
  bool fit = false;               // fit_extents after simplification
  bool reference = false;         // also return the reference geometry (reference_geometry.h)
  int levels = 1;                 // > 1: a DP hierarchy (dp_hierarchy.h) of this many levels; 0: automatic;
                                  // kLevelsBySize: flat up to kFlatMaxVertices, automatic above
  double tile_size = 0.0;         // hierarchies: the first step's tile side (dp_tiles.h); <= 0: auto_tile_size
  int workers = 0;                // hierarchies: threads building tiles; 0: the hardware's (resolve_workers)
  size_t node_dps = 0;            // hierarchies: DPs a node of the file holds, about; 0: kNodeTargetDps
  size_t memory_limit = 0;        // bytes a build may hold (a mesh needing more is refused); 0: memory_limit_bytes()
};

// levels = kLevelsBySize (the app's): a mesh of up to kFlatMaxVertices vertices is built flat,
// a bigger one as a hierarchy with automatic levels. A flat build holds the whole mesh and its
// cost grows as about n^1.75 (WebAssembly here: 13 s and 270 MB at 250k vertices, 204 s and
// 1.77 GB at 1M); a hierarchy is built in tiles. Patches are built flat.
constexpr int kLevelsBySize = -1;
constexpr size_t kFlatMaxVertices = size_t(1) << 18;

struct StageTiming {
  std::string stage;
  double ms = 0.0;
};

struct BuildResult {
  SourceKind kind = SourceKind::Mesh;
  std::vector<DifferentialPoint> dps;
  size_t samples = 0;         // before simplification (dps.size() is after)
  size_t fit_dropped = 0;     // DPs fit_extents found nothing left to cover (simplified builds)
  std::vector<size_t> level_fit_dropped;  // the same per level of a fitted hierarchy
  size_t patches = 0;         // parametric inputs
  int grid = 0;               // parametric inputs
  double eps = 0.0;
  double delta = 0.0;         // resolved, in world units
  Vec3 bbox_min = Vec3::Zero();
  Vec3 bbox_max = Vec3::Zero();
  MeshReadReport mesh_report; // mesh inputs
  std::vector<StageTiming> timings_ms;
  ReferenceGeometry reference; // when options.reference
  // Hierarchical builds (options.levels > 1): levels[k] at delta · 2^k, levels[0].dps == dps;
  // the build started start_doublings steps below delta (steps: every step, finest first).
  std::vector<DpLevel> levels;
  int start_doublings = 0;
  std::vector<HierarchyStep> steps;
  int workers = 1;            // threads that built the tiles
  size_t node_dps = 0;        // options.node_dps, for the file's node table
};

// stage is one of "parse", "curvature", "sizing", "simplify", "fit", "encode"; hierarchical
// builds report "simplify" per step of the hierarchy (done steps of total) and, within step j,
// "simplify_step_<j>" per tile (done tiles of total).
using ProgressFn = std::function<void(const char* stage, size_t done, size_t total)>;

// Throws InputError for unreadable input or out-of-range options.
BuildResult build_differential_points(std::string_view bytes, const std::string& name,
                                      const BuildOptions& options, const ProgressFn& progress = {});

// The same from bytes it owns, freed once a mesh is read (parametric inputs keep them).
BuildResult build_differential_points_owning(std::string&& bytes, const std::string& name,
                                             const BuildOptions& options, const ProgressFn& progress = {});

// The same from a file read in slices (byte_source.h): a binary PLY's body through a window,
// other formats whole.
BuildResult build_differential_points(ByteSource& src, const std::string& name, const BuildOptions& options,
                                      const ProgressFn& progress = {});

// The same from triangle arrays (read_mesh_arrays: welded, then repaired as a file is).
BuildResult build_differential_points(const std::vector<float>& position, const std::vector<uint32_t>& index,
                                      const std::string& name, const BuildOptions& options,
                                      const ProgressFn& progress = {});

}  // namespace dp
