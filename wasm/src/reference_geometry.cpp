#include "reference_geometry.h"

#include <algorithm>
#include <cctype>

#include "input_error.h"
#include "mesh_curvature.h"
#include "mesh_reader.h"
#include "parametric_sampling.h"
#include "patch_readers.h"

namespace dp {

ReferenceGeometry mesh_reference_geometry(const TriMesh& mesh) {
  ReferenceGeometry g;
  g.positions.reserve(3 * mesh.n_vertices());
  g.normals.reserve(3 * mesh.n_vertices());
  for (auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    const auto& n = mesh.normal(vh);
    g.positions.insert(g.positions.end(), {float(p[0]), float(p[1]), float(p[2])});
    g.normals.insert(g.normals.end(), {float(n[0]), float(n[1]), float(n[2])});
  }
  g.indices.reserve(3 * mesh.n_faces());
  for (auto fh : mesh.faces())
    for (auto vh : mesh.fv_range(fh)) g.indices.push_back(uint32_t(vh.idx()));
  return g;
}

ReferenceGeometry patch_reference_geometry(const std::vector<NurbsSurface>& patches, int grid) {
  const std::vector<SurfaceSample> samples = sample_patches(patches, grid);
  ReferenceGeometry g;
  g.double_sided = true;
  g.positions.reserve(3 * samples.size());
  g.normals.reserve(3 * samples.size());
  for (const SurfaceSample& s : samples) {
    g.positions.insert(g.positions.end(), {float(s.x.x()), float(s.x.y()), float(s.x.z())});
    g.normals.insert(g.normals.end(), {float(s.frame.n.x()), float(s.frame.n.y()), float(s.frame.n.z())});
  }
  // sample_patches orders each patch's samples j-major (v outer, u inner).
  const uint32_t side = uint32_t(grid), per_patch = side * side;
  g.indices.reserve(patches.size() * 6 * size_t(side - 1) * (side - 1));
  for (uint32_t k = 0; k < patches.size(); ++k)
    for (uint32_t j = 0; j + 1 < side; ++j)
      for (uint32_t i = 0; i + 1 < side; ++i) {
        const uint32_t a = k * per_patch + j * side + i;  // (u_i, v_j)
        const uint32_t b = a + 1, c = a + side, d = c + 1;  // (u_i+1, v_j), (u_i, v_j+1), both
        g.indices.insert(g.indices.end(), {a, b, c, c, b, d});  // counter-clockwise in (u, v)
      }
  return g;
}

ReferenceGeometry read_reference_geometry(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) throw InputError(name + ": file is empty");
  const auto dot = name.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : name.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "bpt" || (ext == "obj" && obj_has_freeform(bytes))) {
    const std::vector<NurbsSurface> patches = ext == "bpt" ? read_bpt(bytes, name) : read_obj_freeform(bytes, name);
    if (patches.empty()) throw InputError(name + ": no surface patches");
    return patch_reference_geometry(patches);
  }
  TriMesh mesh = read_mesh(bytes, name, nullptr);
  orient_outward(mesh);
  return mesh_reference_geometry(mesh);
}

}  // namespace dp
