#!/usr/bin/env bash
# Regenerates public/scenes/teapot.dp, the scene the app streams when it opens, from the
# teapot shipped in public/models. Unsimplified by default (156,800 DPs, about 2 MB);
# pass --simplify for the simplified set. Other arguments go to `diffpoints build`
# (e.g. --eps 0.01, --grid 40, --fit, --compress). The shipped scene is
# `--simplify --fit --compress` (19,891 DPs, 128 KB).
set -euo pipefail
cd "$(dirname "$0")/.."
args=()
simplify=0
for a in "$@"; do
  if [ "$a" = "--simplify" ]; then simplify=1; else args+=("$a"); fi
done
[ "$simplify" = 1 ] || args+=(--no-simplify)
mkdir -p public/scenes
node bin/diffpoints.js build public/models/teapot.bpt -o public/scenes/teapot.dp "${args[@]}"
