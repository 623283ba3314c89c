// Triangle arrays from the page into the reader's repair path: the soup a file reader
// would deliver, with corners welded by exact position.
#include <string>
#include <vector>

#include "input_error.h"
#include "mesh_reader.h"
#include "mesh_soup.h"

namespace dp {

MeshSoup read_mesh_arrays_soup(const std::vector<float>& position, const std::vector<uint32_t>& index,
                               const std::string& name) {
  if (position.size() % 3 != 0)
    throw InputError(name + ": the position array holds " + std::to_string(position.size()) +
                     " numbers, not a multiple of 3 (x, y, z per vertex)");
  if (index.size() % 3 != 0)
    throw InputError(name + ": the index array holds " + std::to_string(index.size()) +
                     " numbers, not a multiple of 3 (three vertices per triangle)");
  const size_t n = position.size() / 3;
  if (n == 0) throw InputError(name + ": no vertices");
  if (n > UINT32_MAX) throw InputError(name + ": more than 2^32 vertices");
  MeshSoup soup;
  PositionWelder weld(soup, n);
  std::vector<uint32_t> welded(n);
  for (size_t i = 0; i < n; ++i) {
    const float* p = &position[3 * i];
    if (!is_finite(p[0], p[1], p[2]))
      throw InputError(name + ": vertex " + std::to_string(i) + " has a coordinate that is not finite (NaN or Inf)");
    welded[i] = weld.add(p[0], p[1], p[2]);
  }
  soup.corners.resize(index.size());
  for (size_t k = 0; k < index.size(); ++k) {
    if (index[k] >= n)
      throw InputError(name + ": triangle " + std::to_string(k / 3) + " names vertex " + std::to_string(index[k]) +
                       " of " + std::to_string(n));
    soup.corners[k] = welded[index[k]];
  }
  if (soup.points.size() < n)
    soup.notes.push_back("welded " + std::to_string(n) + " vertices at " + std::to_string(soup.points.size()) +
                         " positions (seams split them)");
  return soup;
}

TriMesh read_mesh_arrays(const std::vector<float>& position, const std::vector<uint32_t>& index,
                         const std::string& name, MeshReadReport* report) {
  MeshReadReport local;
  MeshReadReport& r = report ? *report : local;
  r = MeshReadReport{};
  return mesh_from_soup(read_mesh_arrays_soup(position, index, name), name, r);
}

}  // namespace dp
