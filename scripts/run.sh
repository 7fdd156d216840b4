#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The main job on a fresh Debian 12 machine: install dependencies, build, and mesh the default
# built-in sample to a file (or the sample and file given: scripts/run.sh ball_bearing out.stl).
set -euo pipefail
cd "$(dirname "$0")/.."
sample="${1:-rivet}"
out="${2:-out/${sample}.stl}"
scripts/install_deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFREP_BUILD_TESTS=OFF \
  -DFREP_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build -j"$(nproc)" --target frep_cli
mkdir -p "$(dirname "$out")"
build/cli/frep export "$sample" -o "$out"
