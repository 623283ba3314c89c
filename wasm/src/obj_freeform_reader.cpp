// OBJ free-form surfaces (Wavefront OBJ spec, "Free-form curve/surface attributes"):
// `cstype [rat] bspline|bezier`, `deg du dv`, `surf s0 s1 t0 t1 v1 v2 ...`, `parm u|v ...`,
// `end`, with control points from `v x y z [w]`. Trimming (`trim`, `hole`) is ignored:
// the whole domain [s0, s1] × [t0, t1] is kept.
#include <cmath>
#include <string>

#include "input_error.h"
#include "line_slices.h"
#include "patch_readers.h"
#include "text_scanner.h"

namespace dp {

namespace {

// One `surf` ... `end` block as written; indices are 0-based, checked once all `v` are read.
struct SurfBlock {
  size_t line = 0;
  bool rational = false, bezier = false;
  int du = 0, dv = 0;
  double s0 = 0, s1 = 0, t0 = 0, t1 = 0;
  std::vector<long long> refs;
  std::vector<double> parm_u, parm_v;
  bool has_u = false, has_v = false;
};

class ObjFreeformParser {
 public:
  ObjFreeformParser(std::string_view text, const std::string& name) : in_(text), name_(name) {}

  std::vector<NurbsSurface> parse() {
    for (;;) {
      in_.skip_space();
      if (in_.at_end()) break;
      line_ = in_.line();
      statement(in_.token());
      in_.next_line();
    }
    if (open_ != Open::None)
      throw error(block_line_, "free-form block has no `end` before the end of the file");
    if (blocks_.empty()) throw InputError(name_ + ": no free-form surface (`surf`) found");
    std::vector<NurbsSurface> out;
    out.reserve(blocks_.size());
    for (size_t k = 0; k < blocks_.size(); ++k) out.push_back(build(blocks_[k], k));
    return out;
  }

 private:
  enum class Open { None, Surface, Curve };

  InputError error(size_t line, const std::string& what) const {
    return InputError(name_ + ":" + std::to_string(line) + ": " + what);
  }

  double number(const char* what) {
    double x = 0;
    TextScanner probe = in_;
    if (in_.at_line_end()) throw error(line_, std::string("missing ") + what);
    if (!in_.number(x))
      throw error(line_, std::string(what) + " '" + std::string(probe.token()) + "' is not a number");
    if (!std::isfinite(x)) throw error(line_, std::string(what) + " is not finite");
    return x;
  }

  void statement(std::string_view kw) {
    if (kw == "v") {
      vertex();
    } else if (kw == "cstype") {
      cstype();
    } else if (kw == "deg") {
      du_ = degree("degree");
      dv_ = in_.at_line_end() ? 0 : degree("second degree");
    } else if (kw == "surf") {
      begin(Open::Surface);
      surf();
    } else if (kw == "curv" || kw == "curv2") {
      begin(Open::Curve);
    } else if (kw == "parm") {
      parm();
    } else if (kw == "end") {
      if (open_ == Open::None) throw error(line_, "`end` without an open `surf` or curve");
      if (open_ == Open::Surface) blocks_.push_back(std::move(block_));
      open_ = Open::None;
    }
    // Anything else (vt, vn, vp, f, g, o, s, usemtl, trim, hole, ...) does not change the surfaces.
  }

  // `v x y z [w]`: Cartesian xyz and the weight w (default 1); more values (vertex colours)
  // carry no weight.
  void vertex() {
    Eigen::Vector4d v(0, 0, 0, 1);
    for (int i = 0; i < 3; ++i) v[i] = number("vertex coordinate");
    int extra = 0;
    double first_extra = 1;
    while (!in_.at_line_end()) {
      const double x = number("vertex value");
      if (extra++ == 0) first_extra = x;
    }
    if (extra == 1) v.w() = first_extra;
    vertices_.push_back(v);
  }

