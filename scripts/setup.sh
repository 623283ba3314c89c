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
  libfast-float-dev nlohmann-json3-dev emscripten dpkg-dev chromium nodejs npm python3-venv)
missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# nodejs/npm may come from another source (nodesource); accept any working node >= 18.
if command -v node >/dev/null && command -v npm >/dev/null; then
  missing=("${missing[@]/nodejs}"); missing=("${missing[@]/npm}")
fi
read -ra missing <<<"${missing[*]}"
if ((${#missing[@]})); then
  log "apt-get install ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi

# OpenMesh sources (BSD-3; never committed): wasm/CMakeLists.txt compiles its Core
# statically into both builds, so its readers register (OM_STATIC_BUILD).
OM_SRC=$BUILD/openmesh-src
if [ ! -f "$OM_SRC/CMakeLists.txt" ]; then
  log "fetching OpenMesh source package"
  if ! grep -rqs "^Types: deb deb-src\|^Types:.*deb-src\|^deb-src" /etc/apt/sources.list /etc/apt/sources.list.d/; then
    cat > /etc/apt/sources.list.d/diffpoints-src.sources <<'SRC'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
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
