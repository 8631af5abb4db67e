#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: install dependencies, build, run the tests.
# Default labels: unit + scenario (short rendered runs). ABSLAM_TEST_LABELS overrides,
# e.g. ABSLAM_TEST_LABELS=full for the long suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${ABSLAM_CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
LABELS=${ABSLAM_TEST_LABELS:-'unit|scenario'}
cd "$BUILD_DIR"
ctest --output-on-failure -L "$LABELS" -j"$(nproc)" --timeout 1200
