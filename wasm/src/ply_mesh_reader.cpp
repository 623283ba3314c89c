// Stanford PLY, ASCII and binary of either byte order, with faces as `element face` polygons
// or `element tristrips` strips (as in the Igea scan). Our own rather than OpenMesh's
// reader, which loops forever on a header without end_header, trusts element and list
// counts, keeps only floats and ignores tristrips. A binary body is read through a window
// of the file (byte_source.h), so a big scan is never in memory whole; ASCII is read at once.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "byte_source.h"
#include "input_error.h"
#include "mesh_soup.h"
#include "text_scanner.h"

namespace dp {
namespace {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

struct Property {
  std::string name;
  Type type = Type::f32;
  bool list = false;
  Type count_type = Type::u8;
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> props;
};

enum class Format { ascii, little_endian, big_endian };

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  size_t body_offset = 0;   // where the body starts in the file
  size_t body_size = 0;
  size_t header_lines = 0;  // so that ASCII body lines are numbered as in the file
};

// The window a binary body is read through.
constexpr size_t kWindow = size_t(4) << 20;

size_t size_of(Type t) {
  switch (t) {
    case Type::i8: case Type::u8: return 1;
    case Type::i16: case Type::u16: return 2;
    case Type::i32: case Type::u32: case Type::f32: return 4;
    case Type::f64: return 8;
  }
  return 0;
}

bool parse_type(std::string_view s, Type& t) {
  static const struct { const char* a; const char* b; Type t; } names[] = {
      {"char", "int8", Type::i8},     {"uchar", "uint8", Type::u8},   {"short", "int16", Type::i16},
      {"ushort", "uint16", Type::u16}, {"int", "int32", Type::i32},    {"uint", "uint32", Type::u32},
      {"float", "float32", Type::f32}, {"double", "float64", Type::f64}};
  for (const auto& n : names)
    if (s == n.a || s == n.b) { t = n.t; return true; }
  return false;
}

// `bytes`: the file's start, through end_header's line where the file is longer.
Header parse_header(std::string_view bytes, size_t file_size, const std::string& name) {
  auto fail = [&](const std::string& what) { throw InputError(name + ": PLY header: " + what); };
  size_t end = bytes.find("\nend_header");
  if (bytes.substr(0, 3) != "ply" || end == std::string_view::npos)
    fail(bytes.substr(0, 3) != "ply" ? "the file does not start with 'ply'" : "no end_header line");
  size_t body = end + 11;
  while (body < bytes.size() && (bytes[body] == ' ' || bytes[body] == '\t' || bytes[body] == '\r')) ++body;
  if (body < bytes.size() && bytes[body] != '\n') fail("end_header is followed by more text");
  Header h;
  h.body_offset = std::min(body + 1, file_size);
  h.body_size = file_size - h.body_offset;
  h.header_lines = size_t(std::count(bytes.begin(), bytes.begin() + std::min(h.body_offset, bytes.size()), '\n'));

  TextScanner in(bytes.substr(0, end + 1));
  in.next_line();  // "ply"
  bool have_format = false;
  while (!in.at_end()) {
    const std::string_view key = in.token();
    const std::string line = " (header line " + std::to_string(in.line()) + ")";
    if (key == "format") {
      const std::string_view f = in.token();
      if (f == "ascii") h.format = Format::ascii;
      else if (f == "binary_little_endian") h.format = Format::little_endian;
      else if (f == "binary_big_endian") h.format = Format::big_endian;
      else fail("unknown format '" + std::string(f) + "'" + line);
      have_format = true;
    } else if (key == "element") {
      Element e;
      e.name = std::string(in.token());
      long long n = 0;
      if (e.name.empty() || !in.integer(n) || n < 0) fail("element needs a name and a count" + line);
      e.count = size_t(n);
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) fail("property before any element" + line);
      Property p;
      std::string_view t = in.token();
      if (t == "list") {
        p.list = true;
        if (!parse_type(in.token(), p.count_type) || p.count_type == Type::f32 || p.count_type == Type::f64)
          fail("list needs an integer count type" + line);
        t = in.token();
      }
      if (!parse_type(t, p.type)) fail("unknown property type '" + std::string(t) + "'" + line);
      p.name = std::string(in.token());
      if (p.name.empty()) fail("property without a name" + line);
      h.elements.back().props.push_back(std::move(p));
    } else if (key != "comment" && key != "obj_info" && !key.empty()) {
      fail("unknown keyword '" + std::string(key) + "'" + line);
    }
    in.next_line();
  }
  if (!have_format) fail("no format line");

