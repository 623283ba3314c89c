// The WebAssembly face of the core, shared by the browser worker and the node CLI.
// Every call answers an object: {ok: true, ...} or {ok: false, error: "<one line>"}.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <new>

#include "build_pipeline.h"
#include "dp_file.h"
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
  if (o.hasOwnProperty("neighbours")) opt.neighbour_ring = o["neighbours"].as<int>() == 24 ? 2 : 1;
  if (o.hasOwnProperty("curvature"))
    opt.curvature = o["curvature"].as<std::string>() == "taubin" ? dp::CurvatureEstimator::Taubin
                                                                 : dp::CurvatureEstimator::Quadric;
  return opt;
}

// build(bytes, name, options {eps, delta, grid, curvature, simplify, fit, neighbours: 8|24, raw},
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
    const std::vector<uint8_t> file = dp::encode_build(result, raw ? dp::DpEncoding::Raw : dp::DpEncoding::Packed);
    report_progress("encode", result.dps.size(), result.dps.size());
    val r = val::object();
    r.set("ok", true);
    r.set("report", dp::build_report_json(result, file.size()).dump());
    r.set("file", bytes_to_js(file));
    return r;
  });
}

// inspect(bytes, name, points) → {ok, header (JSON text), points (JSON lines) when asked}
val inspect(const std::string& bytes, const std::string& name, bool points) {
  return guarded(name, [&] {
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
  emscripten::function("version", &version);
}
