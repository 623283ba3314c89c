// Simplification benchmark (paper §IV-C, Table I): per model, DPs before and after
// simplification, hole-freeness before and after (dense true-surface samples that no
// rectangle covers), the time of each stage and the peak memory.
//   simplify_bench [--grid N] [--eps E] [--delta-fraction F] [--shrink S] [--ring R]
//                  [--repeat K] [--fit] [--winding] [--markdown] <model>...
// Parametric models are simplified twice: from 8 (ring 1) and from 24 (ring 2) initial grid
// neighbours, or only from ring R with --ring; meshes from the one-ring. Stage times are the
// thread's CPU time, which a busy machine inflates less than wall time; the simplify stage
// includes the initial N(p), and with --repeat it is the median of K runs.
// --fit adds per model the builds with fitted rectangles (fit_extents), all samples and
// simplified: DPs without and with the fit, the summed rectangle area without the fit over
// that with it, holes on the same dense samples without / with the fit, and the fit stage's
// time (wall time, from the build's own stage clock).
// Mesh samples face their triangle's winding, except on triangles folded back against their
// vertices, which face their vertices' side; --winding counts those by winding too
// (coverage.h, SampleSide). --markdown prints the coverage rows, then the fit rows, as the
// markdown tables of docs/PARAMETERS.md.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "build_pipeline.h"
#include "coverage.h"
#include "input_error.h"
#include "mesh_curvature.h"
#include "mesh_reader.h"
#include "patch_readers.h"
#include "simplify.h"

