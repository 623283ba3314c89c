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
#include "neighbour_distances.h"
#include "reference_geometry.h"

using emscripten::val;

namespace {

val bytes_to_js(const std::vector<uint8_t>& bytes) {
  // Copied out, so the JS side never holds a view into memory that may grow.
  return val::global("Uint8Array").new_(emscripten::typed_memory_view(bytes.size(), bytes.data()));
}

// One copy out of the module's memory (which may grow, and move, later), as its own
// typed array: Float32Array for float, Uint32Array for uint32_t.
template <class T>
val typed_array_to_js(const std::vector<T>& v) {
  return val(emscripten::typed_memory_view(v.size(), v.data())).call<val>("slice");
}

// One copy into the module's memory, through a view of the vector (TypedArray.set converts
// the element type: a Uint16Array index or a Float64Array position is taken as it is).
template <class T>
std::vector<T> typed_array_from_js(const val& a, const std::string& what) {
  if (!val::global("ArrayBuffer").call<bool>("isView", a) || a.instanceof(val::global("DataView")))
    throw dp::InputError(what + " must be a typed array");
  std::vector<T> out(a["length"].as<size_t>());
  val(emscripten::typed_memory_view(out.size(), out.data())).call<void>("set", a);
  return out;
}

// {position: Float32Array, normal: Float32Array, index: Uint32Array, doubleSided}
val reference_to_js(const dp::ReferenceGeometry& g) {
  val r = val::object();
  r.set("position", typed_array_to_js(g.positions));
  r.set("normal", typed_array_to_js(g.normals));
  r.set("index", typed_array_to_js(g.indices));
  r.set("doubleSided", g.double_sided);
  return r;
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
  if (o.hasOwnProperty("reference")) opt.reference = o["reference"].as<bool>();
  if (o.hasOwnProperty("levels")) opt.levels = o["levels"].as<int>();
  if (o.hasOwnProperty("tileSize")) opt.tile_size = o["tileSize"].as<double>();
  if (o.hasOwnProperty("nodeDps")) opt.node_dps = size_t(o["nodeDps"].as<double>());
  if (o.hasOwnProperty("memoryLimit")) opt.memory_limit = size_t(o["memoryLimit"].as<double>());
  if (o.hasOwnProperty("workers")) opt.workers = o["workers"].as<int>();
  if (o.hasOwnProperty("neighbours")) opt.neighbour_ring = o["neighbours"].as<int>() == 24 ? 2 : 1;
  if (o.hasOwnProperty("curvature"))
    opt.curvature = o["curvature"].as<std::string>() == "taubin" ? dp::CurvatureEstimator::Taubin
                                                                 : dp::CurvatureEstimator::Quadric;
  return opt;
}

// A file in JS read a slice at a time: { size, read(offset, length) → Uint8Array } (a File
// through FileReaderSync in the worker, a file descriptor in the CLI).
class JsByteSource final : public dp::ByteSource {
 public:
  JsByteSource(val src, const std::string& name)
      : src_(std::move(src)), size_(size_t(src_["size"].as<double>())), name_(name) {}
  size_t size() const override { return size_; }
  void read(size_t offset, size_t n, char* dst) override {
    const val chunk = src_.call<val>("read", double(offset), double(n));
    if (chunk.isNull() || chunk.isUndefined() || chunk["length"].as<double>() != double(n))
      throw dp::InputError(name_ + ": could not read bytes " + std::to_string(offset) + "–" +
                           std::to_string(offset + n) + " of the file (did it change while it was read?)");
    val(emscripten::typed_memory_view(n, reinterpret_cast<uint8_t*>(dst))).call<void>("set", chunk);
  }

