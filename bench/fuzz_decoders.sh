#!/usr/bin/env bash
# Fuzzes both .dp decoders with 100,000 mutated files each (or $1), the C++ one built with
# AddressSanitizer + UBSan, seeded by the committed test vectors; then as many again with
# the checksums resealed after mutating, which reach the record decoders (the compressed
# chunk's entropy decoder above all), seeded by the compressed vectors. The JS decoder also gets
# version-2 seeds (the C++ fuzzer reads version 1). Prints one line a run.
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-100000}
# Version-2 seeds (hierarchies, packed and compressed), built here: the vectors are version 1.
v2=build/fuzz-v2
mkdir -p "$v2"
node bin/diffpoints.js build tests/fixtures/models/suzanne.obj --levels 3 -o "$v2/suzanne_v2_packed.dp" >/dev/null
node bin/diffpoints.js build tests/fixtures/models/suzanne.obj --levels 3 --compress -o "$v2/suzanne_v2_compressed.dp" >/dev/null
node bin/diffpoints.js build tests/fixtures/models/teapot.bpt --grid 6 --levels 3 --fit -o "$v2/teapot_grid6_v2_fit_packed.dp" >/dev/null
cmake -S wasm -B build/native-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDP_SANITIZE=ON >/dev/null
cmake --build build/native-asan --target dp_fuzz >/dev/null
build/native-asan/dp_fuzz "$n" tests/vectors/*.dp
node bench/fuzz_js_decoder.js "$n" tests/vectors/*.dp "$v2"/*.dp
build/native-asan/dp_fuzz --reseal "$n" tests/vectors/*_compressed.dp
node bench/fuzz_js_decoder.js --reseal "$n" tests/vectors/*_compressed.dp "$v2"/*_compressed.dp
