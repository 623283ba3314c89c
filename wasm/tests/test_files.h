// Reading the test models (DP_MODELS_DIR = tests/fixtures/models); empty when a file is missing.
#pragma once
#include <fstream>
#include <sstream>
#include <string>

namespace dp {

inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace dp
