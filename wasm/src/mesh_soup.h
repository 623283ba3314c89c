// What each mesh format reader hands to read_mesh: points, optional colours and triangle
// corners, unrepaired, so that every repair and its count lives in one place.
#pragma once
#include <OpenMesh/Core/Geometry/VectorT.hh>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "byte_source.h"
#include "corner_packing.h"
#include "mesh_reader.h"

namespace dp {

// A soup's positions, read back as doubles: stored as floats where the file stored floats
// (a binary PLY of float32 x, y, z, as scans are), which loses nothing and halves them (a
// 10M-vertex scan's 240 MB to 120 MB), as doubles otherwise.
class SoupPoints {
 public:
  void store_floats(bool floats) { floats_ = floats; }
  bool floats() const { return floats_; }
  size_t size() const { return floats_ ? f_.size() : d_.size(); }
  bool empty() const { return size() == 0; }
  void reserve(size_t n) { floats_ ? f_.reserve(n) : d_.reserve(n); }
  void push_back(const OpenMesh::Vec3d& p) {
    if (floats_) f_.push_back(OpenMesh::Vec3f(float(p[0]), float(p[1]), float(p[2])));
    else d_.push_back(p);
  }
  OpenMesh::Vec3d operator[](size_t i) const {
    if (!floats_) return d_[i];
    const OpenMesh::Vec3f& p = f_[i];
    return OpenMesh::Vec3d(p[0], p[1], p[2]);
  }

 private:
  bool floats_ = false;
  std::vector<OpenMesh::Vec3f> f_;
  std::vector<OpenMesh::Vec3d> d_;
};

struct MeshSoup {
  SoupPoints points;
  std::vector<OpenMesh::Vec3f> colors;  // empty, or one per point with components in [0, 1]
  std::vector<uint32_t> corners;        // three point indices per triangle
  // The corners packed (corner_packing.h, pack_soup_corners): `corners` is then empty, and
  // for_each_triangle reads these.
  std::vector<uint8_t> packed_corners;
  size_t degenerate = 0;                // polygons of fewer than three corners, dropped here
  std::vector<std::string> notes;       // reader remarks for the report

  // Fan triangulation: enough for the convex polygons that mesh files hold.
  void add_polygon(const uint32_t* idx, size_t n) {
    if (n < 3) {
      ++degenerate;
      return;
    }
    for (size_t i = 2; i < n; ++i) corners.insert(corners.end(), {idx[0], idx[i - 1], idx[i]});
  }
};

// visit(const uint32_t* corner) for each triangle, from `corners` or, once packed, from
// `packed_corners`.
template <class Visit>
void for_each_triangle(const MeshSoup& soup, Visit&& visit) {
  if (soup.corners.empty()) return for_each_packed_triangle(soup.packed_corners, visit);
  for (size_t t = 0; 3 * t + 2 < soup.corners.size(); ++t) visit(&soup.corners[3 * t]);
}

// Packs the corners and frees them, where packing takes less than three quarters of their
// bytes (else it keeps them: nothing would be freed).
void pack_soup_corners(MeshSoup& soup);

// Corners given once per triangle (STL, unindexed arrays) or split at seams (glTF,
// Draco): equal positions become one vertex of the soup, numbered in order of appearance.
class PositionWelder {
 public:
  PositionWelder(MeshSoup& soup, size_t expected) : soup_(soup) { index_.reserve(expected); }
  uint32_t add(double x, double y, double z) {
    const OpenMesh::Vec3d p(x + 0.0, y + 0.0, z + 0.0);  // + 0.0 turns -0 into 0
    auto [it, fresh] = index_.try_emplace(p, uint32_t(soup_.points.size()));
    if (fresh) soup_.points.push_back(p);
    return it->second;
  }

 private:
  struct Hash {
    size_t operator()(const OpenMesh::Vec3d& p) const {
      uint64_t h = 0;
      for (int i = 0; i < 3; ++i) {
        uint64_t b;
        std::memcpy(&b, &p[i], 8);
        h = (h ^ b) * 0x9E3779B97F4A7C15ull;
        h ^= h >> 29;
      }
      return size_t(h);
    }
  };
  MeshSoup& soup_;
  std::unordered_map<OpenMesh::Vec3d, uint32_t, Hash> index_;
};

inline bool is_finite(double x, double y, double z) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

// A colour channel in [0, 1]; NaN (a file may say `nan`) becomes 0, since the mesh
// stores channels as bytes and converting NaN to an integer is undefined.
inline float unit_channel(float x) { return x > 0.f ? std::min(x, 1.f) : 0.f; }

// Text formats write colours either as 0..1 or as 0..255 without saying which.
inline void scale_colors_to_unit(std::vector<OpenMesh::Vec3f>& colors) {
  float top = 0.f;
  for (const auto& c : colors) top = std::max(top, c.max());
  const float s = top > 1.f ? 1.f / 255.f : 1.f;
  for (auto& c : colors)
    for (int i = 0; i < 3; ++i) c[i] = unit_channel(c[i] * s);
}

// Called with the vertex count a file's header declares, before the soup is allocated (a
// build refuses what it cannot hold there); PLY headers say it.
using DeclaredVertices = std::function<void(size_t vertices)>;

// Each takes the whole file, or PLY's and OBJ's its source (byte_source.h, read in slices),
// and its name (for messages); each throws InputError.
MeshSoup read_obj_soup(ByteSource& src, const std::string& name);
MeshSoup read_ply_soup(ByteSource& src, const std::string& name, const DeclaredVertices& declared = {});
MeshSoup read_off_soup(std::string_view bytes, const std::string& name);
MeshSoup read_stl_soup(std::string_view bytes, const std::string& name);

// The one repair path (mesh_reader.cpp): degenerate and duplicate faces dropped, isolated
// vertices removed, non-manifold faces kept on copies of their vertices; `r` counts each.
TriMesh mesh_from_soup(MeshSoup soup, const std::string& name, MeshReadReport& r);

// Its steps, for builds that make meshes of parts of a soup (mesh_tiles.h). repair_soup drops
// the degenerate and duplicate faces from soup.corners (the rest keep file order) and counts
// them and the vertices no face uses; throws InputError when no face is left.
void repair_soup(MeshSoup& soup, const std::string& name, MeshReadReport& r);
// The mesh of a repaired soup's faces over the vertices they use; r gets the mesh's sizes and
// non-manifold faces. vertex_source, if given, receives each mesh vertex's soup index;
// split_faces, one flag per soup face: it went on copies of its vertices.
TriMesh mesh_from_repaired_soup(const MeshSoup& soup, MeshReadReport& r,
                                std::vector<uint32_t>* vertex_source = nullptr,
                                std::vector<char>* split_faces = nullptr);
// The report's notes, one a repair that happened, then the soup's own.
void note_repairs(const MeshSoup& soup, MeshReadReport& r);

// read_mesh's soup, unrepaired: the reader the extension of `name` picks. Throws InputError.
MeshSoup read_mesh_soup(ByteSource& src, const std::string& name, const DeclaredVertices& declared = {});
MeshSoup read_mesh_soup(std::string_view bytes, const std::string& name);
// read_mesh_arrays' soup: the arrays welded by position, unrepaired. Throws InputError.
MeshSoup read_mesh_arrays_soup(const std::vector<float>& position, const std::vector<uint32_t>& index,
                               const std::string& name);

}  // namespace dp
