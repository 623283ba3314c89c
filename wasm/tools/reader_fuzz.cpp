// Seeded mutation fuzzer for the mesh and patch readers (issue 13).
//   reader_fuzz <reader> <iterations> <seed>...   mutates the seeds, reads each result
//   reader_fuzz <reader> --stdin                  reads inputs framed as u32 length + bytes
//   reader_fuzz <reader> --only <i> <seed>...     writes mutated input i to stdout
// <reader>: obj, ply, off, stl (read_mesh, repairs included), obj-freeform, bpt, and arrays:
// the page's triangle arrays (read_mesh_arrays), an input being u32 n, n float32 positions,
// then u32 vertex numbers to its end (bench/fuzz_gltf.js writes them from glTF files).
// Input i is a function of (i, seeds) alone, so a crash found at i is reproduced with
// --only. One line of counts at the end: inputs, refused (InputError), read, crashes (any
// other exception; under -DDP_SANITIZE=ON a memory error or undefined behaviour aborts the
// run after printing `crash at input i`), hangs (an input over 5 s), the largest single
// allocation and the largest peak of live heap an input caused (with ASan, whose allocator
// reports them), and that peak over the input's size (at least 4 KiB). Exit status 1 unless no crash or hang.
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "input_error.h"
#include "mesh_reader.h"
#include "patch_readers.h"

#if defined(__SANITIZE_ADDRESS__)
extern "C" {
int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, size_t),
                                              void (*free_hook)(const volatile void*));
size_t __sanitizer_get_allocated_size(const volatile void* p);
void __sanitizer_set_death_callback(void (*callback)(void));
}
#endif

namespace {

constexpr unsigned kHangSeconds = 5;
volatile long g_input = -1;  // the input being read, for the crash and hang messages

// Heap accounting through ASan's allocator hooks (single-threaded: the readers are).
size_t g_live = 0, g_peak = 0, g_largest = 0;
#if defined(__SANITIZE_ADDRESS__)
void on_malloc(const volatile void*, size_t n) {
  g_live += n;
  g_peak = std::max(g_peak, g_live);
  g_largest = std::max(g_largest, n);
}
void on_free(const volatile void* p) { g_live -= std::min(g_live, __sanitizer_get_allocated_size(p)); }
void on_death() { std::fprintf(stderr, "crash at input %ld\n", long(g_input)); }
#endif

void on_alarm(int) {
  char msg[64];
  const int n = std::snprintf(msg, sizeof msg, "hang at input %ld\n", long(g_input));
  if (write(2, msg, size_t(n)) < 0) {}
  _exit(3);
}

// SplitMix64: input i's mutations come from a generator seeded with i alone.
struct Rng {
  uint64_t s;
  uint64_t operator()() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  size_t below(size_t n) { return n ? size_t((*this)() % n) : 0; }
};

// Values that break readers which trust what they read.
const char* const kExtremes[] = {"0", "-1", "1", "3", "255", "65535", "2147483647", "2147483648", "4294967295",
                                 "18446744073709551616", "99999999999999999999", "1e308", "-1e308", "1e-320",
                                 "nan", "inf", "-inf", "0x10", "1.5", "", "\n", "/", "//"};

// [begin, end) of line k's text in s (k counted modulo the line count).
std::pair<size_t, size_t> line_range(const std::string& s, size_t pick) {
  const size_t lines = size_t(std::count(s.begin(), s.end(), '\n')) + 1;
  size_t k = pick % lines, b = 0;
  while (k-- > 0) b = s.find('\n', b) + 1;
  const size_t e = s.find('\n', b);
  return {b, e == std::string::npos ? s.size() : e + 1};
}

// One edit. Byte edits (flip, overwrite, truncate, insert, erase, an extreme 32-bit
// field) serve binary formats; token and line edits (a number replaced by an extreme, a
// line of the file repeated, dropped or moved) reach the text parsers' deeper states.
void edit(std::string& s, const std::string& seed, Rng& rng) {
  const size_t at = rng.below(s.size());
  switch (rng.below(10)) {
    case 0: s[at] = char(s[at] ^ (1 << rng.below(8))); break;
    case 1: s[at] = char(rng()); break;
    case 2: s.resize(at); break;
    case 3: s.insert(at, 1 + rng.below(8), char(rng())); break;
    case 4: s.erase(at, 1 + rng.below(16)); break;
    case 5: {
      const uint32_t v = rng.below(2) ? 0xFFFFFFFFu : uint32_t(rng.below(70000));
      for (size_t k = 0; k < 4 && at + k < s.size(); ++k) s[at + k] = char(v >> (8 * k));
      break;
    }
    case 6: {  // a token (a run of non-blanks) replaced by an extreme value
      size_t b = at;
      while (b > 0 && !std::isspace((unsigned char)s[b - 1])) --b;
      size_t e = at;
      while (e < s.size() && !std::isspace((unsigned char)s[e])) ++e;
      s.replace(b, e - b, kExtremes[rng.below(std::size(kExtremes))]);
      break;
    }
    case 7: {  // a line of the seed inserted, possibly many times
      const auto [b, e] = line_range(seed, rng());
      const std::string line = seed.substr(b, e - b);
      const size_t where = line_range(s, rng()).first, times = rng.below(4) ? 1 : 1 + rng.below(64);
      for (size_t k = 0; k < times; ++k) s.insert(std::min(where, s.size()), line);
      break;
    }
    case 8: {  // a line dropped
      const auto [b, e] = line_range(s, rng());
      s.erase(b, e - b);
      break;
    }
    default: {  // a line moved
      const auto [b, e] = line_range(s, rng());
      const std::string line = s.substr(b, e - b);
      s.erase(b, e - b);
      s.insert(std::min(line_range(s, rng()).first, s.size()), line);
    }
  }
}

std::string mutate(const std::vector<std::string>& seeds, long i) {
  Rng rng{uint64_t(i) * 2654435761u + 13};
  const std::string& seed = seeds[size_t(i) % seeds.size()];
  std::string s = seed;
  const size_t edits = 1 + rng.below(4);
  for (size_t e = 0; e < edits && !s.empty(); ++e) edit(s, seed, rng);
  return s;
}

// Reads one input as the build pipeline would; throws what the reader throws.
void read_as(const std::string& reader, const std::string& bytes) {
  if (reader == "obj-freeform") {
    dp::read_obj_freeform(bytes, "fuzz.obj");
  } else if (reader == "bpt") {
    dp::read_bpt(bytes, "fuzz.bpt");
  } else if (reader == "arrays") {
    uint32_t n = 0;
    if (bytes.size() < 4) throw dp::InputError("fuzz arrays: no position count");
    std::memcpy(&n, bytes.data(), 4);
    const size_t floats_end = 4 + size_t(n) * 4;
    if (floats_end > bytes.size()) throw dp::InputError("fuzz arrays: fewer positions than counted");
    std::vector<float> position(n);
    std::memcpy(position.data(), bytes.data() + 4, size_t(n) * 4);
    std::vector<uint32_t> index((bytes.size() - floats_end) / 4);
    std::memcpy(index.data(), bytes.data() + floats_end, index.size() * 4);
    dp::MeshReadReport report;
    dp::read_mesh_arrays(position, index, "fuzz.gltf", &report);
  } else {
    dp::MeshReadReport report;
    dp::read_mesh(bytes, "fuzz." + reader, &report);
  }
}

struct Counts {
  long inputs = 0, refused = 0, read = 0, crashes = 0, hangs = 0;
  double slowest_ms = 0;
  size_t largest = 0, peak = 0;
  double peak_per_byte = 0;
};

void run_one(const std::string& reader, const std::string& bytes, long i, Counts& c) {
  g_input = i;
  const size_t base = g_live;
  g_peak = g_live;
  g_largest = 0;
  alarm(kHangSeconds);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    read_as(reader, bytes);
    ++c.read;
  } catch (const dp::InputError&) {
    ++c.refused;
  } catch (const std::exception& e) {
    ++c.crashes;
    std::fprintf(stderr, "crash at input %ld: %s\n", i, e.what());
  }
  alarm(0);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ++c.inputs;
  c.slowest_ms = std::max(c.slowest_ms, ms);
  c.hangs += ms > kHangSeconds * 1000.0;
  const size_t peak = g_peak - base;
  c.largest = std::max(c.largest, g_largest);
  c.peak = std::max(c.peak, peak);
  // a few-byte input still costs the reader's fixed kilobytes: inputs count as 4 KiB at least
  c.peak_per_byte = std::max(c.peak_per_byte, double(peak) / double(std::max<size_t>(bytes.size(), 4096)));
}

