#!/usr/bin/env bash
# Idempotent set-up for a Debian bookworm machine: installs only the missing Debian
# packages (DESIGN.md §7) and the viewer's pinned npm packages. Safe to run every time.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libglm-dev libtinygltf-dev nlohmann-json3-dev
  libflatbuffers-dev flatbuffers-compiler doctest-dev
  libbenchmark-dev libbullet-dev libtorch-dev libopenblas0-openmp python3-numpy python3-matplotlib
  python3-dev python3-cffi python3-pytest mono-mcs mono-runtime clang libclang-rt-14-dev
  chromium nodejs npm ca-certificates
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# A machine may already carry node/npm from outside Debian; use those rather than fight them.
if command -v node >/dev/null && command -v npm >/dev/null; then
  keep=(); for p in "${missing[@]}"; do [[ $p == nodejs || $p == npm ]] || keep+=("$p"); done
  missing=("${keep[@]}")
fi

if ((${#missing[@]})); then
  echo "[setup] installing Debian packages: ${missing[*]}"
  sudo=""; [[ $(id -u) -eq 0 ]] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "[setup] Debian packages present"
fi

# three.js for the browser viewer, pinned by samples/viewer/package-lock.json.
viewer="$root/samples/viewer"
if [[ -f "$viewer/package-lock.json" && ! -f "$viewer/node_modules/three/build/three.module.js" ]]; then
  echo "[setup] installing viewer npm packages (npm ci)"
  (cd "$viewer" && npm ci --no-audit --no-fund --loglevel=error)
fi
# The viewer is bundled into one classic script so the demo page works from file://.
bundle="$viewer/dist/viewer.js"
if [[ ! -f $bundle || -n $(find "$viewer/src" -newer "$bundle" -print -quit) ]]; then
  echo "[setup] bundling the viewer (npm run build)"
  (cd "$viewer" && npm run build --silent)
fi
