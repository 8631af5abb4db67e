#!/usr/bin/env bash
# The suite through the real generate -> run -> eval (CTest labels `scenario` and `full`).
#   suite_short.sh ABSLAM SOURCE_DIR OUT_DIR short|full
# short: two shipped scenarios cut to 2.5 s, both modes, compared with the baseline entries
#        recorded for that duration (duration_s in scenarios/baseline.json); asserts the report
#        contract, then --resume re-runs nothing. full: every shipped scenario against
#        scenarios/baseline.json (exit 1 on a regression). Exit 77 (skipped) while generate or
#        run is not built yet.
set -u
ABSLAM=$(realpath "$1"); SRC=$2; OUT=$3; KIND=$4
for sub in generate run eval; do
  if "$ABSLAM" "$sub" --help 2>&1 | grep -q "not built yet"; then echo "skip: abslam $sub not built yet"; exit 77; fi
done
cd "$SRC" || exit 2
if [[ $KIND == full ]]; then
  exec "$ABSLAM" suite scenarios -j "$(nproc)" --report "$OUT/suite-full" --cache "$OUT/suite-cache"
fi
rm -rf "$OUT/suite-short"
"$ABSLAM" suite scenarios/default.yaml scenarios/low-speed-bumpy-sunny-day.yaml --duration 2.5 \
  -j "$(nproc)" --timeout 600 --report "$OUT/suite-short" --cache "$OUT/suite-cache"
rc=$?
# Exit 1 = a regression against the committed short-run entries of scenarios/baseline.json.
[[ $rc -eq 0 ]] || { echo "suite exit $rc"; exit 1; }
python3 - "$OUT/suite-short" <<'PY' || exit 1
import json, os, sys
d = sys.argv[1]
res = json.load(open(os.path.join(d, "results.json")))["results"]
assert len(res) == 4, f"{len(res)} records, want 4"
for r in res:
    assert "error" not in r, f"{r['job_id']}: {r.get('error')}"
    for k in ("scenario", "mode", "completion", "frames", "track_ms_median", "track_ms_p95", "fps", "wall_s", "status"):
        assert k in r, f"{r['job_id']}: no {k}"
    assert r["status"] in ("pass", "failed"), r["status"]
    assert r["frames"] >= 60, f"{r['job_id']}: {r['frames']} frames for 2.5 s at 30 fps"
    print(f"{r['job_id']:40s} {r['status']:8s} completion {r['completion']:.3f} ATE% {r.get('ate_pct', float('nan')):.3f}")
html = open(os.path.join(d, "index.html")).read()
assert "<table" in html and "http://" not in html and "https://" not in html
PY
# Everything is complete: --resume runs no job.
"$ABSLAM" suite scenarios/default.yaml scenarios/low-speed-bumpy-sunny-day.yaml --duration 2.5 --no-baseline \
  --resume --no-baseline --report "$OUT/suite-short" --cache "$OUT/suite-cache" > "$OUT/suite-short/resume.txt" 2>&1
[[ $(grep -c "resume: keeping" "$OUT/suite-short/resume.txt") -eq 4 ]] || { cat "$OUT/suite-short/resume.txt"; exit 1; }
echo "suite short: ok"
