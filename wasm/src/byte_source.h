// A model file read in slices (issue 14, "read dropped files in slices"): a 10M-vertex
// binary PLY is 380 MB, and holding it whole in WebAssembly memory beside its soup was most
// of a big build's peak. The binary PLY reader pulls its body through a window of a few
// megabytes; formats read at once take the whole file through read_all (one copy).
// Implemented over memory here, over a File (FileReaderSync) or a file descriptor in JS
// (wasm_api.cpp's JsByteSource).
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace dp {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual size_t size() const = 0;
  // Copies bytes [offset, offset + n) to dst; offset + n <= size().
  virtual void read(size_t offset, size_t n, char* dst) = 0;
  // The bytes themselves where they are in memory already.
  virtual const std::string_view* memory() const { return nullptr; }
};

class MemorySource final : public ByteSource {
 public:
  explicit MemorySource(std::string_view bytes) : bytes_(bytes) {}
  size_t size() const override { return bytes_.size(); }
  void read(size_t offset, size_t n, char* dst) override { bytes_.copy(dst, n, offset); }
  const std::string_view* memory() const override { return &bytes_; }

 private:
  std::string_view bytes_;
};

// The whole file, for the readers that parse it at once: the source's own bytes where it
// has them, else read into `storage`.
inline std::string_view read_all(ByteSource& src, std::string& storage) {
  if (const std::string_view* m = src.memory()) return *m;
  storage.assign(src.size(), '\0');
  if (!storage.empty()) src.read(0, storage.size(), storage.data());
  return storage;
}

}  // namespace dp
