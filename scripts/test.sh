#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The whole test suite on a fresh Debian 12 machine: install dependencies, build everything,
# fuzz the .frep parser for a bounded time, run every test (CTest).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFREP_BUILD_TESTS=ON \
  -DFREP_BUILD_BENCHMARKS=ON >/dev/null
cmake --build build -j"$(nproc)"
# The .frep parser's fuzz target, for a bounded time (zero crashes and sanitizer reports).
FUZZ_SECONDS="${FUZZ_SECONDS:-60}" scripts/fuzz.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
