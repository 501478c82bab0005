#!/usr/bin/env bash
# Installs every Debian 12 package swarmsim needs, then configures and builds it in Release.
# Usage: sudo scripts/install-deps.sh [--no-build]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libembree-dev libsundials-dev coinor-libipopt-dev
  libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev
  libxxhash-dev libhdf5-dev libcli11-dev nlohmann-json3-dev libpng-dev
  libopenmpi-dev openmpi-bin
  ffmpeg
  slurm-wlm munge
  python3 python3-numpy python3-yaml python3-torch python3-matplotlib python3-pandas python3-h5py
  pybind11-dev python3-dev python3-pytest
  clang libclang-rt-dev libomp-dev
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update
"${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${packages[@]}"

if [ "${1:-}" != "--no-build" ]; then
  cmake -B build -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3
  cmake --build build -j"$(nproc)"
fi
