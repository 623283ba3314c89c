// Wavefront OBJ polygon meshes: `v` (optionally with r g b) and `f`; everything else
// (vt, vn, groups, materials, lines, free-form geometry) is skipped. Read in slices of whole
// lines (line_slices.h), never whole.
#include <string>
#include <vector>

#include "input_error.h"
#include "line_slices.h"
#include "mesh_soup.h"
#include "text_scanner.h"

namespace dp {

MeshSoup read_obj_soup(ByteSource& src, const std::string& name) {
  MeshSoup soup;
  soup.points.reserve(src.size() / 64);
  soup.corners.reserve(src.size() / 16);
  std::vector<uint32_t> polygon;  // reused: no allocation per face
  size_t colored = 0;
  // Faces may name vertices defined later, so the range check waits for the end.
  long long max_index = 0;
  size_t max_index_line = 0;

  for_each_line_slice(src, [&](std::string_view lines, size_t first_line) {
    TextScanner in(lines, first_line);
    auto fail = [&](const std::string& what) {
      throw InputError(name + ": line " + std::to_string(in.line()) + ": " + what);
    };
    while (!in.at_end()) {
      const std::string_view key = in.token();
      if (key == "v") {
        double c[6];
        int n = 0;
        while (n < 6 && !in.at_line_end()) {
          if (!in.number(c[n])) fail("vertex coordinate is not a number");
          ++n;
        }
        if (n < 3) fail("vertex has fewer than three coordinates");
        if (!is_finite(c[0], c[1], c[2])) fail("vertex coordinate is not finite (NaN or Inf)");
        soup.points.push_back({c[0], c[1], c[2]});
        if (n == 6) {
          // Colours start at the first coloured vertex; earlier ones get white.
          soup.colors.resize(soup.points.size() - 1, OpenMesh::Vec3f(1.f));
          soup.colors.push_back(OpenMesh::Vec3f(float(c[3]), float(c[4]), float(c[5])));
          ++colored;
        } else if (!soup.colors.empty()) {
          soup.colors.push_back(OpenMesh::Vec3f(1.f));
        }
      } else if (key == "f") {
        polygon.clear();
        while (!in.at_line_end()) {
          long long i;
          if (!in.leading_integer(i)) fail("face corner is not a vertex index");
          if (i == 0) fail("vertex index 0 (OBJ indices start at 1)");
          if (i < 0) {
            i += (long long)soup.points.size() + 1;
            if (i < 1) fail("relative vertex index reaches before the first vertex");
          } else if (i > max_index) {
            if (i > INT32_MAX) fail("vertex index " + std::to_string(i) + " is out of range");
            max_index = i;
            max_index_line = in.line();
          }
          polygon.push_back(uint32_t(i - 1));
        }
        soup.add_polygon(polygon.data(), polygon.size());
      }
      in.next_line();
    }
    return true;
  });

  if (max_index > (long long)soup.points.size())
    throw InputError(name + ": line " + std::to_string(max_index_line) + ": vertex index " +
                     std::to_string(max_index) + " is out of range (the file has " +
                     std::to_string(soup.points.size()) + " vertices)");
  if (colored > 0 && colored < soup.points.size()) {
    soup.notes.push_back("vertex colours ignored: only " + std::to_string(colored) + " of " +
                         std::to_string(soup.points.size()) + " vertices have them");
    soup.colors.clear();
  }
  scale_colors_to_unit(soup.colors);
  return soup;
}

}  // namespace dp
