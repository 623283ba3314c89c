// Format dispatch, then one repair path for every format: the readers deliver a triangle
// soup and here it becomes a TriMesh, each repair counted and noted.
#include "mesh_reader.h"

#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <array>
#include <cctype>

#include "input_error.h"
#include "mesh_soup.h"

namespace dp {
namespace {

std::string plural(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// OpenMesh prints every refused add_face to omerr; the refusal is handled and counted.
struct QuietOpenMesh {
  const bool was = omerr().is_enabled();
  QuietOpenMesh() { omerr().disable(); }
  ~QuietOpenMesh() { if (was) omerr().enable(); }
};

// Zero area up to rounding: the curvature stage divides by triangle areas and edge lengths.
bool degenerate(const MeshSoup& s, const uint32_t* t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const OpenMesh::Vec3d a = s.points[t[0]], b = s.points[t[1]], c = s.points[t[2]];
  const double longest = std::max({(b - a).sqrnorm(), (c - b).sqrnorm(), (a - c).sqrnorm()});
  return cross(b - a, c - a).norm() <= 1e-12 * longest;
}

// Drops (in `keep`) every triangle whose vertex set an earlier kept triangle already has.
// Equal sets share their smallest vertex, so triangles are bucketed by it (a counting
// sort, in file order) and each bucket sorted by its sets, the first in the file of each
// run of equal ones kept: O(k log k) for a bucket of k, which a fan makes the whole mesh.
size_t drop_duplicates(size_t n_points, const std::vector<uint32_t>& corners, std::vector<char>& keep) {
  auto sorted = [&](size_t t) {
    uint32_t a = corners[3 * t], b = corners[3 * t + 1], c = corners[3 * t + 2];
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    return std::array<uint32_t, 3>{a, b, c};
  };
  // Filled from each bucket's end, so that `start` ends as the buckets' starts without a
  // second array of them (after the soup, these arrays are the parse's largest).
  std::vector<uint32_t> start(n_points + 1, 0);
  for (size_t t = 0; t < keep.size(); ++t)
    if (keep[t]) ++start[sorted(t)[0]];
  for (size_t v = 0; v < n_points; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> bucket(start[n_points]);
  for (size_t t = keep.size(); t-- > 0;)
    if (keep[t]) bucket[--start[sorted(t)[0]]] = uint32_t(t);
  size_t dropped = 0;
  for (size_t v = 0; v < n_points; ++v) {
    const auto first = bucket.begin() + start[v], last = bucket.begin() + start[v + 1];
    if (last - first < 2) continue;
    std::sort(first, last, [&](uint32_t a, uint32_t b) {
      const auto sa = sorted(a), sb = sorted(b);
      return sa != sb ? sa < sb : a < b;
    });
    for (auto it = first + 1; it != last; ++it)
      if (sorted(*it) == sorted(*(it - 1))) {
        keep[*it] = 0;
        ++dropped;
      }
  }
  return dropped;
}

}  // namespace

void repair_soup(MeshSoup& soup, const std::string& name, MeshReadReport& r) {
  if (soup.points.empty()) throw InputError(name + ": no vertices");
  const size_t n_tris = soup.corners.size() / 3;
  if (n_tris == 0 && soup.degenerate == 0) throw InputError(name + ": no faces (only vertices)");

  std::vector<char> keep(n_tris, 1);
  r.degenerate_faces = soup.degenerate;
  for (size_t t = 0; t < n_tris; ++t)
    if (degenerate(soup, &soup.corners[3 * t])) {
      keep[t] = 0;
      ++r.degenerate_faces;
    }
  r.duplicate_faces = drop_duplicates(soup.points.size(), soup.corners, keep);
  size_t kept = 0;
  for (size_t t = 0; t < n_tris; ++t)
    if (keep[t]) {
      for (int k = 0; k < 3; ++k) soup.corners[3 * kept + k] = soup.corners[3 * t + k];
      ++kept;
    }
  soup.corners.resize(3 * kept);  // not shrunk: that would copy a scan's faces to drop a few
  soup.degenerate = 0;
  if (kept == 0)
    throw InputError(name + ": no usable faces (" + std::to_string(r.degenerate_faces) + " degenerate, " +
                     std::to_string(r.duplicate_faces) + " duplicate)");
  std::vector<char> used(soup.points.size(), 0);
  for (uint32_t c : soup.corners) used[c] = 1;
  r.isolated_vertices = soup.points.size() - size_t(std::count(used.begin(), used.end(), 1));
}

TriMesh mesh_from_repaired_soup(const MeshSoup& soup, MeshReadReport& r, std::vector<uint32_t>* vertex_source,
                                std::vector<char>* split_faces) {
  const size_t n_tris = soup.corners.size() / 3;
  // Only vertices that a face uses enter the mesh: the rest are isolated. `handle` maps a
  // soup vertex to its mesh vertex (first marking the used ones).
  const uint32_t absent = UINT32_MAX;
  std::vector<uint32_t> handle(soup.points.size(), absent);
  for (uint32_t c : soup.corners) handle[c] = 0;
  const size_t used = soup.points.size() - size_t(std::count(handle.begin(), handle.end(), absent));

  TriMesh mesh;
  mesh.reserve(used, 3 * n_tris / 2 + 3, n_tris);
  r.has_colors = !soup.colors.empty();
  if (r.has_colors) mesh.request_vertex_colors();
  if (vertex_source) vertex_source->clear();
  auto add_vertex = [&](uint32_t i) {
    const TriMesh::VertexHandle v = mesh.add_vertex(soup.points[i]);
    if (vertex_source) vertex_source->push_back(i);
    if (r.has_colors) {
      const OpenMesh::Vec3f& c = soup.colors[i];
      mesh.set_color(v, TriMesh::Color((unsigned char)(c[0] * 255.f + 0.5f), (unsigned char)(c[1] * 255.f + 0.5f),
                                       (unsigned char)(c[2] * 255.f + 0.5f)));
    }
    return v;
  };
  for (uint32_t i = 0; i < soup.points.size(); ++i)
    if (handle[i] != absent) handle[i] = uint32_t(add_vertex(i).idx());

  QuietOpenMesh quiet;
  r.nonmanifold_faces = 0;
  if (split_faces) split_faces->assign(n_tris, 0);
  for (size_t t = 0; t < n_tris; ++t) {
    const uint32_t* c = &soup.corners[3 * t];
    const TriMesh::VertexHandle v[3] = {mesh.vertex_handle(handle[c[0]]), mesh.vertex_handle(handle[c[1]]),
                                        mesh.vertex_handle(handle[c[2]])};
    if (mesh.add_face(v[0], v[1], v[2]).is_valid()) continue;
    // A complex edge or vertex: the face goes on copies of those of its vertices that have
    // faces already; a vertex still free is used as it is, so none is left orphaned.
    TriMesh::VertexHandle w[3];
    for (int k = 0; k < 3; ++k) w[k] = mesh.is_isolated(v[k]) ? v[k] : add_vertex(c[k]);
    mesh.add_face(w[0], w[1], w[2]);
    ++r.nonmanifold_faces;
    if (split_faces) (*split_faces)[t] = 1;
  }
  mesh.update_normals();
  r.vertices = mesh.n_vertices();
  r.faces = mesh.n_faces();
  return mesh;
}

void note_repairs(const MeshSoup& soup, MeshReadReport& r) {
  if (r.degenerate_faces)
    r.notes.push_back("dropped " + plural(r.degenerate_faces, "degenerate face", "degenerate faces") +
                      " (repeated vertex or zero area)");
  if (r.duplicate_faces)
    r.notes.push_back("dropped " + plural(r.duplicate_faces, "duplicate face", "duplicate faces") +
                      " (same vertices as an earlier face)");
  if (r.nonmanifold_faces)
    r.notes.push_back(plural(r.nonmanifold_faces, "face", "faces") +
                      " at a non-manifold edge or vertex kept on copies of their vertices");
  if (r.isolated_vertices)
    r.notes.push_back("removed " + plural(r.isolated_vertices, "vertex", "vertices") + " used by no face");
  r.notes.insert(r.notes.end(), soup.notes.begin(), soup.notes.end());
}

TriMesh mesh_from_soup(MeshSoup soup, const std::string& name, MeshReadReport& r) {
  repair_soup(soup, name, r);
  TriMesh mesh = mesh_from_repaired_soup(soup, r);
  note_repairs(soup, r);
  return mesh;
}

MeshSoup read_mesh_soup(ByteSource& src, const std::string& name, const DeclaredVertices& declared) {
  const size_t base = name.find_last_of("/\\") + 1;  // npos + 1 == 0
  const size_t dot = name.find_last_of('.');
  std::string ext = dot == std::string::npos || dot < base ? "" : name.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower((unsigned char)c));
  MeshSoup (*reader)(std::string_view, const std::string&) =
      ext == "off" ? read_off_soup : ext == "stl" ? read_stl_soup : nullptr;
  if (!reader && ext != "ply" && ext != "obj")
    throw InputError(name + ": unknown mesh format" + (ext.empty() ? "" : " '." + ext + "'") +
                     " (expected .obj, .ply, .off or .stl)");
  if (src.size() == 0) throw InputError(name + ": the file is empty");
  if (ext == "ply") return read_ply_soup(src, name, declared);
  if (ext == "obj") return read_obj_soup(src, name);
  std::string storage;
  return reader(read_all(src, storage), name);
}

MeshSoup read_mesh_soup(std::string_view bytes, const std::string& name) {
  MemorySource src(bytes);
  return read_mesh_soup(src, name);
}

TriMesh read_mesh(std::string_view bytes, const std::string& name, MeshReadReport* report) {
  MeshReadReport local;
  MeshReadReport& r = report ? *report : local;
  r = MeshReadReport{};
  return mesh_from_soup(read_mesh_soup(bytes, name), name, r);
}

}  // namespace dp
