#!/bin/sh
# The C++ suite under AddressSanitizer + UndefinedBehaviorSanitizer and the libFuzzer targets, in
# one clang build (docs/development.md, "Sanitizers and fuzzing"). CI runs it after scripts/test.sh.
# Usage: scripts/sanitize_and_fuzz.sh [build-dir]   (default: build-fuzz)
#   IBL_FUZZ_SECONDS  seconds each fuzz target runs (default 60)
set -eu
cd "$(dirname "$0")/.."
BUILD_DIR="${1:-build-fuzz}"
scripts/install_missing.sh clang-14 libclang-rt-14-dev libfuzzer-14-dev
# -O1 with line tables: sanitizer reports with file and line, built in about 3 minutes on 2 cores
# (-O2 -g took over 15). No Python module, benchmarks or VTK plugin: an ASan-built extension does
# not load into a plain interpreter.
CC=clang-14 CXX=clang++-14 cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -gline-tables-only" \
  -DIBL_SANITIZE=ON -DIBL_FUZZ=ON -DIBL_BUILD_PYTHON=OFF -DIBL_BUILD_BENCH=OFF -DIBL_BUILD_VTK_PLUGIN=OFF \
  -DIBL_FUZZ_SECONDS="${IBL_FUZZ_SECONDS:-60}"
cmake --build "$BUILD_DIR" --parallel "$(nproc)"
IBL_DATA_DIR="${IBL_DATA_DIR:-$(cd .. && pwd)/shared/data}"
export IBL_DATA_DIR
ctest --test-dir "$BUILD_DIR" --output-on-failure --no-tests=error -j "$(nproc)"
