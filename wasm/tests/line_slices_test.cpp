// Slices of whole lines from a source that is not in memory (line_slices.h).
#include "line_slices.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace dp {
namespace {

// A source that hides its bytes, so that they come through read() in slices.
class FileLikeSource final : public ByteSource {
 public:
  explicit FileLikeSource(std::string bytes) : bytes_(std::move(bytes)) {}
  size_t size() const override { return bytes_.size(); }
  void read(size_t offset, size_t n, char* dst) override { bytes_.copy(dst, n, offset); }

 private:
  std::string bytes_;
};

struct Slice {
  std::string text;
  size_t first_line;
};

std::vector<Slice> slices_of(const std::string& text, size_t window) {
  FileLikeSource src(text);
  std::vector<Slice> out;
  for_each_line_slice(src, [&](std::string_view lines, size_t first) {
    out.push_back({std::string(lines), first});
    return true;
  }, window);
  return out;
}

TEST(LineSlices, WholeLinesNumberedAndNothingLost) {
  std::string text;
  for (int i = 1; i <= 500; ++i) text += "v " + std::to_string(i) + " 0 0\r\n";
  text += "f 1 2 3";  // no newline at the end
  const std::vector<Slice> s = slices_of(text, 64);
  ASSERT_GT(s.size(), size_t(20));
  std::string joined;
  for (const Slice& slice : s) {
    EXPECT_EQ(slice.first_line, size_t(std::count(joined.begin(), joined.end(), '\n')) + 1);
    if (&slice != &s.back()) EXPECT_EQ(slice.text.back(), '\n');
    EXPECT_EQ(slice.text.rfind("v ", 0), 0u) << "every slice starts a line";
    joined += slice.text;
  }
  EXPECT_EQ(joined, text);
}

TEST(LineSlices, ContinuedLineAndLongLineStayWhole) {
  const std::string long_line = "f" + std::string(1000, ' ') + "1 2 3\n";
  std::string text = "v 0 0 0\nf 1 \\\n 2 \\\r\n 3\n" + long_line;
  for (int i = 0; i < 40; ++i) text += "v 1 1 1\n";
  for (size_t window : {size_t(8), size_t(12), size_t(16), size_t(64)}) {
    std::string joined;
    for (const Slice& slice : slices_of(text, window)) {
      const size_t cont = slice.text.find("\\\n"), cont_crlf = slice.text.find("\\\r\n");
      if (cont != std::string::npos) EXPECT_NE(slice.text.find(" 2 ", cont), std::string::npos) << window;
      if (cont_crlf != std::string::npos) EXPECT_NE(slice.text.find(" 3\n", cont_crlf), std::string::npos) << window;
      if (slice.text.find("f ") != std::string::npos && slice.text.find("1 2 3") != std::string::npos)
        EXPECT_NE(slice.text.find(long_line), std::string::npos) << window;
      joined += slice.text;
    }
    EXPECT_EQ(joined, text) << window;
  }
}

TEST(LineSlices, StopsWhenAsked) {
  std::string text;
  for (int i = 0; i < 100; ++i) text += "line\n";
  FileLikeSource src(text);
  int calls = 0;
  for_each_line_slice(src, [&](std::string_view, size_t) { return ++calls < 2; }, 16);
  EXPECT_EQ(calls, 2);
}

}  // namespace
}  // namespace dp
