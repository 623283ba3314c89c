#!/usr/bin/env bash
# Samples one build's simplification time over a stretch of the day: this VM's host moves
# the same binary's timings by half and more within minutes, so one run (or one burst of
# runs) says more about the hour than about the code. Runs simplify_bench on one core
# every INTERVAL seconds for MINUTES minutes, prints each sample (wall-clock time,
# simplification ms in thread CPU time), then the minimum, median and maximum and how many
# samples were within TARGET ms. Keep the other core idle while it runs: a build there
# slows the samples.
#   bench/simplify_over_time.sh <simplify_bench> <model> <minutes> [interval s (60)]
#                               [target ms (1500)] [simplify_bench flags...]
# e.g. bench/simplify_over_time.sh build/native/simplify_bench tests/fixtures/models/teapot.bpt \
#        60 60 1500 --ring 1
# The time is that of simplify_bench's last table row: give patches --ring 1 or --ring 2.
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,/^set/{/^#/p}' "$0" >&2
  exit 2
fi
bin=$1 model=$2 minutes=$3 interval=${4:-60} target=${5:-1500}
shift $(( $# < 5 ? $# : 5 ))
[ -x "$bin" ] || { echo "simplify_over_time: $bin is not an executable" >&2; exit 2; }
[ -r "$model" ] || { echo "simplify_over_time: cannot read $model" >&2; exit 2; }
for n in "$minutes" "$interval" "$target"; do
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "simplify_over_time: $n is not a positive integer" >&2; exit 2; }
done
core=$(( $(nproc) - 1 ))
log=$(mktemp)
trap 'rm -f "$log"' EXIT
end=$(( $(date +%s) + 60 * minutes ))
while [ "$(date +%s)" -lt "$end" ]; do
  start=$(date +%s)
  # Column 11 of a table row is the simplification's ms.
  ms=$(taskset -c "$core" "$bin" --repeat 1 "$@" "$model" | tail -1 | awk '{print $11}')
  [[ "$ms" =~ ^[1-9][0-9]*$ ]] || { echo "simplify_over_time: $bin printed no time above 0 ms" >&2; exit 1; }
  echo "$(date -u +%H:%M:%S) $ms" | tee -a "$log"
  left=$(( interval - ($(date +%s) - start) ))
  if [ "$left" -gt 0 ]; then sleep "$left"; fi
done
sort -n -k2 "$log" | awk -v target="$target" '
  { ms[++n] = $2; if ($2 <= target) within++ }
  END {
    median = n % 2 ? ms[(n + 1) / 2] : (ms[n / 2] + ms[n / 2 + 1]) / 2
    printf "%d samples: min %d ms, median %d ms, max %d ms; %d within %d ms (%.0f%%)\n",
           n, ms[1], median, ms[n], within, target, 100 * within / n
  }'
