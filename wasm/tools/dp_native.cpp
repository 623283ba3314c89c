// Native twin of `diffpoints build` for benchmarks: the same pipeline without WebAssembly,
// so one run can report native and WASM times side by side.
//   dp_native <model> [-o out.dp] [--eps E] [--delta D] [--grid N] [--curvature taubin|quadric] [--no-simplify] [--fit] [--raw]
//             [--compress] [--levels N] [--workers N] [--tile-size S] [--node-dps N] [--holes]
// Prints the build report as one JSON line, with "cpu_ms": the process's CPU time up to the end
// of the build and encode (what a busy host inflates far less than wall time) and "wall_ms",
// the same in wall-clock time (what more workers shorten). --holes adds "uncovered": per level (one for a
// flat build) the dense true-surface samples no rectangle covers (coverage.h), of "dense".
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>

#include "build_pipeline.h"
#include "coverage.h"
#include "mesh_curvature.h"
#include "patch_readers.h"
#include "dp_file.h"
#include "dp_file_v2.h"
#include "dp_json.h"
#include "input_error.h"

namespace {

// The true surface, as simplify_bench checks it: three samples a grid cell on patches, four a
// triangle on meshes.
std::vector<dp::OrientedPoint> dense_samples(const std::string& bytes, const std::string& name,
                                             const dp::BuildResult& build) {
  if (build.kind == dp::SourceKind::Parametric) {
    const bool bpt = name.size() > 4 && name.substr(name.size() - 4) == ".bpt";
    return dp::dense_patch_samples(bpt ? dp::read_bpt(bytes, name) : dp::read_obj_freeform(bytes, name), 3 * build.grid);
  }
  dp::MeshReadReport report;
  dp::TriMesh mesh = dp::read_mesh(bytes, name, &report);
  dp::orient_outward(mesh);
  return dp::dense_mesh_samples(mesh);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: dp_native <model> [-o out.dp] [--eps E] [--delta D] [--grid N] [--curvature C] [--no-simplify] [--fit] [--raw] [--compress] [--levels N] [--workers N] [--tile-size S] [--node-dps N] [--holes]\n");
    return 2;
  }
  dp::BuildOptions options;
  std::string model = argv[1], out;
  bool raw = false, compress = false, holes = false;
  for (int i = 2; i < argc; ++i) {
    const std::string flag = argv[i];
    // Switches first; every other flag takes the next argument as its value.
    if (flag == "--raw") raw = true;
    else if (flag == "--compress") compress = true;
    else if (flag == "--no-simplify") options.simplify = false;
    else if (flag == "--fit") options.fit = true;
    else if (flag == "--holes") holes = true;
    else if (i + 1 >= argc) {
      std::fprintf(stderr, "dp_native: %s needs a value\n", flag.c_str());
      return 2;
    } else {
      const std::string value = argv[++i];
      if (flag == "-o") out = value;
      else if (flag == "--eps") options.eps = std::atof(value.c_str());
      else if (flag == "--delta") options.delta = std::atof(value.c_str());
      else if (flag == "--grid") options.grid = std::atoi(value.c_str());
      else if (flag == "--levels") options.levels = std::atoi(value.c_str());
      else if (flag == "--workers") options.workers = std::atoi(value.c_str());
      else if (flag == "--tile-size") options.tile_size = std::atof(value.c_str());
      else if (flag == "--node-dps") options.node_dps = size_t(std::atol(value.c_str()));
      else if (flag == "--curvature")
        options.curvature = value == "taubin" ? dp::CurvatureEstimator::Taubin : dp::CurvatureEstimator::Quadric;
      else {
        std::fprintf(stderr, "dp_native: unknown flag %s\n", flag.c_str());
        return 2;
      }
    }
  }
  timespec wall_start{};
  clock_gettime(CLOCK_MONOTONIC, &wall_start);
  std::ifstream in(model, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot open\n", model.c_str());
    return 1;
  }
  // One copy of the file, freed once it is read unless --holes samples the model again.
  in.seekg(0, std::ios::end);
  std::string bytes(size_t(in.tellg()), '\0');
  in.seekg(0);
  in.read(bytes.data(), std::streamsize(bytes.size()));
  try {
    dp::BuildResult result = holes ? dp::build_differential_points(bytes, model, options)
                                   : dp::build_differential_points_owning(std::move(bytes), model, options);
    size_t nodes = 0;
    const dp::DpEncoding encoding =
        raw ? dp::DpEncoding::Raw : compress ? dp::DpEncoding::Compressed : dp::DpEncoding::Packed;
    const std::vector<uint8_t> file = dp::encode_build_file(result, encoding, &nodes);
    if (!out.empty()) std::ofstream(out, std::ios::binary).write(reinterpret_cast<const char*>(file.data()), file.size());
    nlohmann::json report = dp::build_report_json(result, encoding, file.size(), nodes);
    timespec cpu{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu);
    report["cpu_ms"] = cpu.tv_sec * 1e3 + cpu.tv_nsec * 1e-6;
    timespec wall{};
    clock_gettime(CLOCK_MONOTONIC, &wall);
    report["wall_ms"] = (wall.tv_sec - wall_start.tv_sec) * 1e3 + (wall.tv_nsec - wall_start.tv_nsec) * 1e-6;
    if (holes) {
      const std::vector<dp::OrientedPoint> dense = dense_samples(bytes, model, result);
      nlohmann::json uncovered = nlohmann::json::array();
      if (result.levels.empty()) uncovered.push_back(dp::uncovered_samples(result.dps, dense).size());
      for (const dp::DpLevel& level : result.levels) uncovered.push_back(dp::uncovered_samples(level.dps, dense).size());
      report["dense"] = dense.size();
      report["uncovered"] = uncovered;
    }
    std::cout << report.dump() << "\n";
  } catch (const dp::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
