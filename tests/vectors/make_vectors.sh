#!/usr/bin/env bash
# Regenerates the cross-language test vectors: small .dp files and the C++ decoder's view of
# each (inspect --points: the header line, then one JSON object per DP); refused/ holds files
# both decoders must refuse (tests/dp_vectors.test.js says why each).
# refused/compressed_model_0.dp is kept as written by the first compressed coding (model 0).
set -euo pipefail
cd "$(dirname "$0")"
models=../fixtures/models
cli=../../bin/diffpoints.js
node $cli build $models/teapot.bpt --grid 3 --levels 1 -o teapot_grid3_packed.dp >/dev/null
node $cli build $models/teapot.bpt --grid 3 --raw --levels 1 -o teapot_grid3_raw.dp >/dev/null
node $cli build $models/teapot.bpt --grid 4 --fit --levels 1 -o teapot_grid4_fit_packed.dp >/dev/null
node $cli build $models/teapot.bpt --grid 4 --fit --compress --levels 1 -o teapot_grid4_fit_compressed.dp >/dev/null
node $cli build $models/suzanne.obj --levels 1 -o suzanne_packed.dp >/dev/null
node $cli build $models/suzanne.obj --compress --levels 1 -o suzanne_compressed.dp >/dev/null
node $cli build $models/suzanne.obj --no-simplify --raw --levels 1 -o suzanne_raw.dp >/dev/null
node make_order_vectors.js
for f in *.dp; do node $cli inspect "$f" --points > "${f%.dp}.jsonl"; done
