#!/usr/bin/env bash
# Installs the build and run dependencies of pamg on Debian 12 (bookworm) with apt-get.
# Run as root, or as a user with sudo.
set -euo pipefail

packages=(
  build-essential cmake ninja-build git
  libeigen3-dev libsuitesparse-dev libhypre-dev libopenmpi-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libfmt-dev
  python3-matplotlib python3-numpy python3-scipy  # scipy: scripts/tank_compare_solvers.py
  # An optimised BLAS for CHOLMOD's supernodal factorisation (the coarsest AMG level and the
  # direct baseline; hypre links it too). The serial build: no threads of its own to compete
  # with OpenMP. Installing it makes it the system's libblas.so.3 over the reference BLAS.
  libopenblas0-serial
  # The fuzz targets (scripts/fuzz.sh, -DPAMG_FUZZ=ON): clang with libFuzzer and the sanitizer
  # runtimes, and LLVM's OpenMP runtime for the library compiled by clang.
  clang-14 libclang-rt-14-dev libomp-14-dev
)

if [[ $(id -u) -eq 0 ]]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "setup.sh: run as root or install sudo" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update
"${as_root[@]}" apt-get install -y --no-install-recommends "${packages[@]}"
