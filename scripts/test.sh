#!/bin/sh
# Installs and builds everything (scripts/setup.sh), then runs every test through ctest: the
# GoogleTest suite and the pytest suite (registered as the ctest test "pytest").
# Real test data is read from $IBL_DATA_DIR (default: ../shared/data beside the checkout).
# Usage: scripts/test.sh [build-dir]
set -eu
cd "$(dirname "$0")/.."
BUILD_DIR="${1:-build}"
scripts/setup.sh "$BUILD_DIR"
IBL_DATA_DIR="${IBL_DATA_DIR:-$(cd .. && pwd)/shared/data}"
export IBL_DATA_DIR
# --no-tests=error: a run that finds no test fails instead of passing on nothing.
ctest --test-dir "$BUILD_DIR" --output-on-failure --no-tests=error -j "$(nproc)"
