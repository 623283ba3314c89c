#include "dp_file_v2.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "crc32.h"
#include "input_error.h"

namespace dp {

namespace {

constexpr char kMagic[4] = {'D', 'P', 'T', 'S'};
constexpr size_t kLevelBytes = 8;
constexpr uint32_t kNoMaterial = 0xFFFFFFFFu;

// Little-endian appends and reads (every target we build for is little-endian).
struct Out {
  std::vector<uint8_t> bytes;
  template <class T>
  void put(T v) {
    const auto* b = reinterpret_cast<const uint8_t*>(&v);
    bytes.insert(bytes.end(), b, b + sizeof(T));
  }
};

template <class T>
T get(std::string_view bytes, size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof(T));
  return v;
}

size_t header_size(size_t materials, size_t levels, size_t nodes) {
  return kDpHeaderBytes + 6 * materials + 4 + kLevelBytes * levels + 4 + kDpNodeBytes * nodes + 4;
}

// The 64 bytes both versions share, version and counts as given.
void put_common_header(Out& w, uint16_t version, const DpFileHeader& h, uint32_t header_bytes) {
  w.bytes.insert(w.bytes.end(), kMagic, kMagic + 4);
  w.put<uint16_t>(version);
  w.put<uint8_t>(uint8_t(h.encoding));
  w.put<uint8_t>(h.source == SourceKind::Mesh ? 0 : 1);
  w.put<uint32_t>(h.dp_count);
  w.put<uint32_t>(h.sample_count);
  w.put<uint32_t>(h.chunk_count);
  w.put<uint16_t>(h.grid);
  w.put<uint16_t>(h.flags);
  for (int a = 0; a < 3; ++a) w.put<float>(h.bbox_min[a]);
  for (int a = 0; a < 3; ++a) w.put<float>(h.bbox_max[a]);
  w.put<float>(h.eps);
  w.put<float>(h.delta);
  w.put<uint32_t>(uint32_t(h.materials.size()));
  w.put<uint32_t>(header_bytes);
  for (const Material& m : h.materials) {
    for (uint8_t c : m.diffuse) w.put<uint8_t>(c);
    for (uint8_t c : m.specular) w.put<uint8_t>(c);
  }
}

// A node's chunks as the version-1 writer makes them for its DPs alone (sizes against the
// level's delta), material indices moved into the file's table and checksums redone.
struct NodeBytes {
  std::vector<uint8_t> chunks;
  uint32_t chunk_count = 0;
  uint16_t flags = 0;
};

NodeBytes node_bytes(const BuildResult& build, const std::vector<DifferentialPoint>& dps, double delta,
                     DpEncoding encoding, const std::vector<Material>& table, bool sized) {
  BuildResult part;
  part.kind = build.kind;
  part.grid = build.grid;
  part.samples = build.samples;
  part.eps = build.eps;
  part.delta = delta;
  part.bbox_min = build.bbox_min;
  part.bbox_max = build.bbox_max;
  part.dps = dps;
  const std::vector<uint8_t> file = write_dp_file(part, encoding, sized);
  const std::string_view v1(reinterpret_cast<const char*>(file.data()), file.size());
  NodeBytes out;
  out.chunk_count = get<uint32_t>(v1, 16);
  out.flags = get<uint16_t>(v1, 22);
  const uint32_t local_materials = get<uint32_t>(v1, 56);
  const uint32_t header_bytes = get<uint32_t>(v1, 60);
  std::vector<uint32_t> global(local_materials);
  for (uint32_t m = 0; m < local_materials; ++m) {
    Material mat;
    std::memcpy(mat.diffuse.data(), v1.data() + kDpHeaderBytes + 6 * m, 3);
    std::memcpy(mat.specular.data(), v1.data() + kDpHeaderBytes + 6 * m + 3, 3);
    global[m] = uint32_t(std::find(table.begin(), table.end(), mat) - table.begin());
  }
  out.chunks.assign(file.begin() + header_bytes, file.end());
  for (size_t at = 0; at < out.chunks.size();) {
    uint32_t payload, material;
    std::memcpy(&payload, &out.chunks[at], 4);
    std::memcpy(&material, &out.chunks[at + 8], 4);
    if (material != kNoMaterial) {
      std::memcpy(&out.chunks[at + 8], &global[material], 4);
      const uint32_t crc = crc32(&out.chunks[at + kDpChunkHeaderBytes], payload, crc32(&out.chunks[at], 16));
      std::memcpy(&out.chunks[at + 16], &crc, 4);
    }
    at += kDpChunkHeaderBytes + payload;
  }
  return out;
}

[[noreturn]] void fail(const std::string& name, const std::string& what, size_t at) {
  throw InputError(name + ": " + what + " (at byte " + std::to_string(at) + ")");
}

}  // namespace

