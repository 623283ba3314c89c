#!/usr/bin/env bash
# Installs everything a fresh Debian 12 machine lacks and builds the core.
# Idempotent: every step checks first, so a second run only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
BUILD=$ROOT/build
mkdir -p "$BUILD"
log() { printf '\033[1m[setup]\033[0m %s\n' "$*"; }

APT_PACKAGES=(cmake ninja-build g++ googletest libgtest-dev libeigen3-dev libnanoflann-dev
  libfast-float-dev nlohmann-json3-dev emscripten dpkg-dev chromium python3-venv)
missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  log "apt-get install ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi

# Node >= 22: package.json asks for 20, the AWS SDK will need 22, and Debian 12's nodejs is
# 18.20. An older node (or none) gets the npm registry's node-linux-<arch> binary in
# build/node; scripts/node_path.sh puts it first on PATH for the scripts. The machine's npm
# (any node that can run it) fetches it, and then runs under it.
NODE_MAJOR=22
source scripts/node_path.sh
node_major() { node -p 'process.versions.node.split(".")[0]' 2>/dev/null || echo 0; }
if (($(node_major) < NODE_MAJOR)); then
  if ! command -v npm >/dev/null; then
    log "apt-get install nodejs npm (to fetch node $NODE_MAJOR)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq nodejs npm
  fi
  case $(uname -m) in x86_64) arch=x64 ;; aarch64) arch=arm64 ;; *) arch=$(uname -m) ;; esac
  log "node $(node --version 2>/dev/null || echo '(none)') is older than $NODE_MAJOR: installing node-linux-$arch@$NODE_MAJOR into build/node"
  rm -rf "$BUILD/node-pkg"
  npm install --prefix "$BUILD/node-pkg" --no-save --no-package-lock --no-audit --no-fund "node-linux-$arch@$NODE_MAJOR"
  mkdir -p "$BUILD/node/bin"
  ln -sfn "$BUILD/node-pkg/node_modules/node-linux-$arch/bin/node" "$BUILD/node/bin/node"
  source scripts/node_path.sh
  (($(node_major) >= NODE_MAJOR)) || { echo "[setup] node $NODE_MAJOR did not install: $(node --version 2>&1)" >&2; exit 1; }
fi
log "node $(node --version) ($(command -v node))"

# OpenMesh sources (BSD-3; never committed): wasm/CMakeLists.txt compiles its Core
# statically into both builds, so its readers register (OM_STATIC_BUILD).
OM_SRC=$BUILD/openmesh-src
if [ ! -f "$OM_SRC/CMakeLists.txt" ]; then
  log "fetching OpenMesh source package"
  # The deb-src twin of the archive this machine already uses for its release's main
  # component (a mirror stays a mirror), unless one is configured.
  . /etc/os-release
  apt_sites() {  # configured sites serving $VERSION_CODENAME/main, for index kind $1
    apt-get indextargets --no-release-info --format '$(SITE) $(RELEASE) $(COMPONENT)' "Created-By: $1" |
      awk -v r="$VERSION_CODENAME" '$2 == r && $3 == "main" { print $1 }'
  }
  if [ -z "$(apt_sites Sources)" ]; then
    site=$(apt_sites Packages | sed -n 1p)
    [ -n "$site" ] || { echo "[setup] no apt source serves $VERSION_CODENAME main: cannot fetch OpenMesh's source" >&2; exit 1; }
    log "adding deb-src $site $VERSION_CODENAME main"
    cat > /etc/apt/sources.list.d/diffpoints-src.sources <<SRC
Types: deb-src
URIs: $site
Suites: $VERSION_CODENAME
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
    apt-get update -qq
  fi
  tmp=$(mktemp -d)
  (cd "$tmp" && apt-get source -qq --download-only openmesh >/dev/null && dpkg-source -x --skip-patches ./openmesh_*.dsc om >/dev/null)
  rm -rf "$OM_SRC" && mv "$tmp/om" "$OM_SRC" && rm -rf "$tmp"
fi

export NODE_PATH=/usr/share/nodejs   # Debian's emscripten optimizer needs Debian's acorn

log "building the native core"
cmake -S wasm -B "$BUILD/native" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD/native"

log "building the WebAssembly core (web and node flavours)"
emcmake cmake -S wasm -B "$BUILD/wasm" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD/wasm"

if [ ! -d node_modules ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  log "npm ci"
  npm ci --no-audit --no-fund
fi
# moto's S3-compatible server, which the S3 store's tests run against (tests/server_moto.js).
if ! "$BUILD/venv/bin/python" -c 'import moto.server' 2>/dev/null; then
  log "pip install moto[server] into build/venv"
  python3 -m venv "$BUILD/venv"
  "$BUILD/venv/bin/pip" install -q 'moto[server]>=5.1,<6'
fi
log "ready"