  // Every item takes at least this many bytes, so absurd counts fail here, before any
  // allocation: binary values have fixed sizes, ASCII ones a digit and a separator.
  size_t left = h.body_size + 1;  // + 1: the last ASCII value needs no separator
  for (const Element& e : h.elements) {
    size_t item = 0;
    for (const Property& p : e.props)
      item += h.format == Format::ascii ? 2 : size_of(p.list ? p.count_type : p.type);
    if (item > 0 && e.count > left / item)
      throw InputError(name + ": element '" + e.name + "' claims " + std::to_string(e.count) +
                       " items, more than the " + std::to_string(h.body_size) +
                       " bytes after the header can hold (truncated or corrupt)");
    left -= e.count * item;
  }
  return h;
}

// The file's start: through end_header's line and a little beyond (or the whole file), read
// a window at a time until it holds "\nend_header".
std::string read_head(ByteSource& src) {
  std::string head;
  size_t searched = 0;
  while (head.size() < src.size()) {
    const size_t n = std::min(src.size() - head.size(), std::max<size_t>(65536, head.size()));
    head.resize(head.size() + n);
    src.read(head.size() - n, n, head.data() + head.size() - n);
    const size_t end = head.find("\nend_header", searched);
    if (end != std::string::npos && head.size() >= std::min(src.size(), end + 64)) break;
    searched = head.size() < 11 ? 0 : head.size() - 11;
  }
  return head;
}

// Reads the body value by value in whichever encoding the header names: ASCII from the
// text, binary from `src` through a window (`head`, the file's start, is its first fill).
class Body {
 public:
  Body(const Header& h, std::string_view text, const std::string& name)
      : format_(h.format), text_(text), header_lines_(h.header_lines), name_(name) {}
  Body(const Header& h, ByteSource& src, std::string head, const std::string& name)
      : format_(h.format), src_(&src), window_(std::move(head)), text_({}), header_lines_(h.header_lines),
        name_(name) {
    next_ = window_.size();
    p_ = window_.data() + std::min(h.body_offset, window_.size());
    end_ = window_.data() + window_.size();
  }

  // Where the cursor is, for messages.
  std::string where(const Element& e, size_t item) const {
    std::string s = name_ + ": " + e.name + " " + std::to_string(item);
    if (format_ == Format::ascii) s += " (line " + std::to_string(header_lines_ + text_.line()) + ")";
    return s;
  }

