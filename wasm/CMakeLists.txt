# The diffpoints core. One set of sources, three builds:
#   native (g++): the library, GoogleTest unit tests (ctest) and a native CLI for benchmarks;
#   Emscripten: an ES module for the browser's module worker, and a node flavour for the CLI.
cmake_minimum_required(VERSION 3.18)
project(diffpoints_core VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O2, never -Os: -Os makes OpenMesh code 10x slower in WebAssembly (measured).
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

set(OPENMESH_SRC "${CMAKE_CURRENT_SOURCE_DIR}/../build/openmesh-src" CACHE PATH "OpenMesh 9.0 sources (Debian source package)")
if(NOT EXISTS "${OPENMESH_SRC}/src/OpenMesh/Core/Mesh/PolyMeshT.hh")
  message(FATAL_ERROR "OpenMesh sources not found at ${OPENMESH_SRC}: run scripts/setup.sh")
endif()
# Header-only libraries from Debian (Eigen, nlohmann/json, fast_float, nanoflann). Linked
# into a folder of their own, so the Emscripten build never sees the host's /usr/include.
set(DP_HEADERS "${CMAKE_BINARY_DIR}/third_party_include")
file(MAKE_DIRECTORY "${DP_HEADERS}")
foreach(dep eigen3/Eigen nlohmann fast_float nanoflann.hpp)
  get_filename_component(dep_name ${dep} NAME)
  if(NOT EXISTS "/usr/include/${dep}")
    message(FATAL_ERROR "/usr/include/${dep} is missing: run scripts/setup.sh")
  endif()
  file(CREATE_LINK "/usr/include/${dep}" "${DP_HEADERS}/${dep_name}" SYMBOLIC)
endforeach()
add_library(third_party_headers INTERFACE)
target_include_directories(third_party_headers SYSTEM INTERFACE "${DP_HEADERS}")

option(DP_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(DP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Bad input is reported by InputError, caught at the API. WebAssembly's own exceptions
# (-fwasm-exceptions) cost nothing until one is thrown; Emscripten's JS ones (-fexceptions)
# route every call that may throw through a JS trampoline.
set(DP_WASM_EH "-fwasm-exceptions" CACHE STRING "Emscripten exception mode: -fwasm-exceptions or -fexceptions")
# -msimd128: 128-bit SIMD (every current browser and node 16+) lets the compiler vectorise
# the geometric tests; measured on a quiet machine it saves about 3% of the teapot's
# simplification (2,465 against 2,541 ms) and nothing measurable on meshes.
if(EMSCRIPTEN)
  add_compile_options(${DP_WASM_EH} -msimd128)
endif()

# OpenMesh Core (BSD-3), static, with OM_STATIC_BUILD so its IO readers register themselves.
file(GLOB_RECURSE OPENMESH_CORE_SOURCES "${OPENMESH_SRC}/src/OpenMesh/Core/*.cc")
add_library(openmesh_core STATIC ${OPENMESH_CORE_SOURCES})
target_include_directories(openmesh_core SYSTEM PUBLIC "${OPENMESH_SRC}/src")
target_compile_definitions(openmesh_core PUBLIC OM_STATIC_BUILD _USE_MATH_DEFINES)
target_compile_options(openmesh_core PRIVATE -w)

file(GLOB DP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(dpcore STATIC ${DP_SOURCES})
target_include_directories(dpcore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(dpcore PUBLIC openmesh_core third_party_headers)
target_compile_options(dpcore PRIVATE -Wall -Wextra)
target_compile_definitions(dpcore PUBLIC DP_CORE_VERSION="${PROJECT_VERSION}")

if(EMSCRIPTEN)
  set(DP_WASM_LINK
    --bind -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB -sMODULARIZE=1 -sEXPORT_NAME=createDpCore
    -sFILESYSTEM=0 -sEXIT_RUNTIME=0 ${DP_WASM_EH} -O2)
  # Browser: an ES module loaded by the module worker.
  add_executable(dpcore_web bindings/wasm_api.cpp)
  target_link_libraries(dpcore_web PRIVATE dpcore)
  target_link_options(dpcore_web PRIVATE ${DP_WASM_LINK} -sEXPORT_ES6=1 -sENVIRONMENT=web,worker)
  # Node: CommonJS (-sEXPORT_ES6 breaks under node in emscripten 3.1.6: __dirname). The
  # glue's own uncaughtException/unhandledRejection handlers rethrow from its one minified
  # line, so node printed that line (56 KB) under any error of the CLI's: the CLI handles
  # its errors itself.
  add_executable(dpcore_node bindings/wasm_api.cpp)
  target_link_libraries(dpcore_node PRIVATE dpcore)
  target_link_options(dpcore_node PRIVATE ${DP_WASM_LINK} -sENVIRONMENT=node
    -sNODEJS_CATCH_EXIT=0 -sNODEJS_CATCH_REJECTION=0)
  set_target_properties(dpcore_web PROPERTIES SUFFIX ".mjs")
  set_target_properties(dpcore_node PROPERTIES SUFFIX ".cjs")
else()
  # Native command-line tools (benchmarks): one executable per tools/*.cpp.
  file(GLOB DP_TOOLS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp")
  foreach(tool ${DP_TOOLS})
    get_filename_component(tool_name ${tool} NAME_WE)
    add_executable(${tool_name} ${tool})
    target_link_libraries(${tool_name} PRIVATE dpcore)
  endforeach()

  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB DP_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp")
  add_executable(dpcore_tests ${DP_TESTS})
  target_link_libraries(dpcore_tests PRIVATE dpcore GTest::gtest_main)
  target_compile_definitions(dpcore_tests PRIVATE
    DP_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../tests/fixtures/models")
  include(GoogleTest)
  gtest_discover_tests(dpcore_tests DISCOVERY_TIMEOUT 60)
endif()
