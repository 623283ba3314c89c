#!/usr/bin/env bash
# Fuzzes both .dp decoders with 100,000 mutated files each (or $1), the C++ one built with
# AddressSanitizer + UBSan, seeded by the committed test vectors; then as many again with
# the checksums resealed after mutating, which reach the record decoders (the compressed
# chunk's entropy decoder above all), seeded by the compressed vectors. Prints one line a run.
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-100000}
cmake -S wasm -B build/native-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDP_SANITIZE=ON >/dev/null
cmake --build build/native-asan --target dp_fuzz >/dev/null
build/native-asan/dp_fuzz "$n" tests/vectors/*.dp
node bench/fuzz_js_decoder.js "$n" tests/vectors/*.dp
build/native-asan/dp_fuzz --reseal "$n" tests/vectors/*_compressed.dp
node bench/fuzz_js_decoder.js --reseal "$n" tests/vectors/*_compressed.dp