  void cstype() {
    std::string_view t = in_.token();
    rational_ = t == "rat";
    if (rational_) t = in_.token();
    if (t == "bspline") {
      bezier_ = false;
    } else if (t == "bezier") {
      bezier_ = true;
    } else {
      throw error(line_, "unsupported cstype '" + std::string(t) +
                             "' (expected [rat] bspline or [rat] bezier)");
    }
    has_cstype_ = true;
  }

  int degree(const char* what) {
    long long d = 0;
    TextScanner probe = in_;
    if (!in_.integer(d))
      throw error(line_, std::string(what) + " '" + std::string(probe.token()) + "' is not an integer");
    if (d < 1 || d > 16)
      throw error(line_, std::string(what) + " " + std::to_string(d) + " is out of range (1 to 16)");
    return int(d);
  }

  void begin(Open what) {
    if (open_ != Open::None)
      throw error(line_, "new free-form block before the `end` of the one at line " +
                             std::to_string(block_line_));
    open_ = what;
    block_line_ = line_;
  }

  // `surf s0 s1 t0 t1 v1 v2 ...`: control points u fastest, each `v[/vt[/vn]]`, 1-based,
  // negative counting back from the latest `v`.
  void surf() {
    if (!has_cstype_) throw error(line_, "`surf` before any `cstype`");
    if (du_ == 0 || dv_ == 0) throw error(line_, "`surf` needs `deg du dv` with two degrees");
    block_ = SurfBlock{};
    block_.line = line_;
    block_.rational = rational_;
    block_.bezier = bezier_;
    block_.du = du_;
    block_.dv = dv_;
    block_.s0 = number("surf parameter s0");
    block_.s1 = number("surf parameter s1");
    block_.t0 = number("surf parameter t0");
    block_.t1 = number("surf parameter t1");
    while (!in_.at_line_end()) {
      const std::string_view t = in_.token();
      long long index = 0;
      if (!parse_index(t, index) || index == 0)
        throw error(line_, "control point reference '" + std::string(t) + "' is not a vertex index");
      if (index < 0) {
        index += (long long)vertices_.size();
        if (index < 0)
          throw error(line_, "control point reference " + std::string(t) + " is out of range (only " +
                                 std::to_string(vertices_.size()) + " vertices so far)");
      } else {
        index -= 1;
      }
      block_.refs.push_back(index);
    }
    if (block_.refs.empty()) throw error(line_, "`surf` lists no control points");
  }

  // The first number of `v/vt/vn`.
  static bool parse_index(std::string_view t, long long& out) {
    size_t i = 0;
    const bool negative = !t.empty() && t[0] == '-';
    if (negative || (!t.empty() && t[0] == '+')) i = 1;
    long long v = 0;
    size_t digits = 0;
    for (; i < t.size() && t[i] != '/'; ++i, ++digits) {
      if (t[i] < '0' || t[i] > '9' || v > (1LL << 40)) return false;
      v = v * 10 + (t[i] - '0');
    }
    out = negative ? -v : v;
    return digits > 0;
  }

  // `parm u|v p0 p1 ...`: the knot vector (bspline) or the segment breakpoints (bezier).
  void parm() {
    if (open_ == Open::Curve) return;  // a curve's own parameters
    if (open_ != Open::Surface) throw error(line_, "`parm` outside a `surf` block");
    const std::string_view dir = in_.token();
    if (dir != "u" && dir != "v")
      throw error(line_, "`parm` direction '" + std::string(dir) + "' (expected u or v)");
    std::vector<double>& values = dir == "u" ? block_.parm_u : block_.parm_v;
    (dir == "u" ? block_.has_u : block_.has_v) = true;
    values.clear();
    while (!in_.at_line_end()) values.push_back(number("parameter value"));
  }

