// Triangle meshes from OBJ, PLY (ASCII, binary, tristrips), OFF and STL into an OpenMesh
// TriMesh: polygons triangulated, problems repaired or counted, never a crash.
#pragma once
#include <string>
#include <cstdint>
#include <string_view>
#include <vector>

#include "triangle_mesh.h"

namespace dp {

struct MeshReadReport {
  size_t vertices = 0;            // in the returned mesh
  size_t faces = 0;               // triangles in the returned mesh
  size_t degenerate_faces = 0;    // dropped: repeated index or zero area
  size_t duplicate_faces = 0;     // dropped: same vertex set as an earlier face
  size_t nonmanifold_faces = 0;   // added with duplicated vertices (complex edge/vertex)
  size_t isolated_vertices = 0;   // referenced by no face, removed
  bool has_colors = false;        // per-vertex colours kept as the mesh's vertex_colors
  std::vector<std::string> notes; // human-readable, one line each
};

// Format from the extension of `name` (.obj .ply .off .stl); throws InputError.
TriMesh read_mesh(std::string_view bytes, const std::string& name, MeshReadReport* report);

// Triangle arrays (glTF and Draco, unpacked by the page): `position` xyz per vertex,
// `index` three vertex numbers per triangle. Vertices at equal positions are welded
// (glTF and Draco split them at UV and normal seams, which would cut the surface the
// curvature is estimated on), then the mesh is repaired as a file's is. Throws InputError.
TriMesh read_mesh_arrays(const std::vector<float>& position, const std::vector<uint32_t>& index,
                         const std::string& name, MeshReadReport* report);

}  // namespace dp
