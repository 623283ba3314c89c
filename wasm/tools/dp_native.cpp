// Native twin of `diffpoints build` for benchmarks: the same pipeline without WebAssembly,
// so one run can report native and WASM times side by side.
//   dp_native <model> [-o out.dp] [--eps E] [--delta D] [--grid N] [--curvature taubin|quadric] [--no-simplify] [--fit] [--raw]
// Prints the build report as one JSON line.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "build_pipeline.h"
#include "dp_file.h"
#include "dp_json.h"
#include "input_error.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: dp_native <model> [-o out.dp] [--eps E] [--delta D] [--grid N] [--curvature C] [--no-simplify] [--fit] [--raw]\n");
    return 2;
  }
  dp::BuildOptions options;
  std::string model = argv[1], out;
  bool raw = false;
  for (int i = 2; i < argc; ++i) {
    const std::string flag = argv[i];
    // Switches first; every other flag takes the next argument as its value.
    if (flag == "--raw") raw = true;
    else if (flag == "--no-simplify") options.simplify = false;
    else if (flag == "--fit") options.fit = true;
    else if (i + 1 >= argc) {
      std::fprintf(stderr, "dp_native: %s needs a value\n", flag.c_str());
      return 2;
    } else {
      const std::string value = argv[++i];
      if (flag == "-o") out = value;
      else if (flag == "--eps") options.eps = std::atof(value.c_str());
      else if (flag == "--delta") options.delta = std::atof(value.c_str());
      else if (flag == "--grid") options.grid = std::atoi(value.c_str());
      else if (flag == "--curvature")
        options.curvature = value == "taubin" ? dp::CurvatureEstimator::Taubin : dp::CurvatureEstimator::Quadric;
      else {
        std::fprintf(stderr, "dp_native: unknown flag %s\n", flag.c_str());
        return 2;
      }
    }
  }
  std::ifstream in(model, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot open\n", model.c_str());
    return 1;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();
  try {
    dp::BuildResult result = dp::build_differential_points(bytes, model, options);
    const std::vector<uint8_t> file = dp::encode_build(result, raw ? dp::DpEncoding::Raw : dp::DpEncoding::Packed);
    if (!out.empty()) std::ofstream(out, std::ios::binary).write(reinterpret_cast<const char*>(file.data()), file.size());
    std::cout << dp::build_report_json(result, file.size()).dump() << "\n";
  } catch (const dp::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
