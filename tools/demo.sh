#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: install dependencies, build, generate the default
# bumpy-road sequence, run both SLAM modes on it and print the comparison table.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
OUT=${ABSLAM_DEMO_OUT:-out/demo}
mkdir -p "$OUT"
SEQ="$OUT/default"
if [[ ! -f "$SEQ/manifest.json" ]]; then
  "$BUILD_DIR/abslam" generate scenarios/default.yaml -o "$SEQ"
fi
echo "sequence: $SEQ"
if "$BUILD_DIR/abslam" run --help >/dev/null 2>&1 && "$BUILD_DIR/abslam" eval --help >/dev/null 2>&1; then
  printf '\n%-6s %10s %10s %12s %12s\n' mode completion "ATE %" "RPE trans" "track ms"
  for mode in orb ab; do
    "$BUILD_DIR/abslam" run "$SEQ" --mode "$mode" --deterministic --quiet \
      -o "$OUT/traj_$mode.txt" --stats "$OUT/stats_$mode.csv"
    "$BUILD_DIR/abslam" eval "$SEQ/groundtruth.txt" "$OUT/traj_$mode.txt" \
      --json "$OUT/eval_$mode.json" --plot "$OUT/eval_$mode.png" >/dev/null || true
    python3 - "$OUT/eval_$mode.json" "$OUT/stats_$mode.csv" "$mode" <<'PY' || true
import json, sys, csv, statistics
e = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
ms = statistics.median(float(r["track_ms"]) for r in rows) if rows else float("nan")
print(f'{sys.argv[3]:<6} {e["completion"]:10.3f} {e["ate_pct"]:10.3f} {e["rpe_trans"]["rmse"]:12.4f} {ms:12.2f}')
PY
  done
  echo "plots: $OUT/eval_orb.png $OUT/eval_ab.png"
fi
