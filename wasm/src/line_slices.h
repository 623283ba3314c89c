// A text file read in slices that end at line ends (issue 14, "parse OBJ incrementally"): a
// 10M-vertex OBJ is some 800 MB of text, which a reader should never hold whole beside its
// soup. A line continued by `\` stays in one slice with the next line; a slice grows to hold
// a line longer than the window. Bytes already in memory come as one slice, uncopied.
#pragma once
#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>

#include "byte_source.h"

namespace dp {

inline constexpr size_t kLineSliceBytes = size_t(4) << 20;

// Calls visit(lines, first_line) for consecutive slices of whole lines, first_line the
// 1-based number of the slice's first line, until it returns false or the file ends.
template <class Visit>
void for_each_line_slice(ByteSource& src, Visit&& visit, size_t window = kLineSliceBytes) {
  if (const std::string_view* m = src.memory()) {
    visit(*m, size_t(1));
    return;
  }
  // The end of the last line in buf[0, n) that does not continue onto the next; 0 if none.
  auto whole_lines = [](const std::string& buf, size_t n) {
    for (size_t i = n; i-- > 0;) {
      if (buf[i] != '\n') continue;
      size_t j = i;
      if (j > 0 && buf[j - 1] == '\r') --j;
      if (j == 0 || buf[j - 1] != '\\') return i + 1;
    }
    return size_t(0);
  };
  std::string buf;
  size_t carried = 0, offset = 0, line = 1;
  while (offset < src.size() || carried > 0) {
    const size_t n = std::min(std::max(window, carried + window / 2) - carried, src.size() - offset);
    buf.resize(carried + n);
    src.read(offset, n, buf.data() + carried);
    offset += n;
    const size_t have = carried + n;
    const size_t end = offset == src.size() ? have : whole_lines(buf, have);
    if (end == 0) {  // one line longer than the window: read on
      carried = have;
      window *= 2;
      continue;
    }
    if (!visit(std::string_view(buf.data(), end), line)) return;
    line += size_t(std::count(buf.begin(), buf.begin() + std::ptrdiff_t(end), '\n'));
    buf.erase(0, end);
    carried = have - end;
  }
}

}  // namespace dp