  double value(Type t, const Element& e, size_t item) {
    double v;
    if (format_ == Format::ascii) {
      text_.skip_space();
      if (!text_.number(v)) {
        if (text_.at_end()) truncated(e, item);
        throw InputError(where(e, item) + ": expected a number");
      }
      return v;
    }
    const size_t n = size_of(t);
    if (size_t(end_ - p_) < n) refill();
    if (size_t(end_ - p_) < n) truncated(e, item);
    unsigned char b[8];
    std::memcpy(b, p_, n);
    p_ += n;
    if (format_ == Format::big_endian) std::reverse(b, b + n);  // hosts (x86, wasm) are little-endian
    switch (t) {
      case Type::i8: return double(int8_t(b[0]));
      case Type::u8: return double(b[0]);
      case Type::i16: { int16_t x; std::memcpy(&x, b, 2); return x; }
      case Type::u16: { uint16_t x; std::memcpy(&x, b, 2); return x; }
      case Type::i32: { int32_t x; std::memcpy(&x, b, 4); return x; }
      case Type::u32: { uint32_t x; std::memcpy(&x, b, 4); return x; }
      case Type::f32: { float x; std::memcpy(&x, b, 4); return x; }
      case Type::f64: { std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

  // A list's length, checked against what is left so that a corrupt one cannot run away.
  size_t list_length(const Property& p, const Element& e, size_t item) {
    const double n = value(p.count_type, e, item);
    const size_t least = format_ == Format::ascii ? 2 : size_of(p.type);
    const size_t left = format_ == Format::ascii ? text_.remaining() : size_t(end_ - p_) + (src_->size() - next_);
    // range first: casting an ASCII length such as 1e300 to an integer is undefined
    if (!(n >= 0) || n > double(left / least + 1) || n != std::floor(n)) {
      if (n > double(left / least + 1)) truncated(e, item);
      throw InputError(where(e, item) + ": list length is not a non-negative integer");
    }
    return size_t(n);
  }

  [[noreturn]] void truncated(const Element& e, size_t item) const {
    throw InputError(where(e, item) + " of " + std::to_string(e.count) + ": the file ends early (truncated)");
  }

 private:
  // What is left of the window moves to its front, and the file fills the rest.
  void refill() {
    const size_t left = size_t(end_ - p_), n = std::min(src_->size() - next_, std::max(kWindow, left) - left);
    if (n == 0) return;
    std::memmove(window_.data(), p_, left);
    window_.resize(left + n);
    src_->read(next_, n, window_.data() + left);
    next_ += n;
    p_ = window_.data();
    end_ = p_ + window_.size();
  }

  Format format_;
  ByteSource* src_ = nullptr;
  std::string window_;
  size_t next_ = 0;  // the file offset the window's end reaches
  const char* p_ = nullptr;  // binary cursor; ASCII reads go through text_
  const char* end_ = nullptr;
  TextScanner text_;
  size_t header_lines_;
  const std::string& name_;
};

std::string number_text(double x) {
  if (std::abs(x) < 1e18 && x == double((long long)x)) return std::to_string((long long)x);
  std::ostringstream s;
  s << x;
  return s.str();
}

// Strips restart after -1; within a run every second triangle is flipped to keep the
// winding. Triangles with a repeated index are how strips turn and jump, not defects,
// so they are skipped without being counted.
void add_strips(const std::vector<long long>& strip, MeshSoup& soup) {
  size_t run = 0;  // position within the current run
  for (size_t i = 0; i < strip.size(); ++i) {
    if (strip[i] < 0) {
      run = 0;
      continue;
    }
    if (++run < 3) continue;
    uint32_t a = uint32_t(strip[i - 2]), b = uint32_t(strip[i - 1]), c = uint32_t(strip[i]);
    if (run % 2 == 0) std::swap(a, b);
    if (a != b && b != c && a != c) soup.corners.insert(soup.corners.end(), {a, b, c});
  }
}

}  // namespace

MeshSoup read_ply_soup(ByteSource& src, const std::string& name, const DeclaredVertices& declared) {
  std::string head = read_head(src);
  const Header h = parse_header(head, src.size(), name);
  size_t n_points = 0;
  const Element* vertex = nullptr;
  for (const Element& e : h.elements)
    if (e.name == "vertex") { vertex = &e; n_points = e.count; }
  if (!vertex) throw InputError(name + ": PLY header has no vertex element");
  if (declared) declared(n_points);

  // Roles of the vertex properties: 0..2 position, 3..5 colour, -1 ignored.
  std::vector<int> role(vertex->props.size(), -1);
  bool has_xyz[3] = {false, false, false};
  int color_parts = 0;
  bool color_is_float = false;
  for (size_t i = 0; i < vertex->props.size(); ++i) {
    const Property& p = vertex->props[i];
    if (p.list) continue;
    static const char* names[] = {"x", "y", "z", "red", "green", "blue",
                                  "diffuse_red", "diffuse_green", "diffuse_blue"};
    for (int r = 0; r < 9; ++r)
      if (p.name == names[r]) role[i] = r < 6 ? r : r - 3;
    if (role[i] >= 0 && role[i] < 3) has_xyz[role[i]] = true;
    if (role[i] >= 3) {
      ++color_parts;
      color_is_float = p.type == Type::f32 || p.type == Type::f64;
    }
  }
  if (!has_xyz[0] || !has_xyz[1] || !has_xyz[2])
    throw InputError(name + ": PLY vertex element lacks an x, y or z property");
  const bool colors = color_parts == 3;

  MeshSoup soup;
  bool float_xyz = h.format != Format::ascii;
  for (size_t i = 0; i < role.size(); ++i)
    if (role[i] >= 0 && role[i] < 3) float_xyz = float_xyz && vertex->props[i].type == Type::f32;
  soup.points.store_floats(float_xyz);
  soup.points.reserve(n_points);
  if (colors) soup.colors.reserve(n_points);
  for (const Element& e : h.elements)  // a triangle a face, as scans have: no doubling on the way
    if (e.name == "face") soup.corners.reserve(3 * e.count);
  std::string storage;  // an ASCII file, whole
  std::string_view text;
  if (h.format == Format::ascii) {
    std::string().swap(head);
    text = read_all(src, storage);
  }
  Body body = h.format == Format::ascii ? Body(h, text.substr(h.body_offset), name)
                                        : Body(h, src, std::move(head), name);
  std::vector<long long> indices;  // reused: no allocation per face
  std::vector<uint32_t> polygon;

  for (const Element& e : h.elements) {
    const bool is_vertex = &e == vertex;
    const bool is_face = e.name == "face", is_strips = e.name == "tristrips";
    int index_prop = -1;
    for (size_t i = 0; i < e.props.size(); ++i)
      if (e.props[i].list && (e.props[i].name == "vertex_indices" || e.props[i].name == "vertex_index"))
        index_prop = int(i);
    if ((is_face || is_strips) && index_prop < 0)
      throw InputError(name + ": PLY " + e.name + " element has no vertex_indices list");
    if (e.props.empty()) continue;

    for (size_t item = 0; item < e.count; ++item) {
      double v[6] = {0, 0, 0, 0, 0, 0};
      for (size_t pi = 0; pi < e.props.size(); ++pi) {
        const Property& p = e.props[pi];
        if (!p.list) {
          const double x = body.value(p.type, e, item);
          if (is_vertex && role[pi] >= 0) v[role[pi]] = x;
          continue;
        }
        const size_t n = body.list_length(p, e, item);
        if (int(pi) != index_prop || !(is_face || is_strips)) {
          for (size_t k = 0; k < n; ++k) body.value(p.type, e, item);
          continue;
        }
        indices.resize(n);
        for (size_t k = 0; k < n; ++k) {
          const double x = body.value(p.type, e, item);
          const bool restart = is_strips && x == -1;
          if (!restart && !(x >= 0 && x < double(n_points) && x == double((long long)x)))
            throw InputError(body.where(e, item) + ": vertex index " + number_text(x) +
                             " is out of range (the file has " + std::to_string(n_points) + " vertices)");
          indices[k] = (long long)x;
        }
        if (is_strips) {
          add_strips(indices, soup);
        } else {
          polygon.assign(indices.begin(), indices.end());
          soup.add_polygon(polygon.data(), polygon.size());
        }
      }
      if (is_vertex) {
        if (!is_finite(v[0], v[1], v[2]))
          throw InputError(body.where(e, item) + ": coordinate is not finite (NaN or Inf)");
        soup.points.push_back({v[0], v[1], v[2]});
        if (colors) {
          const float s = color_is_float ? 1.f : 1.f / 255.f;
          soup.colors.push_back(OpenMesh::Vec3f(float(v[3]) * s, float(v[4]) * s, float(v[5]) * s));
        }
      }
    }
  }
  for (auto& c : soup.colors)
    for (int i = 0; i < 3; ++i) c[i] = unit_channel(c[i]);
  return soup;
}

}  // namespace dp
