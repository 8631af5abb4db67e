#!/usr/bin/env bash
# The robustness sweeps through the real generate -> run -> eval (CTest label `full`).
#   sweeps.sh ABSLAM SOURCE_DIR OUT_DIR kitti CLIP_DIR
#   sweeps.sh ABSLAM SOURCE_DIR OUT_DIR rendered
# A run succeeds at completion >= 0.95 and ATE <= 1 % of the path.
# kitti:    the real clip shaken at 4, 5 and 6 degrees with vibration seeds 0-4 (`abslam stress`,
#           AB only); AB must succeed in 5 of 5 runs at 4 and at 5 degrees and in at least 4 of
#           5 at 6.
#           Skipped (77) when the clip is absent.
# rendered: the four shipped bumpy drives and default at shake.scale 2, generator seeds 0-2,
#           both modes; AB must succeed on every run, and its median ATE must be at most ORB's on
#           every drive where ORB succeeds on every seed.
# Exit 77 (skipped) while generate or run is not built yet. The jobs run on every core.
set -u
ABSLAM=$(realpath "$1"); SRC=$2; OUT=$3; KIND=$4
for sub in generate run eval stress; do
  if "$ABSLAM" "$sub" --help 2>&1 | grep -q "not built yet"; then echo "skip: abslam $sub not built yet"; exit 77; fi
done
cd "$SRC" || exit 2
mkdir -p "$OUT"
success=(--success-completion 0.95 --success-ate 1)  # the reports count runs by the same bar
check() {  # check KIND REPORT...: the assertions over the reports' results.json
  python3 - "$@" <<'PY'
import json, statistics, sys
kind, reports = sys.argv[1], sys.argv[2:]
records = []
for d in reports:
    records += json.load(open(f"{d}/results.json"))["results"]
def ok(r):
    c, a = r.get("completion"), r.get("ate_pct")
    return "error" not in r and c is not None and a is not None and c >= 0.95 and a <= 1.0
for r in sorted(records, key=lambda r: (r["scenario"], r.get("amplitude", 0), r["mode"], r.get("seed", 0))):
    print(f"{r['scenario']:32s} amp {r.get('amplitude')} seed {r.get('seed')} {r['mode']:4s} "
          f"completion {r.get('completion') or 0:.3f} ATE% {r.get('ate_pct') or float('nan'):.3f} "
          f"{'ok' if ok(r) else 'FAIL'}")
failures = []
if kind == "kitti":
    need = {4.0: 5, 5.0: 5, 6.0: 4}
    for amp, n in need.items():
        runs = [r for r in records if r["mode"] == "ab" and r.get("amplitude") == amp]
        good = sum(ok(r) for r in runs)
        print(f"ab at {amp:g} deg: {good} of {len(runs)} succeed (need {n})")
        if len(runs) != 5 or good < n:
            failures.append(f"ab at {amp:g} deg: {good} of {len(runs)}")
else:
    for scenario in sorted({r["scenario"] for r in records}):
        ab = [r for r in records if r["scenario"] == scenario and r["mode"] == "ab"]
        orb = [r for r in records if r["scenario"] == scenario and r["mode"] == "orb"]
        good = sum(ok(r) for r in ab)
        print(f"{scenario}: ab {good} of {len(ab)} succeed, orb {sum(ok(r) for r in orb)} of {len(orb)}")
        if len(ab) != 3 or good < 3:
            failures.append(f"{scenario}: ab {good} of {len(ab)}")
        if len(orb) == 3 and all(ok(r) for r in orb) and len(ab) == 3:
            med_ab = statistics.median(r["ate_pct"] for r in ab)
            med_orb = statistics.median(r["ate_pct"] for r in orb)
            print(f"{scenario}: median ATE% ab {med_ab:.3f} orb {med_orb:.3f}")
            if med_ab > med_orb:
                failures.append(f"{scenario}: median ATE% ab {med_ab:.3f} > orb {med_orb:.3f}")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
PY
}
if [[ $KIND == kitti ]]; then
  CLIP=$5
  if [[ ! -f $CLIP/times.txt ]]; then
    echo "real data: no KITTI clip at $CLIP; configure with -DABSLAM_REAL_DATA=DIR"; exit 77
  fi
  "$ABSLAM" stress "$CLIP" --amplitudes 4,5,6 --seeds 5 --systems ab --quiet -j "$(nproc)" \
    "${success[@]}" --report "$OUT/kitti" --cache "$OUT/cache" || { echo "stress exit $?"; exit 1; }
  check kitti "$OUT/kitti"
  exit $?
fi
reports=()
for s in high-speed-bumps-snowy-day high-speed-bumps-snowy-night low-speed-bumpy-sunny-day \
         low-speed-bumpy-sunny-night default; do
  amp=1; [[ $s == default ]] && amp=2
  "$ABSLAM" stress "scenarios/$s.yaml" --amplitudes "$amp" --seeds 3 --quiet -j "$(nproc)" \
    "${success[@]}" --report "$OUT/rendered-$s" --cache "$OUT/cache" || { echo "stress $s exit $?"; exit 1; }
  reports+=("$OUT/rendered-$s")
done
check rendered "${reports[@]}"