namespace {

// Dense samples per patch side, relative to the build grid.
constexpr int kDenseFactor = 3;

bool markdown = false;
std::vector<std::string> markdown_fit_rows;  // printed after the coverage table

// 1234567 → "1,234,567"
std::string grouped(size_t n) {
  std::string digits = std::to_string(n), out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string format(const char* fmt, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // kilobytes on Linux
}

std::string extension(const std::string& name) {
  const auto dot = name.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : name.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::vector<dp::DifferentialPoint> subset(const std::vector<dp::DifferentialPoint>& dps,
                                          const std::vector<uint32_t>& keep) {
  std::vector<dp::DifferentialPoint> out;
  out.reserve(keep.size());
  for (uint32_t i : keep) out.push_back(dps[i]);
  return out;
}

double median(std::vector<double> xs) {
  std::sort(xs.begin(), xs.end());
  return xs[xs.size() / 2];
}

double rectangle_area(const std::vector<dp::DifferentialPoint>& dps) {
  double area = 0.0;
  for (const auto& d : dps) area += 4.0 * d.a * d.b;
  return area;
}

double stage_ms(const dp::BuildResult& build, const std::string& stage) {
  for (const auto& t : build.timings_ms)
    if (t.stage == stage) return t.ms;
  return 0.0;
}

// `all` is the build of every sample without the fit, which bench() has made already.
void bench_fit(const std::string& bytes, const std::string& name, dp::BuildOptions options,
               const dp::BuildResult& all, const std::vector<dp::OrientedPoint>& dense) {
  for (bool simplified : {false, true}) {
    options.simplify = simplified;
    options.fit = false;
    const dp::BuildResult plain = simplified ? dp::build_differential_points(bytes, name, options) : all;
    options.fit = true;
    const dp::BuildResult fitted = dp::build_differential_points(bytes, name, options);
    const double area_ratio = rectangle_area(plain.dps) / rectangle_area(fitted.dps);
    const size_t holes = dp::uncovered_samples(plain.dps, dense).size();
    const size_t holes_fitted = dp::uncovered_samples(fitted.dps, dense).size();
    if (markdown)
      markdown_fit_rows.push_back("| " + name + (simplified ? ", simplified" : ", all samples") + " | " +
                                  grouped(plain.dps.size()) + " | " + grouped(fitted.dps.size()) + " | " +
                                  format("%.2f", area_ratio) + "× | " + grouped(holes) + " / " +
                                  grouped(holes_fitted) + " | " + format("%.0f", stage_ms(fitted, "fit")) + " |");
    else
      std::printf("  fit %-13s %8zu %8zu %8.2fx %9zu %7zu %7zu %9.0f\n", simplified ? "simplified" : "all samples",
                  plain.dps.size(), fitted.dps.size(), area_ratio, dense.size(), holes, holes_fitted,
                  stage_ms(fitted, "fit"));
    std::fflush(stdout);
  }
}

void bench(const std::string& path, const dp::BuildOptions& options, double shrink, int only_ring,
           int repeat, bool fit, dp::SampleSide side) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw dp::InputError(path + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();
  const std::string name = path.substr(path.find_last_of('/') + 1);

  double t = cpu_ms();
  const dp::BuildResult build = dp::build_differential_points(bytes, name, options);
  const double build_ms = cpu_ms() - t;

  // The true surface, and the topology the initial N(p) comes from.
  std::vector<dp::OrientedPoint> dense;
  dp::TriMesh mesh;
  if (build.kind == dp::SourceKind::Parametric) {
    const auto patches = extension(name) == "bpt" ? dp::read_bpt(bytes, name) : dp::read_obj_freeform(bytes, name);
    dense = dp::dense_patch_samples(patches, kDenseFactor * build.grid);
  } else {
    dp::MeshReadReport report;
    mesh = dp::read_mesh(bytes, name, &report);
    dp::orient_outward(mesh);
    dense = dp::dense_mesh_samples(mesh, side);
  }
  t = cpu_ms();
  const std::vector<size_t> holes_before = dp::uncovered_samples(build.dps, dense);
  const double coverage_ms = cpu_ms() - t;

  const bool parametric = build.kind == dp::SourceKind::Parametric;
  const std::vector<int> rings = !parametric ? std::vector<int>{0}
                                 : only_ring > 0 ? std::vector<int>{only_ring}
                                                 : std::vector<int>{1, 2};
  for (int ring : rings) {
    std::vector<uint32_t> kept;
    std::vector<double> times;
    for (int r = 0; r < repeat; ++r) {
      t = cpu_ms();
      kept = parametric ? dp::simplify_parametric(build.dps, build.grid, ring, shrink)
                        : dp::simplify_mesh(build.dps, mesh, shrink);
      times.push_back(cpu_ms() - t);
    }
    const double simplify_ms = median(times);
    const std::vector<size_t> holes_after = dp::uncovered_samples(subset(build.dps, kept), dense);
    std::vector<size_t> opened;  // uncovered only after simplification
    std::set_difference(holes_after.begin(), holes_after.end(), holes_before.begin(), holes_before.end(),
                        std::back_inserter(opened));
    if (markdown)
      std::printf("| %s%s | %s | %s | %.2f× | %s | %s / %s |\n", name.c_str(),
                  parametric ? (ring == 1 ? ", 8 neighbours" : ", 24 neighbours") : "", grouped(build.dps.size()).c_str(),
                  grouped(kept.size()).c_str(), double(build.dps.size()) / double(kept.size()),
                  grouped(dense.size()).c_str(), grouped(holes_before.size()).c_str(),
                  grouped(holes_after.size()).c_str());
    else
      std::printf("%-19s %-6s %8zu %8zu %6.2fx %9zu %7zu %7zu %7zu %9.0f %8.0f %8.0f %7.0f\n",
                  name.c_str(), parametric ? (ring == 1 ? "8" : "24") : "1-ring", build.dps.size(),
                  kept.size(), double(build.dps.size()) / double(kept.size()), dense.size(),
                  holes_before.size(), holes_after.size(), opened.size(), build_ms, simplify_ms,
                  coverage_ms, peak_rss_mb());
    std::fflush(stdout);
  }
  if (fit) bench_fit(bytes, name, options, build, dense);
}

}  // namespace

int main(int argc, char** argv) {
  dp::BuildOptions options;
  options.simplify = false;  // simplified below, timed and checked on its own
  double shrink = dp::kSimplifyShrink;
  int ring = 0, repeat = 1;
  bool fit = false;
  dp::SampleSide side = dp::SampleSide::kUnfolded;
  std::vector<std::string> models;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--grid" && has_value) options.grid = std::atoi(argv[++i]);
    else if (arg == "--eps" && has_value) options.eps = std::atof(argv[++i]);
    else if (arg == "--delta-fraction" && has_value) options.delta_fraction = std::atof(argv[++i]);
    else if (arg == "--shrink" && has_value) shrink = std::atof(argv[++i]);
    else if (arg == "--ring" && has_value) ring = std::atoi(argv[++i]);
    else if (arg == "--repeat" && has_value) repeat = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--fit") fit = true;
    else if (arg == "--winding") side = dp::SampleSide::kWinding;
    else if (arg == "--markdown") markdown = true;
    else if (arg.rfind("--", 0) == 0) {
      std::fprintf(stderr, "simplify_bench: unknown flag %s\n", arg.c_str());
      return 2;
    } else models.push_back(arg);
  }
  if (models.empty()) {
    std::fprintf(stderr, "usage: simplify_bench [--grid N] [--eps E] [--delta-fraction F] [--shrink S] "
                         "[--ring R] [--repeat K] [--fit] [--winding] [--markdown] <model>...\n");
    return 2;
  }
  if (markdown)
    std::printf("| model | samples | after simplification | ratio | dense samples | uncovered before / after%s |\n"
                "|---|---:|---:|---:|---:|---|\n",
                side == dp::SampleSide::kWinding ? " (by winding)" : "");
  else {
    std::printf("eps %g, delta %g x bbox diagonal, grid %d, shrink %g; holes: dense samples no "
                "rectangle covers, before / after / only after (mesh samples facing %s); "
                "ms: thread CPU time\n",
                options.eps, options.delta_fraction, options.grid, shrink,
                side == dp::SampleSide::kUnfolded ? "their winding, folded faces their vertices"
                                                 : "their winding");
    std::printf("%-19s %-6s %8s %8s %7s %9s %7s %7s %7s %9s %8s %8s %7s\n", "model", "N(p)", "samples",
                "kept", "ratio", "dense", "holes0", "holes1", "opened", "build_ms", "simp_ms", "cov_ms",
                "peakMB");
    if (fit)
      std::printf("  fit %-13s %8s %8s %9s %9s %7s %7s %9s\n", "build", "DPs", "fitted", "area", "dense",
                  "holes", "fitted", "fit_ms");
  }
  int status = 0;
  for (const std::string& model : models) {
    try {
      bench(model, options, shrink, ring, repeat, fit, side);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      status = 1;
    }
  }
  if (markdown && fit) {
    std::printf("\n| build | DPs | DPs, fitted | area ratio | uncovered before / after fit | fit ms |\n"
                "|---|---:|---:|---:|---|---:|\n");
    for (const std::string& row : markdown_fit_rows) std::printf("%s\n", row.c_str());
  }
  return status;
}
