#!/usr/bin/env bash
# The comparison table of tools/demo.sh: runs both SLAM modes on a sequence folder, evaluates
# each against the folder's ground truth and prints one row per mode.
#   demo-table.sh ABSLAM SEQ_DIR OUT_DIR
# Row: mode, completion (0..1), ATE % of the path, RPE translation rmse (m), median tracking
# wall time per frame (ms). Runs are --deterministic, so STATS.csv has no timings; the median
# comes from its timing sidecar STATS.timing.csv (docs/formats.md#statscsv).
# Exit 1 when a run or an evaluation fails (its message is printed).
set -euo pipefail
ABSLAM=$1 SEQ=$2 OUT=$3
mkdir -p "$OUT"
# The number after "KEY": in the eval JSON (docs/formats.md#eval-json); for an object, its rmse.
json_number() {
  local v
  v=$(sed -n "s/.*\"$2\": \({\"rmse\": \)\{0,1\}\([-0-9.eE+]*\).*/\2/p" "$1" | head -1)
  echo "${v:-nan}"
}
# Median of the track_ms column (the second) of a timing sidecar, header skipped.
median_track_ms() {
  tail -n +2 "$1" | cut -d, -f2 | grep -v '^$' | sort -g |
    awk '{ v[NR] = $1 } END { if (NR == 0) print "nan"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
printf '\n%-6s %10s %10s %12s %12s\n' mode completion "ATE %" "RPE trans" "track ms"
for mode in orb ab; do
  "$ABSLAM" run "$SEQ" --mode "$mode" --deterministic --quiet \
    -o "$OUT/traj_$mode.txt" --stats "$OUT/stats_$mode.csv" >"$OUT/run_$mode.txt"
  "$ABSLAM" eval "$SEQ/groundtruth.txt" "$OUT/traj_$mode.txt" --sequence "$SEQ" \
    --json "$OUT/eval_$mode.json" --plot "$OUT/eval_$mode.png" >"$OUT/eval_$mode.txt"
  e="$OUT/eval_$mode.json"
  printf '%-6s %10.3f %10.3f %12.4f %12.2f\n' "$mode" "$(json_number "$e" completion)" \
    "$(json_number "$e" ate_pct)" "$(json_number "$e" rpe_trans)" \
    "$(median_track_ms "$OUT/stats_$mode.timing.csv")"
done
echo "plots: $OUT/eval_orb.png $OUT/eval_ab.png"
