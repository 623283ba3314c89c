// Test meshes handed to the build pipeline as the files a user would drop, and the sample
// sets the hierarchy tests compare.
#pragma once
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "differential_point.h"
#include "triangle_mesh.h"

namespace dp {

// The mesh as OBJ text (full precision).
inline std::string obj_text(const TriMesh& mesh) {
  std::ostringstream out;
  out.precision(17);
  for (auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    out << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  }
  for (auto fh : mesh.faces()) {
    out << 'f';
    for (auto vh : mesh.fv_range(fh)) out << ' ' << vh.idx() + 1;
    out << '\n';
  }
  return out.str();
}

// The mesh vertices the DPs came from.
inline std::set<int> vertex_sources(const std::vector<DifferentialPoint>& dps) {
  std::set<int> s;
  for (const auto& d : dps) s.insert(d.src.i);
  return s;
}

}  // namespace dp