  // Knot vector for one direction: bspline `parm` is the full vector; bezier `parm` lists
  // K+1 breakpoints of K segments of degree p sharing end points (K·p + 1 control points),
  // i.e. the B-spline with every breakpoint repeated p times and the ends p + 1 times.
  std::vector<double> knots(const SurfBlock& b, const std::vector<double>& parm, int p,
                            char dir) const {
    if (!b.bezier) {
      if (parm.size() < size_t(2 * p + 2))
        throw error(b.line, "parm " + std::string(1, dir) + " has " + std::to_string(parm.size()) +
                                " knots, degree " + std::to_string(p) + " needs at least " +
                                std::to_string(2 * p + 2));
      return parm;
    }
    if (parm.size() < 2)
      throw error(b.line, "bezier parm " + std::string(1, dir) + " needs at least 2 breakpoints");
    std::vector<double> k;
    for (size_t i = 0; i < parm.size(); ++i) {
      const int repeat = i == 0 || i + 1 == parm.size() ? p + 1 : p;
      k.insert(k.end(), size_t(repeat), parm[i]);
    }
    return k;
  }

  NurbsSurface build(const SurfBlock& b, size_t index) const {
    if (!b.has_u || !b.has_v)
      throw error(b.line, std::string("surface has no `parm ") + (b.has_u ? "v" : "u") + "` before `end`");
    NurbsSurface s;
    s.degree_u = b.du;
    s.degree_v = b.dv;
    s.knots_u = knots(b, b.parm_u, b.du, 'u');
    s.knots_v = knots(b, b.parm_v, b.dv, 'v');
    s.count_u = int(s.knots_u.size()) - b.du - 1;
    s.count_v = int(s.knots_v.size()) - b.dv - 1;
    if (size_t(s.count_u) * size_t(s.count_v) != b.refs.size())
      throw error(b.line, "knot count mismatch: the parm u and v values imply " +
                              std::to_string(s.count_u) + " x " + std::to_string(s.count_v) +
                              " control points, but `surf` lists " + std::to_string(b.refs.size()));
    s.control.reserve(b.refs.size());
    for (long long r : b.refs) {
      if (r >= (long long)vertices_.size())
        throw error(b.line, "control point index " + std::to_string(r + 1) +
                                " is out of range (the file has " + std::to_string(vertices_.size()) +
                                " vertices)");
      Eigen::Vector4d c = vertices_[size_t(r)];
      if (!b.rational) c.w() = 1.0;
      s.control.push_back(c);
    }
    s.u0 = b.s0;
    s.u1 = b.s1;
    s.v0 = b.t0;
    s.v1 = b.t1;
    validate_nurbs(s, name_ + ":" + std::to_string(b.line) + ": surface " + std::to_string(index));
    return s;
  }

  TextScanner in_;
  const std::string& name_;
  size_t line_ = 0;
  std::vector<Eigen::Vector4d> vertices_;
  bool has_cstype_ = false, rational_ = false, bezier_ = false;
  int du_ = 0, dv_ = 0;
  Open open_ = Open::None;
  size_t block_line_ = 0;
  SurfBlock block_;
  std::vector<SurfBlock> blocks_;
};

}  // namespace

bool obj_has_freeform(std::string_view text) {
  constexpr std::string_view kw = "cstype";
  size_t pos = 0;
  while (pos < text.size()) {
    while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t')) ++pos;
    if (text.compare(pos, kw.size(), kw) == 0 && pos + kw.size() < text.size() &&
        (text[pos + kw.size()] == ' ' || text[pos + kw.size()] == '\t'))
      return true;
    const size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) break;
    pos = eol + 1;
  }
  return false;
}

bool obj_has_freeform(ByteSource& src) {
  bool found = false;
  for_each_line_slice(src, [&](std::string_view lines, size_t) { return !(found = obj_has_freeform(lines)); });
  return found;
}

std::vector<NurbsSurface> read_obj_freeform(std::string_view text, const std::string& name) {
  return ObjFreeformParser(text, name).parse();
}

}  // namespace dp
