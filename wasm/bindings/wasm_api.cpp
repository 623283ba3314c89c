// The WebAssembly face of the core, shared by the browser worker and the node CLI.
// Every call answers an object: {ok: true, ...} or {ok: false, error: "<one line>"}.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <new>
#include <set>
#include <tuple>

#include "build_pipeline.h"
#include "dp_file.h"
#include "dp_file_v2.h"
#include "dp_json.h"
#include "input_error.h"

using emscripten::val;

namespace {

val bytes_to_js(const std::vector<uint8_t>& bytes) {
  // Copied out, so the JS side never holds a view into memory that may grow.
  return val::global("Uint8Array").new_(emscripten::typed_memory_view(bytes.size(), bytes.data()));
}

val failure(const std::string& message) {
  val r = val::object();
  r.set("ok", false);
  r.set("error", message);
  return r;
}

template <class F>
val guarded(const std::string& name, F&& f) {
  try {
    return f();
  } catch (const dp::InputError& e) {
    return failure(e.what());
  } catch (const std::bad_alloc&) {
    return failure(name + ": out of memory");
  } catch (const std::exception& e) {
    return failure(name + ": " + e.what());
  }
}

dp::BuildOptions options_from_js(const val& o) {
  dp::BuildOptions opt;
  if (o.isUndefined() || o.isNull()) return opt;
  if (o.hasOwnProperty("eps")) opt.eps = o["eps"].as<double>();
  if (o.hasOwnProperty("delta")) opt.delta = o["delta"].as<double>();
  if (o.hasOwnProperty("grid")) opt.grid = o["grid"].as<int>();
  if (o.hasOwnProperty("simplify")) opt.simplify = o["simplify"].as<bool>();
  if (o.hasOwnProperty("fit")) opt.fit = o["fit"].as<bool>();
  if (o.hasOwnProperty("levels")) opt.levels = o["levels"].as<int>();
  if (o.hasOwnProperty("neighbours")) opt.neighbour_ring = o["neighbours"].as<int>() == 24 ? 2 : 1;
  if (o.hasOwnProperty("curvature"))
    opt.curvature = o["curvature"].as<std::string>() == "taubin" ? dp::CurvatureEstimator::Taubin
                                                                 : dp::CurvatureEstimator::Quadric;
  return opt;
}

// build(bytes, name, options {eps, delta, grid, curvature, simplify, fit, neighbours: 8|24, raw, levels},
//       progress(stage, done, total))
//   → {ok, report (JSON text), file}
val build(const std::string& bytes, const std::string& name, val options, val progress) {
  return guarded(name, [&] {
    const dp::ProgressFn report_progress = [&](const char* stage, size_t done, size_t total) {
      if (progress.typeOf().as<std::string>() == "function")
        progress(std::string(stage), double(done), double(total));
    };
    dp::BuildResult result =
        dp::build_differential_points(bytes, name, options_from_js(options), report_progress);
    const bool raw = !options.isUndefined() && !options.isNull() && options.hasOwnProperty("raw") &&
                     options["raw"].as<bool>();
    size_t nodes = 0;
    const std::vector<uint8_t> file =
        dp::encode_build_file(result, raw ? dp::DpEncoding::Raw : dp::DpEncoding::Packed, &nodes);
    report_progress("encode", result.dps.size(), result.dps.size());
    val r = val::object();
    r.set("ok", true);
    r.set("report", dp::build_report_json(result, file.size(), nodes).dump());
    r.set("file", bytes_to_js(file));
    return r;
  });
}

// A version-2 file: the header with its levels and nodes; points, when asked, those of one level
// (level >= 0) or of the cut a viewer draws (level < 0, dp_node_table.h), each with its level;
// "incomplete" says why a file cut short stops where it does.
val inspect_hierarchy(const std::string& bytes, const std::string& name, bool points, int level) {
  const dp::DpHierarchyFile f = dp::read_dp_hierarchy_file(bytes, name);
  val r = val::object();
  r.set("ok", true);
  r.set("header", dp::dp_hierarchy_header_json(f, bytes.size()).dump());
  if (!f.incomplete.empty()) r.set("incomplete", name + ": the file is incomplete: " + f.incomplete);
  if (!points) return r;
  if (level >= int(f.levels.size())) throw dp::InputError(name + ": no level " + std::to_string(level));
  std::vector<uint32_t> shown;
  if (level < 0) {
    shown = dp::drawn_cut(f.nodes, f.present);
  } else {
    for (uint32_t i = 0; i < f.nodes.size(); ++i)
      if (f.present[i] && f.nodes[i].level == level) shown.push_back(i);
  }
  // A DP sits in every node its reach meets (dp_node_table.h): printed once per level.
  std::set<std::pair<int, std::tuple<int, int, int>>> printed;
  std::string lines;
  for (uint32_t i : shown) {
    for (const auto& d : f.node_dps[i]) {
      if (!printed.insert({f.nodes[i].level, {d.src.patch, d.src.i, d.src.j}}).second) continue;
      nlohmann::json j = dp::dp_point_json(d);
      j["level"] = f.nodes[i].level;
      lines += j.dump() + "\n";
    }
  }
  r.set("points", lines);
  return r;
}

// inspectLevel(bytes, name, level): inspect --points for version-2 files, level < 0 the cut.
val inspect_level(const std::string& bytes, const std::string& name, int level) {
  return guarded(name, [&] {
    if (dp::dp_file_version(bytes) != 2) throw dp::InputError(name + ": levels need a version-2 file");
    return inspect_hierarchy(bytes, name, true, level);
  });
}

// inspect(bytes, name, points) → {ok, header (JSON text), points (JSON lines) when asked}
val inspect(const std::string& bytes, const std::string& name, bool points) {
  return guarded(name, [&] {
    if (dp::dp_file_version(bytes) == 2) return inspect_hierarchy(bytes, name, points, -1);
    val r = val::object();
    r.set("ok", true);
    if (!points) {
      r.set("header", dp::dp_header_json(dp::read_dp_header(bytes, name), bytes.size()).dump());
      return r;
    }
    const dp::DpFile f = dp::read_dp_file(bytes, name);
    std::string lines;
    for (const auto& d : f.dps) lines += dp::dp_point_json(d).dump() + "\n";
    r.set("header", dp::dp_header_json(f.header, bytes.size()).dump());
    r.set("points", lines);
    return r;
  });
}

std::string version() { return DP_CORE_VERSION; }

}  // namespace

EMSCRIPTEN_BINDINGS(dpcore) {
  emscripten::function("build", &build);
  emscripten::function("inspect", &inspect);
  emscripten::function("inspectLevel", &inspect_level);
  emscripten::function("version", &version);
}
