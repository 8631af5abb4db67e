#!/usr/bin/env bash
# The shipped system files with the real programs, where they are on this machine:
# systems/orbslam3-mono.yaml (ORBSLAM3_DIR, ORBSLAM3_VOCAB) and systems/dso.yaml (DSO_DIR), over a
# short generated scenario and the KITTI clip. Neither program is built by CI: without them the
# test is skipped (exit 77) and says why.
#   real_systems.sh ABSLAM SOURCE_DIR OUT_DIR
set -u
ABSLAM=$(realpath "$1"); SRC=$2; OUT=$3
systems=()
reasons=()
if [[ -n "${ORBSLAM3_DIR:-}" && -n "${ORBSLAM3_VOCAB:-}" && -x "${ORBSLAM3_DIR}/Examples/Monocular/mono_euroc" ]]; then
  systems+=(orbslam3-mono)
else
  reasons+=("ORB-SLAM3: set ORBSLAM3_DIR (with Examples/Monocular/mono_euroc built) and ORBSLAM3_VOCAB")
fi
if [[ -n "${DSO_DIR:-}" && -x "${DSO_DIR}/build/bin/dso_dataset" ]]; then
  systems+=(dso)
else
  reasons+=("DSO: set DSO_DIR (with build/bin/dso_dataset built)")
fi
for r in "${reasons[@]}"; do echo "skipped: $r (see systems/*.yaml)"; done
[[ ${#systems[@]} -eq 0 ]] && exit 77
cd "$SRC" || exit 2
list=$(IFS=,; echo "${systems[*]}")
"$ABSLAM" suite scenarios/default.yaml --duration 10 --systems "$list" --no-baseline -j 1 \
  --report "$OUT/real-systems" --cache "$OUT/suite-cache" || exit 1
python3 - "$OUT/real-systems/results.json" <<'PY' || exit 1
import json, sys
res = json.load(open(sys.argv[1]))
for a in res["aggregates"]:
    print(f"{a['system']:16s} success {a['successes']}/{a['runs']} outcomes {a['outcomes']}")
    assert a["outcomes"].get("ok", 0) + a["outcomes"].get("ok_nonzero_exit", 0) > 0, a
PY
KITTI="${ABSLAM_REAL_DATA:-$SRC/../shared/data/real}/kitti-07-first160"
if [[ -d "$KITTI" ]]; then
  "$ABSLAM" stress "$KITTI" --amplitudes 0 --systems "$list" -j 1 \
    --report "$OUT/real-systems-kitti" --cache "$OUT/suite-cache" || exit 1
fi
echo "real systems: ok (${list})"