bool read_framed(std::istream& in, std::string& out) {
  uint32_t n = 0;
  if (!in.read(reinterpret_cast<char*>(&n), 4)) return false;
  out.resize(n);
  return bool(in.read(out.data(), n));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: reader_fuzz <obj|ply|off|stl|obj-freeform|bpt> <iterations> <seed>...\n"
                         "       reader_fuzz <reader> --stdin | --only <i> <seed>...\n");
    return 2;
  }
  const std::string reader = argv[1], mode = argv[2];
  const bool only = mode == "--only", framed = mode == "--stdin";
  std::vector<std::string> seeds;
  for (int k = only ? 4 : 3; k < argc; ++k) {
    std::ifstream in(argv[k], std::ios::binary);
    seeds.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    read_as(reader, seeds.back());  // every seed must be valid
  }
  if (only) {
    const std::string s = mutate(seeds, std::stol(argv[3]));
    std::fwrite(s.data(), 1, s.size(), stdout);
    return 0;
  }
  if (!framed && seeds.empty()) {
    std::fprintf(stderr, "reader_fuzz: no seeds\n");
    return 2;
  }
  signal(SIGALRM, on_alarm);
#if defined(__SANITIZE_ADDRESS__)
  __sanitizer_set_death_callback(on_death);
  __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
#endif
  const auto t0 = std::chrono::steady_clock::now();
  Counts c;
  if (framed) {
    std::string bytes;
    for (long i = 0; read_framed(std::cin, bytes); ++i) run_one(reader, bytes, i, c);
  } else {
    const long iterations = std::stol(mode);
    for (long i = 0; i < iterations; ++i) run_one(reader, mutate(seeds, i), i, c);
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
#if defined(__SANITIZE_ADDRESS__)
  std::printf("%s: %ld inputs, refused %ld, read %ld, crashes %ld, hangs %ld, slowest %.0f ms, "
              "largest allocation %zu B, largest peak %zu B (%.0f B per input byte), max RSS %ld MiB, %.0f s\n",
              reader.c_str(), c.inputs, c.refused, c.read, c.crashes, c.hangs, c.slowest_ms, c.largest, c.peak,
              c.peak_per_byte, ru.ru_maxrss / 1024, seconds);
#else
  std::printf("%s: %ld inputs, refused %ld, read %ld, crashes %ld, hangs %ld, slowest %.0f ms, max RSS %ld MiB, %.0f s\n",
              reader.c_str(), c.inputs, c.refused, c.read, c.crashes, c.hangs, c.slowest_ms, ru.ru_maxrss / 1024, seconds);
#endif
  return c.crashes || c.hangs ? 1 : 0;
}
