#!/usr/bin/env bash
# Sets everything up (idempotent) and serves the app on its default scene.
#   bash scripts/start.sh [--host 127.0.0.1] [--port 8080] [--store DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
source scripts/node_path.sh
exec node bin/diffpoints.js serve "$@"
