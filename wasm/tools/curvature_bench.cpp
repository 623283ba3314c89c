// Accuracy and speed of the mesh curvature estimators on analytic meshes.
//
//   curvature_bench [--sizes 5000,20000,80000] [--time-vertices 134359] [--out DIR]
//
// For each shape (sphere, ellipsoid, torus, open cylinder, saddle), regular, jittered and
// irregular (jittered by 0.3 and 0.7 of a cell: analytic_meshes.h), at each size: orient_outward, then taubin_curvature and quadric_curvature, and a table
// of relative RMS error of the signed (kmax, kmin), the quadric's worst vertex (relative
// error, analytic_meshes.h), the median kmax-direction error and the CPU time. Then both estimators' time on one jittered ellipsoid of --time-vertices.
// With --out, each mesh is written as DIR/NAME.obj (after orientation) with
// DIR/NAME.tsv, one row per vertex:
//   excluded kmax* kmin* dmax*(3) | taubin kmax kmin dmax(3) | quadric kmax kmin dmax(3)
// and DIR/manifest.tsv listing NAME shape kind target vertices taubin_ms quadric_ms (CPU), for
// bench/curvature_accuracy.py to add libigl on the same meshes.
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "../tests/analytic_meshes.h"
#include "mesh_curvature.h"

namespace {

using dp::analytic::AnalyticMesh;

// Process CPU time, not wall time: the build machines are shared, and the estimators
// are single-threaded.
template <class F>
double cpu_ms(F&& f) {
  const std::clock_t t0 = std::clock();
  f();
  return 1000.0 * double(std::clock() - t0) / CLOCKS_PER_SEC;
}

void write_mesh(const std::filesystem::path& dir, const std::string& name, const AnalyticMesh& m,
                const std::vector<dp::PrincipalFrame>& taubin, const std::vector<dp::PrincipalFrame>& quadric) {
  std::ofstream(dir / (name + ".obj")) << dp::analytic::obj_text(m.mesh);
  char line[256];
  const std::vector<bool> skip = dp::analytic::near_border(m.mesh, dp::analytic::kBorderRings);
  std::ofstream tsv(dir / (name + ".tsv"));
  for (size_t i = 0; i < m.exact.size(); ++i) {
    const auto& x = m.exact[i];
    tsv << int(skip[i]);
    std::snprintf(line, sizeof line, " %.10g %.10g %.8f %.8f %.8f", x.kmax, x.kmin, x.dmax.x(), x.dmax.y(), x.dmax.z());
    tsv << line;
    for (const auto* frames : {&taubin, &quadric}) {
      double kmax, kmin;
      dp::Vec3 d;
      dp::analytic::max_min((*frames)[i], kmax, kmin, d);
      std::snprintf(line, sizeof line, " %.10g %.10g %.8f %.8f %.8f", kmax, kmin, d.x(), d.y(), d.z());
      tsv << line;
    }
    tsv << '\n';
  }
}

std::string dir_cell(const dp::analytic::CurvatureError& e) {
  if (e.dir_vertices == 0) return "-";
  char s[32];
  std::snprintf(s, sizeof s, "%.2f", e.median_dir_deg);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes{5000, 20000, 80000};
  int time_vertices = 134359;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--sizes" && i + 1 < argc) {
      sizes.clear();
      std::stringstream ss(argv[++i]);
      for (std::string t; std::getline(ss, t, ',');) sizes.push_back(std::stoi(t));
    } else if (a == "--time-vertices" && i + 1 < argc) {
      time_vertices = std::stoi(argv[++i]);
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--sizes N,N,...] [--time-vertices N] [--out DIR]\n", argv[0]);
      return 2;
    }
  }
  std::ofstream manifest;
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    manifest.open(std::filesystem::path(out) / "manifest.tsv");
  }

  using Make = std::function<AnalyticMesh(int, bool, double)>;
  const std::vector<Make> shapes{
      [](int n, bool j, double r) { return dp::analytic::sphere(1.0, n, j, 1, r); },
      [](int n, bool j, double r) { return dp::analytic::ellipsoid(dp::Vec3(1.0, 0.7, 0.5), n, j, 1, r); },
      [](int n, bool j, double r) { return dp::analytic::torus(1.0, 0.4, n, j, 1, r); },
      [](int n, bool j, double r) { return dp::analytic::cylinder(1.0, 2.0, n, j, 1, r); },
      [](int n, bool j, double r) { return dp::analytic::saddle(1.0, n, j, 1, r); },
  };
  struct Kind {
    const char* name;
    bool jittered;
    double jitter;
  };
  const Kind kinds[] = {{"regular", false, 0.0},
                        {"jittered", true, dp::analytic::kJitter},
                        {"irregular", true, dp::analytic::kIrregular}};

  std::printf("%-9s %-9s %6s %7s | %8s %8s %8s | %8s %8s | %8s %8s\n", "shape", "mesh", "target", "verts",
              "taubin", "quadric", "quadric", "taub.dir", "quad.dir", "taub.cpu", "quad.cpu");
  std::printf("%-9s %-9s %6s %7s | %8s %8s %8s | %8s %8s | %8s %8s\n", "", "", "", "", "relRMS%", "relRMS%",
              "max%", "med.deg", "med.deg", "ms", "ms");
  for (const Make& make : shapes) {
    for (const Kind& k : kinds) {
      for (int n : sizes) {
        AnalyticMesh m = make(n, k.jittered, k.jitter);
        dp::orient_outward(m.mesh);
        std::vector<dp::PrincipalFrame> taubin, quadric;
        const double tt = cpu_ms([&] { taubin = dp::taubin_curvature(m.mesh); });
        const double tq = cpu_ms([&] { quadric = dp::quadric_curvature(m.mesh); });
        const auto et = dp::analytic::curvature_error(m, taubin);
        const auto eq = dp::analytic::curvature_error(m, quadric);
        const char* kind = k.name;
        std::printf("%-9s %-9s %6d %7zu | %8.3f %8.3f %8.3g | %8s %8s | %8.1f %8.1f\n", m.shape.c_str(), kind, n,
                    m.mesh.n_vertices(), 100.0 * et.rel_rms, 100.0 * eq.rel_rms, 100.0 * eq.rel_max,
                    dir_cell(et).c_str(), dir_cell(eq).c_str(), tt, tq);
        std::fflush(stdout);
        if (!out.empty()) {
          const std::string name = m.shape + "_" + kind + "_" + std::to_string(n);
          write_mesh(out, name, m, taubin, quadric);
          manifest << name << '\t' << m.shape << '\t' << kind << '\t' << n << '\t' << m.mesh.n_vertices() << '\t'
                   << tt << '\t' << tq << '\n';
        }
      }
    }
  }

  if (time_vertices > 0) {
    AnalyticMesh m = dp::analytic::ellipsoid(dp::Vec3(1.0, 0.7, 0.5), time_vertices, true);
    const double to = cpu_ms([&] { dp::orient_outward(m.mesh); });
    const double tt = cpu_ms([&] { dp::taubin_curvature(m.mesh); });
    const double tq = cpu_ms([&] { dp::quadric_curvature(m.mesh); });
    std::printf("\nCPU time, jittered ellipsoid, %zu vertices: orient_outward %.1f ms, taubin %.1f ms, quadric %.1f ms\n",
                m.mesh.n_vertices(), to, tt, tq);
  }
  return 0;
}
