#!/usr/bin/env bash
# Compares two simplify_bench binaries on one model: both run at once, one on each core,
# swapping cores every round, so host-speed drift (which moves this VM's timings by half
# over hours) hits both alike. Prints each round's simplification ms (thread CPU) and B/A,
# then the geometric mean of B/A. A against itself gives the noise: within ±0.5% here.
#   bench/simplify_ab.sh <binary A> <binary B> <model> [rounds (4)] [simplify_bench flags...]
# e.g. bench/simplify_ab.sh /tmp/old/simplify_bench build/native/simplify_bench \
#        tests/fixtures/models/teapot.bpt 4 --ring 1
# The time is that of simplify_bench's last table row: give patches --ring 1 or --ring 2.
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,/^set/{/^#/p}' "$0" >&2
  exit 2
fi
a=$1 b=$2 model=$3 rounds=${4:-4}
shift $(( $# < 4 ? $# : 4 ))
for bin in "$a" "$b"; do
  [ -x "$bin" ] || { echo "simplify_ab: $bin is not an executable" >&2; exit 2; }
done
[ -r "$model" ] || { echo "simplify_ab: cannot read $model" >&2; exit 2; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "simplify_ab: rounds must be a positive integer, not $rounds" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Column 11 of a table row is the simplification's ms.
for r in $(seq "$rounds"); do
  ca=$(( r % 2 )) cb=$(( 1 - r % 2 ))
  taskset -c "$ca" "$a" --repeat 1 "$@" "$model" | tail -1 | awk '{print $11}' > "$tmp/a" &
  taskset -c "$cb" "$b" --repeat 1 "$@" "$model" | tail -1 | awk '{print $11}' > "$tmp/b" &
  wait
  for f in a b; do
    # A run that failed printed no time: stop rather than average a blank (or divide by 0).
    [[ "$(cat "$tmp/$f")" =~ ^[1-9][0-9]*$ ]] || { echo "simplify_ab: binary $f printed no time above 0 ms (see above)" >&2; exit 1; }
  done
  echo "$(cat "$tmp/a") $(cat "$tmp/b")"
done | awk '{ printf "A %6d ms  B %6d ms  B/A %.3f\n", $1, $2, $2 / $1; s += log($2 / $1); n++ }
            END { if (n) printf "geometric mean B/A %.3f over %d rounds\n", exp(s / n), n }'
