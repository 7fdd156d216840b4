#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fuzzes the .frep reader and writer with libFuzzer under AddressSanitizer and
# UndefinedBehaviorSanitizer for FUZZ_SECONDS (default 60), starting from a corpus made of
# samples/*.frep. Builds with clang++ in its own folder, build-fuzz. Exits non-zero when the
# fuzzer finds a crash, a sanitizer report, a round-trip mismatch or a timeout; the input that
# failed is left in build-fuzz/ (crash-*, timeout-*).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-60}"
build=build-fuzz
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
flags+=" -fno-omit-frame-pointer -g -O1"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DFREP_BUILD_FUZZERS=ON -DFREP_BUILD_TESTS=OFF -DFREP_BUILD_BENCHMARKS=OFF \
  -DFREP_BUILD_CLI=OFF >/dev/null
cmake --build "$build" -j2 --target frep_parser_fuzz
# The seed corpus: the samples, copied so the fuzzer's additions stay out of the tree.
corpus="$build/corpus"
mkdir -p "$corpus"
cp samples/*.frep "$corpus/"
cd "$build"
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ./tests/fuzz/frep_parser_fuzz -max_total_time="$seconds" -timeout=30 -max_len=8192 \
  -print_final_stats=1 corpus
