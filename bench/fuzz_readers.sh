#!/usr/bin/env bash
# Fuzzes every mesh and patch reader with 100,000 mutated inputs each (or $1), through the
# core built with AddressSanitizer + UBSan (wasm/tools/reader_fuzz.cpp), and the app's
# glTF/GLB path in node (bench/fuzz_gltf.js: three's loader and the triangle arrays it hands the
# core, read by the same ASan build). Seeds: bench/fuzz_seeds.js (small files made from
# tests/fixtures/models). Prints a table; exit status 1 unless every row has 0 crashes
# and 0 hangs. A crash names its input: `reader_fuzz <reader> --only <i> <seeds>` rewrites it.
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-100000}
out=build/fuzz-readers
fuzz=${READER_FUZZ:-build/native-asan/reader_fuzz}  # READER_FUZZ: another ASan build of the tool
if [[ -z ${READER_FUZZ:-} ]]; then
  cmake -S wasm -B build/native-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDP_SANITIZE=ON >/dev/null
  cmake --build build/native-asan --target reader_fuzz >/dev/null
fi
rm -rf "$out" && mkdir -p "$out"
node bench/fuzz_seeds.js "$out/seeds"
s=$out/seeds
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}

status=0
printf '| reader | inputs | refused | read | crashes | hangs (> 5 s) | slowest | largest allocation | largest heap peak | peak per input byte | max RSS | time |\n'
printf '|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n'
# row <label> <log>: one table row from reader_fuzz's summary line (or its crash report)
row() {
  local label=$1 log=$2 line
  line=$(grep -E '^[a-z-]+: [0-9]+ inputs' "$log" | tail -1 || true)
  if [[ -z $line ]] || grep -qE '^(crash|hang) at input' "$log"; then
    status=1
    printf '| %s | — | — | — | %s | %s | — | — | — | — | — | — |\n' "$label" \
      "$(grep -c '^crash at input' "$log" || true)" "$(grep -c '^hang at input' "$log" || true)"
    grep -m3 -E '^(crash|hang) at input|ERROR: AddressSanitizer|runtime error' "$log" | sed 's/^/    /' >&2
    return
  fi
  sed -E 's/^[a-z-]+: ([0-9]+) inputs, refused ([0-9]+), read ([0-9]+), crashes ([0-9]+), hangs ([0-9]+), slowest ([0-9]+ ms), largest allocation ([0-9]+) B, largest peak ([0-9]+) B \(([0-9]+) B per input byte\), max RSS ([0-9]+ MiB), ([0-9]+) s$/| '"$label"' | \1 | \2 | \3 | \4 | \5 | \6 | \7 B | \8 B | \9 |/' <<<"$line" | tr -d '\n'
  sed -E 's/.*max RSS ([0-9]+ MiB), ([0-9]+) s$/ \1 | \2 s |/' <<<"$line"
  grep -qE 'crashes 0, hangs 0' <<<"$line" || status=1
}

# FUZZ_PARALLEL=1 runs the rows at once (each is one process); the table waits for all.
labels=()
fuzz_row() {  # fuzz_row <label> <reader> <seed>...
  local label=$1 reader=$2
  shift 2
  labels+=("$label")
  if [[ -n ${FUZZ_PARALLEL:-} ]]; then
    "$fuzz" "$reader" "$n" "$@" >"$out/$label.log" 2>&1 &
  else
    "$fuzz" "$reader" "$n" "$@" >"$out/$label.log" 2>&1 || true
  fi
}

fuzz_row obj obj "$s"/obj/*.obj
fuzz_row obj-freeform obj-freeform "$s"/obj-freeform/*.obj
fuzz_row ply-ascii ply "$s"/ply/ascii.ply
fuzz_row ply-binary ply "$s"/ply/binary-le.ply "$s"/ply/binary-be.ply
fuzz_row ply-tristrips ply "$s"/ply/tristrips.ply "$s"/ply/tristrips-ascii.ply
fuzz_row off off "$s"/off/*.off
fuzz_row stl-ascii stl "$s"/stl/ascii.stl
fuzz_row stl-binary stl "$s"/stl/binary.stl
fuzz_row bpt bpt "$s"/bpt/*.bpt
# glTF/GLB: the JS side's counts on stderr, the core's (the arrays it wrote) on stdout
node bench/fuzz_gltf.js "$n" "$s"/gltf/* 2>"$out/gltf-js.log" | "$fuzz" arrays --stdin >"$out/gltf-core.log" 2>&1 || true
wait
for label in "${labels[@]}"; do row "$label" "$out/$label.log"; done
js=$(grep -E '^gltf \(JS\)' "$out/gltf-js.log" || echo 'gltf (JS): no summary (see build/fuzz-readers/gltf-js.log)')
grep -q 'crashes 0, hangs 0' <<<"$js" || status=1
row 'gltf → core arrays' "$out/gltf-core.log"
echo
echo "$js"
exit $status
