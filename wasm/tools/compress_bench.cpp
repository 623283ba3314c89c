// Bytes and decode errors of the compressed encoding against the packed one, per model:
//   compress_bench [--no-fit] [--levels N] <model or raw .dp>...
// Builds each model as `diffpoints build <model> --fit` does (simplified), or takes the DPs of
// a raw .dp file (`build --raw`: the built values as f32, to try the coding again without
// building), writes it packed
// and compressed, decodes both and prints one JSON line a model: DPs, bytes and B/DP of
// each encoding, and the compressed decode's worst errors against the built DPs (position in
// 16-bit steps of the box, u as an axis and n in degrees, ku relative), with the packed
// decode's beside them, and the native decode time of each file (best of five).
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <tuple>

#include "build_pipeline.h"
#include "dp_file.h"
#include "dp_file_v2.h"
#include "dp_json.h"
#include "input_error.h"

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

struct Errors {
  double position = 0, u = 0, n = 0, ku = 0;
};

using Key = std::tuple<int, int, int>;
Key key_of(const dp::DifferentialPoint& d) { return {d.src.patch, d.src.i, d.src.j}; }

Errors errors(const std::vector<dp::DifferentialPoint>& built, const std::vector<dp::DifferentialPoint>& decoded,
              const dp::BuildResult& b) {
  std::map<Key, const dp::DifferentialPoint*> by_source;
  for (const auto& d : built) by_source[key_of(d)] = &d;
  const dp::Vec3 lo = b.bbox_min.cast<float>().cast<double>(), hi = b.bbox_max.cast<float>().cast<double>();
  const dp::Vec3 step = (hi - lo) / 65535.0;
  Errors e;
  for (const auto& d : decoded) {
    const dp::DifferentialPoint& t = *by_source.at(key_of(d));
    for (int c = 0; c < 3; ++c)
      if (step[c] > 0) e.position = std::max(e.position, std::abs(d.x[c] - t.x[c]) / step[c]);
    e.u = std::max(e.u, std::atan2(d.frame.u.cross(t.frame.u).norm(), std::abs(d.frame.u.dot(t.frame.u))) * kDeg);
    e.n = std::max(e.n, std::atan2(d.frame.n.cross(t.frame.n).norm(), d.frame.n.dot(t.frame.n)) * kDeg);
    if (t.frame.ku != 0) e.ku = std::max(e.ku, std::abs(d.frame.ku - t.frame.ku) / std::abs(t.frame.ku));
  }
  return e;
}

nlohmann::json errors_json(const Errors& e) {
  return {{"position_steps", e.position}, {"u_deg", e.u}, {"n_deg", e.n}, {"ku_rel", e.ku}};
}

// Every DP of a file, flat or hierarchy (level 0's nodes), and the best of five decode times
// (a loaded machine shows in the others).
std::vector<dp::DifferentialPoint> decode(const std::vector<uint8_t>& file, double& ms) {
  const std::string_view bytes(reinterpret_cast<const char*>(file.data()), file.size());
  std::vector<dp::DifferentialPoint> dps;
  ms = INFINITY;
  for (int round = 0; round < 5; ++round) {
    const auto t0 = std::chrono::steady_clock::now();
    dps.clear();
    if (dp::dp_file_version(bytes) == 2) {
      const dp::DpHierarchyFile f = dp::read_dp_hierarchy_file(bytes, "bench.dp");
      for (size_t i = 0; i < f.nodes.size(); ++i)
        if (f.nodes[i].level == 0) dps.insert(dps.end(), f.node_dps[i].begin(), f.node_dps[i].end());
    } else {
      dps = dp::read_dp_file(bytes, "bench.dp").dps;
    }
    ms = std::min(ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return dps;
}

// A raw file's DPs as the build that wrote them (one level): what write_dp_file needs.
dp::BuildResult build_of_raw_file(const std::string& bytes, const std::string& name) {
  dp::DpFile f = dp::read_dp_file(bytes, name);
  if (f.header.encoding != dp::DpEncoding::Raw) throw dp::InputError(name + ": not a raw .dp file (build --raw)");
  dp::BuildResult b;
  b.kind = f.header.source;
  b.samples = f.header.sample_count;
  b.grid = f.header.grid;
  b.eps = f.header.eps;
  b.delta = f.header.delta;
  b.bbox_min = f.header.bbox_min.cast<double>();
  b.bbox_max = f.header.bbox_max.cast<double>();
  b.dps = std::move(f.dps);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  dp::BuildOptions options;
  options.fit = true;
  std::vector<std::string> models;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-fit") options.fit = false;
    else if (a == "--levels" && i + 1 < argc) options.levels = std::atoi(argv[++i]);
    else models.push_back(a);
  }
  if (models.empty()) {
    std::fprintf(stderr, "usage: compress_bench [--no-fit] [--levels N] <model or raw .dp>...\n");
    return 2;
  }
  for (const std::string& model : models) {
    std::ifstream in(model, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    try {
      const bool raw = model.size() > 3 && model.compare(model.size() - 3, 3, ".dp") == 0;
      dp::BuildResult b = raw ? build_of_raw_file(buffer.str(), model)
                              : dp::build_differential_points(buffer.str(), model, options);
      const std::vector<dp::DifferentialPoint>& built = b.levels.empty() ? b.dps : b.levels.front().dps;
      nlohmann::json j{{"model", model}, {"dps", built.size()}};
      for (const dp::DpEncoding enc : {dp::DpEncoding::Packed, dp::DpEncoding::Compressed}) {
        const char* name = enc == dp::DpEncoding::Packed ? "packed" : "compressed";
        const std::vector<uint8_t> file = dp::encode_build_file(b, enc);
        double ms = 0;
        const std::vector<dp::DifferentialPoint> decoded = decode(file, ms);
        j[name] = {{"bytes", file.size()},
                   {"bytes_per_dp", double(file.size()) / double(built.size())},
                   {"decode_ms", ms},
                   {"decode_mdps_per_s", double(built.size()) / ms / 1e3},
                   {"errors", errors_json(errors(built, decoded, b))}};
      }
      std::cout << j.dump() << std::endl;
    } catch (const dp::InputError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
  }
  return 0;
}