uint16_t dp_file_version(std::string_view bytes) {
  if (bytes.size() < 6 || std::memcmp(bytes.data(), kMagic, 4) != 0) return 0;
  return get<uint16_t>(bytes, 4);
}

std::vector<uint8_t> write_dp_hierarchy_file(const BuildResult& build, DpEncoding encoding, size_t* node_count) {
  std::vector<std::vector<DifferentialPoint>> levels;
  for (const DpLevel& l : build.levels) levels.push_back(l.dps);
  std::vector<DpNode> nodes;
  std::vector<std::vector<uint32_t>> members;
  build_node_table(levels, build.bbox_min, build.bbox_max, nodes, members,
                   build.node_dps > 0 ? build.node_dps : kNodeTargetDps);

  DpFileHeader h;
  h.encoding = encoding;
  h.source = build.kind;
  h.sample_count = uint32_t(build.samples);
  h.grid = uint16_t(build.kind == SourceKind::Parametric ? build.grid : 0);
  h.bbox_min = build.bbox_min.cast<float>();
  h.bbox_max = build.bbox_max.cast<float>();
  h.eps = float(build.eps);
  h.delta = float(build.levels.front().delta);
  // Level 0's materials first; a fitted hierarchy's coarser levels may keep a DP that level
  // 0's fit dropped (fit_levels.h), so every level is looked through.
  if (encoding != DpEncoding::Raw)
    for (const std::vector<DifferentialPoint>& level : levels)
      for (const DifferentialPoint& d : level)
        if (std::find(h.materials.begin(), h.materials.end(), d.material) == h.materials.end())
          h.materials.push_back(d.material);
  // One layout of records for the whole file: sizes in every node where any DP has one.
  bool sized = false;
  for (const std::vector<DifferentialPoint>& level : levels)
    sized = sized || std::any_of(level.begin(), level.end(), [](const DifferentialPoint& d) { return d.explicit_size; });

  std::vector<NodeBytes> parts(nodes.size());
  const uint32_t header_bytes = uint32_t(header_size(h.materials.size(), levels.size(), nodes.size()));
  uint32_t offset = header_bytes;
  bool flags_set = false;
  for (size_t i = 0; i < nodes.size(); ++i) {
    DpNode& node = nodes[i];
    node.offset = offset;
    if (members[i].empty()) continue;
    std::vector<DifferentialPoint> dps;
    dps.reserve(members[i].size());
    for (uint32_t k : members[i]) dps.push_back(levels[node.level][k]);
    parts[i] = node_bytes(build, dps, build.levels[node.level].delta, encoding, h.materials, sized);
    // One layout of records for the whole file (the sized-records flag, dp_file.h).
    if (flags_set && parts[i].flags != h.flags)
      throw InputError("hierarchy: nodes disagree on the sized-records flag");
    h.flags = parts[i].flags;
    flags_set = true;
    if (parts[i].chunk_count > 0xFFFF) throw InputError("hierarchy: a node of more than 65,535 chunks");
    node.bytes = uint32_t(parts[i].chunks.size());
    node.chunk_count = uint16_t(parts[i].chunk_count);
    h.dp_count += node.dp_count;
    h.chunk_count += parts[i].chunk_count;
    offset += node.bytes;
  }

  Out w;
  put_common_header(w, 2, h, header_bytes);
  w.put<uint32_t>(uint32_t(levels.size()));
  for (size_t k = 0; k < levels.size(); ++k) {
    w.put<float>(float(build.levels[k].delta));
    w.put<uint32_t>(uint32_t(levels[k].size()));
  }
  w.put<uint32_t>(uint32_t(nodes.size()));
  for (const DpNode& n : nodes) {
    w.put<uint32_t>(n.parent);
    w.put<uint32_t>(n.offset);
    w.put<uint32_t>(n.bytes);
    w.put<uint32_t>(n.dp_count);
    w.put<uint16_t>(n.chunk_count);
    w.put<uint8_t>(n.level);
    w.put<uint8_t>(0);
    for (int a = 0; a < 3; ++a) w.put<float>(n.box_min[a]);
    for (int a = 0; a < 3; ++a) w.put<float>(n.box_max[a]);
  }
  w.put<uint32_t>(crc32(w.bytes.data(), w.bytes.size()));
  for (const NodeBytes& p : parts) w.bytes.insert(w.bytes.end(), p.chunks.begin(), p.chunks.end());
  if (node_count) *node_count = nodes.size();
  return std::move(w.bytes);
}

