#!/usr/bin/env bash
# Sets everything up (idempotent), then runs every test: native (ctest) and node (WASM).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
source scripts/node_path.sh
echo "== native unit tests (ctest)"
ctest --test-dir build/native --output-on-failure -j2
echo "== decoders and readers under AddressSanitizer + UBSan"
cmake -S wasm -B build/native-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDP_SANITIZE=ON >/dev/null
cmake --build build/native-asan --target dpcore_tests
build/native-asan/dpcore_tests --gtest_brief=1 --gtest_filter='DpFile*:DpCodec*:MeshReader*:PatchReader*:LineSlices*:CornerPacking*'
echo "== mesh and patch readers and the app's glTF path fuzzed, 2,000 inputs each (bench/fuzz_readers.sh)"
bash bench/fuzz_readers.sh 2000
echo "== node tests (WebAssembly core, CLI, server)"
# The files by glob, not the directory: node 22 takes a directory for a module to run.
shopt -s globstar
node --test --test-concurrency=1 tests/**/*.test.js
echo "== screenshot tests (Playwright on SwiftShader; baselines in tests/screenshots/__snapshots__)"
npx --no-install playwright test --reporter=list
