// The test models, committed in tests/fixtures/models (DP_MODELS_DIR), so a clone runs
// every test. A missing or empty model throws: gtest reports the test as failed, naming
// the file, where an empty string would have let it skip or pass on nothing.
#pragma once
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dp {

inline std::string read_test_model(const std::string& name) {
  const std::string path = std::string(DP_MODELS_DIR) + "/" + name;
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  if (!f || ss.str().empty()) throw std::runtime_error("test model missing or empty: " + path);
  return ss.str();
}

}  // namespace dp
