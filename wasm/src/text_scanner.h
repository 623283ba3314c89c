// A cursor over a text buffer with fast number parsing (fast_float), for the OBJ and
// .bpt readers: iostreams parse text 3.5x slower in WebAssembly than natively.
#pragma once
#include <fast_float/fast_float.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace dp {

class TextScanner {
 public:
  // first_line: the number of the text's first line (a slice of a file, line_slices.h).
  explicit TextScanner(std::string_view text, size_t first_line = 1)
      : p_(text.data()), end_(text.data() + text.size()), line_(first_line) {}

  bool at_end() const { return p_ >= end_; }
  size_t remaining() const { return p_ < end_ ? size_t(end_ - p_) : 0; }
  size_t line() const { return line_; }

  // Skips spaces and tabs (not newlines) and `\` line continuations.
  void skip_blanks() {
    while (p_ < end_) {
      if (*p_ == ' ' || *p_ == '\t' || *p_ == '\r') {
        ++p_;
      } else if (*p_ == '\\' && p_ + 1 < end_ && (p_[1] == '\n' || p_[1] == '\r')) {
        ++p_;
        if (*p_ == '\r' && p_ + 1 < end_ && p_[1] == '\n') ++p_;
        ++p_;
        ++line_;
      } else {
        break;
      }
    }
  }
  // Skips whitespace including newlines.
  void skip_space() {
    for (;;) {
      skip_blanks();
      if (p_ < end_ && *p_ == '\n') { ++p_; ++line_; } else break;
    }
  }
  bool at_line_end() {
    skip_blanks();
    return p_ >= end_ || *p_ == '\n' || *p_ == '#';
  }
  // Moves past the end of the current line.
  void next_line() {
    while (p_ < end_ && *p_ != '\n') ++p_;
    if (p_ < end_) { ++p_; ++line_; }
  }
  // The next whitespace-delimited token on this line (empty at line end).
  std::string_view token() {
    if (at_line_end()) return {};
    const char* b = p_;
    while (p_ < end_ && *p_ != ' ' && *p_ != '\t' && *p_ != '\r' && *p_ != '\n') ++p_;
    return {b, size_t(p_ - b)};
  }
  bool number(double& out) {
    skip_blanks();
    auto r = fast_float::from_chars(p_, end_, out);
    if (r.ec != std::errc() || !(r.ptr == end_ || is_delim(*r.ptr))) return false;
    p_ = r.ptr;
    return true;
  }
  bool integer(long long& out) {
    std::string_view t = token();
    if (t.empty()) return false;
    size_t i = 0;
    bool neg = false;
    if (t[0] == '-' || t[0] == '+') { neg = t[0] == '-'; i = 1; }
    if (i == t.size()) return false;
    long long v = 0;
    for (; i < t.size(); ++i) {
      if (t[i] < '0' || t[i] > '9') return false;
      if (v > (INT64_MAX - 9) / 10) return false;
      v = v * 10 + (t[i] - '0');
    }
    out = neg ? -v : v;
    return true;
  }
  // The integer that starts the next token, the rest of which is skipped: the vertex index
  // of an OBJ face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`. Leaves the cursor on failure.
  bool leading_integer(long long& out) {
    skip_blanks();
    const char* b = p_;
    bool neg = false;
    if (p_ < end_ && (*p_ == '-' || *p_ == '+')) { neg = *p_ == '-'; ++p_; }
    const char* digits = p_;
    long long v = 0;
    for (; p_ < end_ && *p_ >= '0' && *p_ <= '9'; ++p_) {
      if (v > (INT64_MAX - 9) / 10) { p_ = b; return false; }
      v = v * 10 + (*p_ - '0');
    }
    if (p_ == digits || !(p_ == end_ || is_delim(*p_))) { p_ = b; return false; }
    while (p_ < end_ && *p_ != ' ' && *p_ != '\t' && *p_ != '\r' && *p_ != '\n') ++p_;
    out = neg ? -v : v;
    return true;
  }

 private:
  static bool is_delim(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '/'; }
  const char* p_;
  const char* end_;
  size_t line_ = 1;
};

}  // namespace dp