 private:
  val src_;
  size_t size_;
  std::string name_;
};

// The bytes of a typed array, copied once (embind's std::string conversion copies twice).
std::string bytes_from_js(const val& a) {
  std::string out(a["length"].as<size_t>(), '\0');
  val(emscripten::typed_memory_view(out.size(), reinterpret_cast<uint8_t*>(out.data()))).call<void>("set", a);
  return out;
}

// build(input, name, options {eps, delta, grid, curvature, simplify, fit, neighbours: 8|24, raw,
//       compress, reference, levels, tileSize, workers, nodeDps, memoryLimit (bytes)},
//       progress(stage, done, total))
//   input: the file's bytes (Uint8Array); the file as a source { size, read(offset, length) }
//   (JsByteSource); or a triangle mesh {position, index} (typed arrays: x, y, z per vertex,
//   three vertex numbers per triangle; glTF and Draco unpacked by the page)
//   → {ok, report (JSON text), file, reference (reference_to_js) when options.reference}
val build(val input, const std::string& name, val options, val progress) {
  return guarded(name, [&] {
    const dp::ProgressFn report_progress = [&](const char* stage, size_t done, size_t total) {
      if (progress.typeOf().as<std::string>() == "function")
        progress(std::string(stage), double(done), double(total));
    };
    const dp::BuildOptions opt = options_from_js(options);
    const bool object = input.typeOf().as<std::string>() == "object" && !input.isNull() &&
                        !val::global("ArrayBuffer").call<bool>("isView", input);
    dp::BuildResult result;
    if (object && input.hasOwnProperty("position")) {
      result = dp::build_differential_points(typed_array_from_js<float>(input["position"], name + ": position"),
                                             typed_array_from_js<uint32_t>(input["index"], name + ": index"), name,
                                             opt, report_progress);
    } else if (object && input["read"].typeOf().as<std::string>() == "function") {
      JsByteSource src(input, name);
      result = dp::build_differential_points(src, name, opt, report_progress);
    } else if (input.instanceof(val::global("Uint8Array"))) {
      result = dp::build_differential_points_owning(bytes_from_js(input), name, opt, report_progress);
    } else {
      result = dp::build_differential_points_owning(input.as<std::string>(), name, opt, report_progress);
    }
    const auto flag = [&](const char* key) {
      return !options.isUndefined() && !options.isNull() && options.hasOwnProperty(key) && options[key].as<bool>();
    };
    const dp::DpEncoding encoding =
        flag("raw") ? dp::DpEncoding::Raw : flag("compress") ? dp::DpEncoding::Compressed : dp::DpEncoding::Packed;
    size_t nodes = 0;
    const std::vector<uint8_t> file = dp::encode_build_file(result, encoding, &nodes);
    report_progress("encode", result.dps.size(), result.dps.size());
    val r = val::object();
    r.set("ok", true);
    r.set("report", dp::build_report_json(result, encoding, file.size(), nodes).dump());
    r.set("file", bytes_to_js(file));
    if (opt.reference) r.set("reference", reference_to_js(result.reference));
    return r;
  });
}

// referenceGeometry(bytes, name) → {ok, reference}: the model's reference geometry alone.
val reference_geometry(const std::string& bytes, const std::string& name) {
  return guarded(name, [&] {
    val r = val::object();
    r.set("ok", true);
    r.set("reference", reference_to_js(dp::read_reference_geometry(bytes, name)));
    return r;
  });
}

// kthNeighbourDistances(position (typed array, x, y, z per point), k) → {ok, distances
// (Float32Array)}: the splat radii (neighbour_distances.h).
val kth_neighbour_distances(val position, int k) {
  return guarded("kthNeighbourDistances", [&] {
    val r = val::object();
    r.set("ok", true);
    r.set("distances", typed_array_to_js(dp::kth_neighbour_distances(typed_array_from_js<float>(position, "position"), k)));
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
  emscripten::function("referenceGeometry", &reference_geometry);
  emscripten::function("kthNeighbourDistances", &kth_neighbour_distances);
  emscripten::function("inspectLevel", &inspect_level);
  emscripten::function("version", &version);
}
