// STL, ASCII and binary: a triangle soup, welded here by exact position. Our own rather
// than OpenMesh's reader, whose binary loop trusts the triangle count (an absurd one runs
// on for billions of reads past the end of the data) and whose ASCII path is iostreams.
#include <cstring>
#include <string>
#include <vector>

#include "input_error.h"
#include "mesh_soup.h"
#include "text_scanner.h"

namespace dp {
namespace {

MeshSoup read_binary(std::string_view bytes, size_t triangles, const std::string& name) {
  MeshSoup soup;
  soup.corners.reserve(3 * triangles);
  PositionWelder weld(soup, triangles / 2 + 3);
  const char* p = bytes.data() + 84;
  for (size_t t = 0; t < triangles; ++t, p += 50) {
    float c[9];
    std::memcpy(c, p + 12, sizeof c);  // after the facet normal; hosts are little-endian
    for (int k = 0; k < 9; k += 3) {
      if (!is_finite(c[k], c[k + 1], c[k + 2]))
        throw InputError(name + ": triangle " + std::to_string(t) + " has a coordinate that is not finite (NaN or Inf)");
      soup.corners.push_back(weld.add(c[k], c[k + 1], c[k + 2]));
    }
  }
  return soup;
}

MeshSoup read_ascii(std::string_view bytes, const std::string& name) {
  MeshSoup soup;
  PositionWelder weld(soup, bytes.size() / 200);
  TextScanner in(bytes);
  auto fail = [&](const std::string& what) {
    throw InputError(name + ": line " + std::to_string(in.line()) + ": " + what);
  };
  std::vector<uint32_t> loop;  // reused: corners of the current facet
  while (!in.at_end()) {
    const std::string_view key = in.token();
    if (key == "vertex") {
      double x, y, z;
      if (!in.number(x) || !in.number(y) || !in.number(z)) fail("expected three numbers after 'vertex'");
      if (!is_finite(x, y, z)) fail("vertex coordinate is not finite (NaN or Inf)");
      loop.push_back(weld.add(x, y, z));
    } else if (key == "endloop") {
      soup.add_polygon(loop.data(), loop.size());
      loop.clear();
    }
    in.next_line();
  }
  if (!loop.empty()) fail("the file ends inside a facet (truncated)");
  return soup;
}

}  // namespace

MeshSoup read_stl_soup(std::string_view bytes, const std::string& name) {
  size_t start = bytes.find_first_not_of(" \t\r\n");
  const bool solid = start != std::string_view::npos && bytes.substr(start, 5) == "solid";
  if (bytes.size() >= 84) {
    uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    const uint64_t size = 84 + 50ull * n;
    // Binary headers may start with "solid" too; only an exact size settles it then.
    if (size == bytes.size() || (!solid && size < bytes.size())) return read_binary(bytes, n, name);
    if (!solid)
      throw InputError(name + ": binary STL header says " + std::to_string(n) + " triangles (" +
                       std::to_string(size) + " bytes) but the file has " +
                       std::to_string(bytes.size()) + " bytes (truncated or corrupt)");
  }
  if (!solid) throw InputError(name + ": not an STL file (no 'solid' and too short for binary STL)");
  return read_ascii(bytes, name);
}

}  // namespace dp
