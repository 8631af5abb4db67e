#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: install dependencies, build, generate the default
# bumpy-road sequence, run both SLAM modes on it and print the comparison table.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
# The demo needs only the program; tools/test.sh builds the tests and benchmarks.
cmake --build "$BUILD_DIR" -j"$(nproc)" --target abslam
OUT=${ABSLAM_DEMO_OUT:-out/demo}
mkdir -p "$OUT"
SEQ="$OUT/default"
if [[ ! -f "$SEQ/manifest.json" ]]; then
  "$BUILD_DIR/abslam" generate scenarios/default.yaml -o "$SEQ"
fi
echo "sequence: $SEQ"
bash tools/demo-table.sh "$BUILD_DIR/abslam" "$SEQ" "$OUT"
