# Sourced by the scripts: the node scripts/setup.sh installed into build/node (where the
# machine's own was too old) comes first on PATH.
DP_NODE_BIN="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build/node/bin"
if [ -x "$DP_NODE_BIN/node" ]; then export PATH="$DP_NODE_BIN:$PATH"; fi