std::vector<uint8_t> encode_build_file(BuildResult& build, DpEncoding encoding, size_t* nodes) {
  if (nodes) *nodes = 0;
  if (build.levels.empty()) return encode_build(build, encoding);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<uint8_t> file = write_dp_hierarchy_file(build, encoding, nodes);
  build.timings_ms.push_back(
      {"encode", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()});
  return file;
}

DpHierarchyFile read_dp_hierarchy_file(std::string_view bytes, const std::string& name) {
  if (dp_file_version(bytes) != 2) fail(name, "not a version-2 .dp file", 0);
  if (bytes.size() < kDpHeaderBytes) fail(name, "truncated header", bytes.size());
  DpHierarchyFile f;
  DpFileHeader& h = f.header;
  h.version = 2;
  const uint8_t enc = get<uint8_t>(bytes, 6), src = get<uint8_t>(bytes, 7);
  if (enc > uint8_t(DpEncoding::Compressed)) fail(name, "unknown encoding " + std::to_string(enc), 6);
  if (src > 1) fail(name, "unknown source kind " + std::to_string(src), 7);
  h.encoding = DpEncoding(enc);
  h.source = src == 0 ? SourceKind::Mesh : SourceKind::Parametric;
  h.dp_count = get<uint32_t>(bytes, 8);
  h.sample_count = get<uint32_t>(bytes, 12);
  h.chunk_count = get<uint32_t>(bytes, 16);
  h.grid = get<uint16_t>(bytes, 20);
  h.flags = get<uint16_t>(bytes, 22);
  for (int a = 0; a < 3; ++a) {
    h.bbox_min[a] = get<float>(bytes, 24 + 4 * a);
    h.bbox_max[a] = get<float>(bytes, 36 + 4 * a);
  }
  h.eps = get<float>(bytes, 48);
  h.delta = get<float>(bytes, 52);
  const uint32_t materials = get<uint32_t>(bytes, 56), header_bytes = get<uint32_t>(bytes, 60);
  if (materials > kDpMaxMaterials) fail(name, dp_material_count_problem(materials), 56);
  // The level and node counts sit after the materials; bound them by the header's size first.
  const uint64_t levels_at = kDpHeaderBytes + 6ull * materials;
  if (materials > bytes.size() / 6 || levels_at + 4 > header_bytes || header_bytes > bytes.size())
    fail(name, header_bytes > bytes.size() ? "truncated header" : "inconsistent header size", 60);
  const uint32_t level_count = get<uint32_t>(bytes, levels_at);
  if (level_count < 1 || level_count > uint32_t(kMaxLevels)) fail(name, "bad level count " + std::to_string(level_count), levels_at);
  const uint64_t nodes_at = levels_at + 4 + kLevelBytes * level_count;
  if (nodes_at + 4 > header_bytes) fail(name, "inconsistent header size", 60);
  const uint32_t node_count = get<uint32_t>(bytes, nodes_at);
  if (uint64_t(header_bytes) != header_size(materials, level_count, node_count))
    fail(name, "inconsistent header size", 60);
  if (get<uint32_t>(bytes, header_bytes - 4) != crc32(reinterpret_cast<const uint8_t*>(bytes.data()), header_bytes - 4))
    fail(name, "header checksum mismatch (corrupted file)", header_bytes - 4);
  // The checksum holds: now the values themselves.
  if (h.flags & ~kDpFlagSizedRecords) fail(name, "unknown flags " + std::to_string(h.flags), 22);
  if (!(h.eps > 0 && h.eps <= 1) || !(h.delta > 0) || !std::isfinite(h.delta)) fail(name, "eps or delta out of range", 48);
  if (!(h.bbox_min.array() <= h.bbox_max.array()).all() || !h.bbox_min.allFinite() || !h.bbox_max.allFinite())
    fail(name, "bad bounding box", 24);
  if (h.source == SourceKind::Parametric && h.grid < 2) fail(name, "parametric file with grid < 2", 20);
  h.materials.resize(materials);
  for (uint32_t m = 0; m < materials; ++m) {
    std::memcpy(h.materials[m].diffuse.data(), bytes.data() + kDpHeaderBytes + 6 * m, 3);
    std::memcpy(h.materials[m].specular.data(), bytes.data() + kDpHeaderBytes + 6 * m + 3, 3);
  }
  for (uint32_t k = 0; k < level_count; ++k) {
    const size_t at = levels_at + 4 + kLevelBytes * k;
    DpLevelInfo l{get<float>(bytes, at), get<uint32_t>(bytes, at + 4)};
    if (!(l.delta > 0) || !std::isfinite(l.delta) || (k > 0 && !(l.delta >= f.levels.back().delta)))
      fail(name, "bad level delta", at);
    f.levels.push_back(l);
  }
  std::vector<uint64_t> per_level(level_count, 0);
  uint64_t chunks = 0, records = 0, end = header_bytes;
  for (uint32_t i = 0; i < node_count; ++i) {
    const size_t at = nodes_at + 4 + kDpNodeBytes * i;
    DpNode n;
    n.parent = get<uint32_t>(bytes, at);
    n.offset = get<uint32_t>(bytes, at + 4);
    n.bytes = get<uint32_t>(bytes, at + 8);
    n.dp_count = get<uint32_t>(bytes, at + 12);
    n.chunk_count = get<uint16_t>(bytes, at + 16);
    n.level = get<uint8_t>(bytes, at + 18);
    for (int a = 0; a < 3; ++a) {
      n.box_min[a] = get<float>(bytes, at + 20 + 4 * a);
      n.box_max[a] = get<float>(bytes, at + 32 + 4 * a);
    }
    if (n.level >= level_count || get<uint8_t>(bytes, at + 19) != 0) fail(name, "bad node level", at);
    const bool root = n.level + 1u == level_count;
    if (root ? n.parent != kNoParent : (n.parent >= i || f.nodes[n.parent].level != n.level + 1))
      fail(name, "bad node parent", at);
    if (n.offset != end || (n.dp_count == 0) != (n.bytes == 0) || (n.dp_count == 0) != (n.chunk_count == 0) ||
        n.chunk_count > n.dp_count || uint64_t(n.bytes) < uint64_t(n.chunk_count) * kDpChunkHeaderBytes)
      fail(name, "bad node byte range or counts", at);
    end += n.bytes;
    chunks += n.chunk_count;
    per_level[n.level] += n.dp_count;
    records += n.dp_count;
    f.nodes.push_back(n);
  }
  // Ring copies: a level's nodes hold each of its DPs at least once.
  for (uint32_t k = 0; k < level_count; ++k)
    if (per_level[k] < f.levels[k].dp_count || (per_level[k] == 0) != (f.levels[k].dp_count == 0))
      fail(name, "node counts disagree with level " + std::to_string(k), nodes_at);
  if (records != h.dp_count) fail(name, "node counts disagree with the header's DP count", 8);
  if (chunks != h.chunk_count) fail(name, "node chunk counts disagree with the header", 16);
  if (bytes.size() > end) fail(name, "trailing bytes after the last node", end);

  f.present.assign(node_count, false);
  f.node_dps.resize(node_count);
  for (uint32_t i = 0; i < node_count; ++i) {
    const DpNode& n = f.nodes[i];
    if (uint64_t(n.offset) + n.bytes > bytes.size()) {
      f.incomplete = "node " + std::to_string(i) + " of " + std::to_string(node_count) + " is cut short at byte " +
                     std::to_string(bytes.size()) + " of " + std::to_string(end);
      break;
    }
    if (n.dp_count == 0) {
      f.present[i] = true;
      continue;
    }
    // The node as a version-1 file of its own, so every check of read_dp_file applies.
    DpFileHeader one = h;
    one.version = 1;
    one.dp_count = n.dp_count;
    one.chunk_count = n.chunk_count;
    one.delta = f.levels[n.level].delta;
    Out v1;
    put_common_header(v1, 1, one, uint32_t(kDpHeaderBytes + 6 * materials + 4));
    v1.put<uint32_t>(crc32(v1.bytes.data(), v1.bytes.size()));
    v1.bytes.insert(v1.bytes.end(), bytes.begin() + n.offset, bytes.begin() + n.offset + n.bytes);
    try {
      f.node_dps[i] = read_dp_file(std::string_view(reinterpret_cast<const char*>(v1.bytes.data()), v1.bytes.size()),
                                   name + " node " + std::to_string(i)).dps;
      f.present[i] = true;
    } catch (const InputError& e) {
      f.incomplete = std::string(e.what()) + " (node " + std::to_string(i) + " at bytes " + std::to_string(n.offset) +
                     "…" + std::to_string(n.offset + n.bytes) + ")";
      break;
    }
  }
  return f;
}

}  // namespace dp
