#!/usr/bin/env bash
# Installs the Debian packages psdr-restir needs (only those missing), then configures and builds
# a Release tree in build/. Safe to run again: it does only what is left to do.
#   PSDR_BUILD_DIR=dir   build directory (default: build)
#   PSDR_NATIVE=1        compile with -march=native instead of the x86-64-v3 baseline
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${PSDR_BUILD_DIR:-$here/build}

packages=(build-essential cmake pkg-config
  libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libglm-dev libtinygltf-dev
  libstb-dev libopenmesh-dev libtbb-dev libcli11-dev nlohmann-json3-dev
  libpugixml-dev libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev   # libFuzzer and the sanitizer runtimes for fuzz/run.sh
  clang-format-14            # the style of .clang-format, checked by tests/format.sh
  chromium python3           # headless Chromium and the checks of the optimize report's test (tests/apps/report_in_chromium.sh)
  pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-torch)  # the psdr_restir module (docs/python.md)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

native=OFF; [ "${PSDR_NATIVE:-0}" = "1" ] && native=ON
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DPSDR_NATIVE=$native >/dev/null
cmake --build "$build" -j "$(nproc)"
