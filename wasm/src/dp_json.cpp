#include "dp_json.h"

#include "peak_memory.h"

namespace dp {

namespace {
nlohmann::json vec_json(const Vec3& v) { return {v[0], v[1], v[2]}; }
nlohmann::json rgb_json(const Rgb8& c) { return {c[0], c[1], c[2]}; }
const char* source_name(SourceKind k) { return k == SourceKind::Mesh ? "mesh" : "parametric"; }
}  // namespace

const char* encoding_name(DpEncoding e) {
  return e == DpEncoding::Raw ? "raw" : e == DpEncoding::Packed ? "packed" : "compressed";
}

nlohmann::json build_report_json(const BuildResult& build, DpEncoding encoding, size_t file_bytes, size_t nodes) {
  nlohmann::json j;
  j["source"] = source_name(build.kind);
  j["samples"] = build.samples;
  j["dps"] = build.dps.size();
  j["dps_before"] = build.samples;
  j["dps_after"] = build.dps.size();
  j["bytes"] = file_bytes;
  j["encoding"] = encoding_name(encoding);
  j["bytes_per_dp"] = build.dps.empty() ? 0.0 : double(file_bytes) / double(build.dps.size());
  j["eps"] = build.eps;
  j["delta"] = build.delta;
  j["bbox"] = {vec_json(build.bbox_min), vec_json(build.bbox_max)};
  if (build.kind == SourceKind::Parametric) {
    j["patches"] = build.patches;
    j["grid"] = build.grid;
  } else {
    const MeshReadReport& m = build.mesh_report;
    j["mesh"] = {{"vertices", m.vertices},
                 {"faces", m.faces},
                 {"degenerate_faces", m.degenerate_faces},
                 {"duplicate_faces", m.duplicate_faces},
                 {"nonmanifold_faces", m.nonmanifold_faces},
                 {"isolated_vertices", m.isolated_vertices},
                 {"has_colors", m.has_colors},
                 {"notes", m.notes}};
    size_t enlarged = 0;
    for (const auto& d : build.dps) enlarged += d.explicit_size;
    j["enlarged_dps"] = enlarged;
  }
  j["fit_dropped"] = build.fit_dropped;
  nlohmann::json t = nlohmann::json::object();
  for (const auto& s : build.timings_ms) t[s.stage] = s.ms;
  j["timings_ms"] = t;
  j["levels"] = build.levels.empty() ? size_t(1) : build.levels.size();
  j["nodes"] = nodes;
  j["peak_memory_bytes"] = peak_memory_bytes();
  j["workers"] = build.workers;
  if (!build.levels.empty()) {
    nlohmann::json levels = nlohmann::json::array(), steps = nlohmann::json::array();
    for (size_t k = 0; k < build.levels.size(); ++k) {
      nlohmann::json l = {{"delta", build.levels[k].delta}, {"eps", level_eps(build.eps, int(k))},
                          {"dps", build.levels[k].dps.size()}};
      if (k < build.level_fit_dropped.size()) l["fit_dropped"] = build.level_fit_dropped[k];
      levels.push_back(l);
    }
    for (const HierarchyStep& s : build.steps)
      steps.push_back({{"delta", s.delta}, {"dps", s.dps}, {"ms", s.ms}, {"tile_size", s.tile_size},
                       {"tiles", s.tiles.tiles}, {"seam_added", s.tiles.seam_added},
                       {"holes_mended", s.tiles.holes_mended}, {"holes_unmended", s.tiles.holes_unmended},
                       {"seam_uncovered", s.tiles.seam_uncovered}});
    j["hierarchy"] = {{"start_doublings", build.start_doublings}, {"levels", levels}, {"steps", steps}};
  }
  return j;
}

nlohmann::json dp_header_json(const DpFileHeader& h, size_t file_bytes) {
  return {{"version", h.version},
          {"encoding", encoding_name(h.encoding)},
          {"source", source_name(h.source)},
          {"dps", h.dp_count},
          {"samples", h.sample_count},
          {"chunks", h.chunk_count},
          {"grid", h.grid},
          {"flags", h.flags},
          {"bbox", {vec_json(h.bbox_min.cast<double>()), vec_json(h.bbox_max.cast<double>())}},
          {"eps", h.eps},
          {"delta", h.delta},
          {"materials", h.materials.size()},
          {"bytes", file_bytes},
          {"bytes_per_dp", h.dp_count ? double(file_bytes) / h.dp_count : 0.0}};
}

nlohmann::json dp_hierarchy_header_json(const DpHierarchyFile& f, size_t file_bytes) {
  nlohmann::json j = dp_header_json(f.header, file_bytes);
  nlohmann::json levels = nlohmann::json::array(), nodes = nlohmann::json::array();
  for (const DpLevelInfo& l : f.levels) levels.push_back({{"delta", l.delta}, {"dps", l.dp_count}});
  for (size_t i = 0; i < f.nodes.size(); ++i) {
    const DpNode& n = f.nodes[i];
    nodes.push_back({{"level", n.level},
                     {"parent", n.parent == kNoParent ? nlohmann::json(nullptr) : nlohmann::json(n.parent)},
                     {"offset", n.offset},
                     {"bytes", n.bytes},
                     {"dps", n.dp_count},
                     {"chunks", n.chunk_count},
                     {"box", {vec_json(n.box_min.cast<double>()), vec_json(n.box_max.cast<double>())}},
                     {"present", bool(f.present[i])}});
  }
  j["levels"] = levels;
  j["nodes"] = nodes;
  j["complete"] = f.incomplete.empty();
  if (!f.incomplete.empty()) j["incomplete"] = f.incomplete;
  return j;
}

nlohmann::json dp_point_json(const DifferentialPoint& d) {
  nlohmann::json src = d.src.patch < 0 ? nlohmann::json(d.src.i)
                                       : nlohmann::json{d.src.patch, d.src.i, d.src.j};
  return {{"src", src},
          {"x", vec_json(d.x)},
          {"u", vec_json(d.frame.u)},
          {"v", vec_json(d.frame.v)},
          {"n", vec_json(d.frame.n)},
          {"ku", d.frame.ku},
          {"kv", d.frame.kv},
          {"a", d.a},
          {"b", d.b},
          {"sized", d.explicit_size},
          {"diffuse", rgb_json(d.material.diffuse)},
          {"specular", rgb_json(d.material.specular)}};
}

}  // namespace dp
