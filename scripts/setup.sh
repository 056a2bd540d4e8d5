#!/usr/bin/env bash
# Installs the Debian packages rockblast builds with (when missing) and builds it into build/.
# With --clang: builds the command line and the golden-hash test with Clang into build-clang/
# (test.sh checks that they compute the same bits as the GCC build).
set -euo pipefail
cd "$(dirname "$0")/.."
clang=0
if [ "${1:-}" = "--clang" ]; then clang=1; elif [ $# -gt 0 ]; then
  echo "usage: scripts/setup.sh [--clang]" >&2
  exit 2
fi
packages=(build-essential cmake ninja-build pkg-config
  libtbb-dev libeigen3-dev libhdf5-dev libspdlog-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-h5py python3-matplotlib)
if [ $clang -eq 1 ]; then packages+=(clang); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
jobs=$(nproc)
if [ $clang -eq 1 ]; then
  CC=clang CXX=clang++ cmake -S . -B build-clang -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build-clang -j"$jobs" --target rockblast test_determinism_golden
else
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j"$jobs"
fi
