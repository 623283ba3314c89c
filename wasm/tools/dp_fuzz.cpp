// Seeded mutation fuzzer for the C++ .dp decoder.
//   dp_fuzz [--reseal] <iterations> <seed.dp>...
// Mutates the seeds (bit flips, byte overwrites, truncation, insertion, deletion; see
// tests/dp_mutations.h) and decodes each result. Reports crashes (any exception other than
// InputError; under -DDP_SANITIZE=ON memory errors abort the run), hangs (a decode over 1 s)
// and wrong accepts (a file that differs from its seed but decodes). With --reseal every
// checksum is rewritten after mutating, so the damage reaches the record decoders; a file
// that then decodes is counted as decoded (its values passed every check), not as wrong.
// Exit status 1 unless crashes, hangs and wrong accepts are all 0.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "../tests/dp_mutations.h"
#include "dp_file.h"
#include "input_error.h"

int main(int argc, char** argv) {
  const bool reseal = argc > 1 && std::string(argv[1]) == "--reseal";
  const int first = reseal ? 2 : 1;
  if (argc < first + 2) {
    std::fprintf(stderr, "usage: dp_fuzz [--reseal] <iterations> <seed.dp>...\n");
    return 2;
  }
  const long iterations = std::stol(argv[first]);
  std::vector<std::string> seeds;
  for (int i = first + 1; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    seeds.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    dp::read_dp_file(seeds.back(), argv[i]);  // every seed must be valid
  }
  std::mt19937_64 rng(20031);
  long crashes = 0, hangs = 0, wrong_accepts = 0, decoded = 0, refused = 0, unchanged = 0;
  double worst_ms = 0;
  for (long i = 0; i < iterations; ++i) {
    const std::string& seed = seeds[size_t(i) % seeds.size()];
    std::string file = dp::mutate_dp_bytes(seed, rng);
    if (reseal) dp::reseal_dp_checksums(file);
    if (file == seed) {
      ++unchanged;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    try {
      dp::read_dp_file(file, "fuzz.dp");
      ++(reseal ? decoded : wrong_accepts);
    } catch (const dp::InputError&) {
      ++refused;
    } catch (const std::exception& e) {
      ++crashes;
      std::fprintf(stderr, "iteration %ld: %s\n", i, e.what());
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    worst_ms = std::max(worst_ms, ms);
    hangs += ms > 1000.0;
  }
  std::printf("C++ decoder%s: %ld mutated files (%ld mutations left a seed unchanged): refused %ld, decoded %ld, crashes %ld, hangs %ld, wrong accepts %ld, slowest %.1f ms\n",
              reseal ? " (checksums resealed)" : "", iterations - unchanged, unchanged, refused, decoded, crashes, hangs,
              wrong_accepts, worst_ms);
  return crashes || hangs || wrong_accepts ? 1 : 0;
}
