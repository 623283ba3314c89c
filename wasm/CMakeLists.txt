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
# -O1 -g1 (after the build type's -O2 -g): what AddressSanitizer's docs advise, line tables for
# its reports, and a compile that is much faster than with full debug information.
if(DP_SANITIZE)
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Bad input is reported by InputError, caught at the API. WebAssembly's own exceptions
# (-fwasm-exceptions) cost nothing until one is thrown; Emscripten's JS ones (-fexceptions)
# route every call that may throw through a JS trampoline. With threads (-pthread) emscripten
# 3.1.6 cannot catch WebAssembly's exceptions (every InputError escaped to JavaScript as a bare
# WebAssembly.Exception), so the threaded node flavour uses the JS ones.
set(DP_WASM_EH "-fwasm-exceptions" CACHE STRING "Emscripten exception mode: -fwasm-exceptions or -fexceptions")
# -msimd128: 128-bit SIMD (every current browser and node 16+) lets the compiler vectorise
# the geometric tests; measured on a quiet machine it saves about 3% of the teapot's
# simplification (2,465 against 2,541 ms) and nothing measurable on meshes.
if(EMSCRIPTEN)
  set(DP_WASM_FLAGS ${DP_WASM_EH} -msimd128)
  set(DP_WASM_MT_FLAGS -fexceptions -msimd128 -pthread)
endif()

file(GLOB_RECURSE OPENMESH_CORE_SOURCES "${OPENMESH_SRC}/src/OpenMesh/Core/*.cc")
# Its IO (16 of its 25 files, readers and writers) is not ours to use: the core reads every
# format itself (mesh_reader.cpp); leaving it out saves most of OpenMesh's compile in each of
# the four builds (native, ASan, web, threaded node).
list(FILTER OPENMESH_CORE_SOURCES EXCLUDE REGEX "/Core/IO/")
file(GLOB DP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
# The core library `name` over OpenMesh's Core (BSD-3, static) built as `openmesh`, both
# compiled with the flags that follow (the threaded WebAssembly flavour needs every object
# built with -pthread).
function(dp_core_library name openmesh)
  add_library(${openmesh} STATIC ${OPENMESH_CORE_SOURCES})
  target_include_directories(${openmesh} SYSTEM PUBLIC "${OPENMESH_SRC}/src")
  target_compile_definitions(${openmesh} PUBLIC OM_STATIC_BUILD _USE_MATH_DEFINES)
  target_compile_options(${openmesh} PRIVATE ${ARGN} -w)
  add_library(${name} STATIC ${DP_SOURCES})
  target_include_directories(${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
  target_link_libraries(${name} PUBLIC ${openmesh} third_party_headers)
  target_compile_options(${name} PRIVATE ${ARGN} -Wall -Wextra)
  target_compile_definitions(${name} PUBLIC DP_CORE_VERSION="${PROJECT_VERSION}")
endfunction()
dp_core_library(dpcore openmesh_core ${DP_WASM_FLAGS})
if(NOT EMSCRIPTEN)
  find_package(Threads REQUIRED)
  target_link_libraries(dpcore PUBLIC Threads::Threads)
endif()

if(EMSCRIPTEN)
  # The heap grows 16 MB at a time: the default grows by a fifth (up to 96 MB) beyond what a
  # big model's build asks for, memory the page holds and never uses.
  set(DP_WASM_LINK
    --bind -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB -sMEMORY_GROWTH_LINEAR_STEP=16MB -sMODULARIZE=1
    -sEXPORT_NAME=createDpCore -sFILESYSTEM=0 -sEXIT_RUNTIME=0 -O2)
  # Browser: an ES module loaded by the module worker.
  add_executable(dpcore_web bindings/wasm_api.cpp)
  target_link_libraries(dpcore_web PRIVATE dpcore)
  target_compile_options(dpcore_web PRIVATE ${DP_WASM_FLAGS})
  target_link_options(dpcore_web PRIVATE ${DP_WASM_LINK} ${DP_WASM_EH} -sEXPORT_ES6=1 -sENVIRONMENT=web,worker)
  # Node: CommonJS (-sEXPORT_ES6 breaks under node in emscripten 3.1.6: __dirname). The
  # glue's own uncaughtException/unhandledRejection handlers rethrow from its one minified
  # line, so node printed that line (56 KB) under any error of the CLI's: the CLI handles
  # its errors itself.
  # Threads (issue 14: tiles built by a pool): Emscripten's pthreads are node worker_threads
  # over one shared memory, so the tiles run the same C++ as natively and the output cannot
  # depend on the number of workers. The pool is made when the module loads (a build blocks
  # the main thread, which then cannot start a worker), max(2, CPUs) of them, the most
  # resolve_workers (tile_pool.cpp) hands out.
  dp_core_library(dpcore_mt openmesh_core_mt ${DP_WASM_MT_FLAGS})
  # The pool's worker script is dpcore_node.worker.js, CommonJS; the repository's package.json
  # says "type": "module", which would make node read it as an ES module.
  file(WRITE "${CMAKE_BINARY_DIR}/package.json" "{ \"type\": \"commonjs\" }\n")
  add_executable(dpcore_node bindings/wasm_api.cpp)
  target_link_libraries(dpcore_node PRIVATE dpcore_mt)
  target_compile_options(dpcore_node PRIVATE ${DP_WASM_MT_FLAGS})
  target_link_options(dpcore_node PRIVATE ${DP_WASM_LINK} ${DP_WASM_MT_FLAGS} -sENVIRONMENT=node,worker
    "-sPTHREAD_POOL_SIZE=Math.max(2,require('os').cpus().length)"
    -sNODEJS_CATCH_EXIT=0 -sNODEJS_CATCH_REJECTION=0)
  # The browser's threaded flavour, for a cross-origin isolated page (the app's server sends
  # COOP and COEP, server/app_server.js): the same pool as the CLI's, one Web Worker a
  # thread, navigator.hardwareConcurrency of them (at least 2), made when the module loads.
  # web/core_worker.js loads it where SharedArrayBuffer exists, else dpcore_web.
  add_executable(dpcore_web_mt bindings/wasm_api.cpp)
  target_link_libraries(dpcore_web_mt PRIVATE dpcore_mt)
  target_compile_options(dpcore_web_mt PRIVATE ${DP_WASM_MT_FLAGS})
  target_link_options(dpcore_web_mt PRIVATE ${DP_WASM_LINK} ${DP_WASM_MT_FLAGS} -sEXPORT_ES6=1 -sENVIRONMENT=web,worker
    "-sPTHREAD_POOL_SIZE=Math.max(2,navigator.hardwareConcurrency||2)")
  set_target_properties(dpcore_web dpcore_web_mt PROPERTIES SUFFIX ".mjs")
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
