#!/usr/bin/env bash
# Stand-in for the abslam binary in the suite's tests: emulates generate, shake, run and eval
# with the files of docs/formats.md. Behaviour is chosen by markers in the scenario text
# ("fake: crash" -> run segfaults, "fake: hang" -> run sleeps, "fake: lose" -> half tracked,
# "fake: ate=X" -> ATE % X). Every call is appended to $FAKE_CALLS when set.
set -u
cmd=$1; shift
[[ -n "${FAKE_CALLS:-}" ]] && echo "$cmd $*" >> "$FAKE_CALLS"
opt() {  # opt NAME ARGS... -> value after NAME
  local name=$1; shift
  while [[ $# -gt 0 ]]; do [[ $1 == "$name" ]] && { echo "$2"; return; }; shift; done
}
write_gt() {  # write_gt DIR N
  mkdir -p "$1"
  { echo "# timestamp tx ty tz qx qy qz qw"
    for ((i = 0; i < $2; i++)); do echo "$i.0 $i 0 0 0 0 0 1"; done; } > "$1/groundtruth.txt"
}
case "$cmd" in
  generate)
    scen=$1; out=$(opt -o "$@"); dur=$(opt --duration "$@"); shake=$(opt --shake "$@")
    grep -q "fake: badgen" "$scen" && { echo "generate: $scen: road.bumps[0].height_m: expected a number" >&2; exit 2; }
    n=${dur:-20}; n=${n%.*}; [[ $n -lt 2 ]] && n=2
    write_gt "$out" "$n"
    # A TUM-layout index and ORB-SLAM3 settings, so that the harness can open the folder for an
    # external system (the images themselves are never read).
    { echo "# timestamp filename"; for ((i = 0; i < n; i++)); do echo "$i.0 rgb/$i.png"; done; } > "$out/rgb.txt"
    printf '%%YAML:1.0\n---\nFile.version: "1.0"\nCamera.type: "PinHole"\nCamera1.fx: 320.0\nCamera1.fy: 320.0\nCamera1.cx: 319.5\nCamera1.cy: 239.5\nCamera.width: 640\nCamera.height: 480\nCamera.fps: 30\n' > "$out/calib.yaml"
    grep -o 'fake: [a-z]*=*[0-9.]*' "$scen" > "$out/fake.txt" || true
    echo "${shake:-1}" > "$out/amplitude.txt"
    echo '{"generator": "fake"}' > "$out/manifest.json"
    echo "generated $n frames into $out"
    ;;
  shake)
    seq=$1; out=$(opt -o "$@"); amp=$(opt --amp-deg "$@")
    mkdir -p "$out"; cp "$seq/groundtruth.txt" "$out/"; echo "$amp" > "$out/amplitude.txt"; : > "$out/fake.txt"
    ;;
  run)
    seq=$1; mode=$(opt --mode "$@"); traj=$(opt -o "$@"); stats=$(opt --stats "$@")
    grep -q "fake: crash" "$seq/fake.txt" && [[ $mode == ab ]] && kill -SEGV $$
    grep -q "fake: hang" "$seq/fake.txt" && { echo $$ > "$traj.pgid"; sleep 300 & sleep 300; }
    n=$(grep -vc '^#' "$seq/groundtruth.txt"); keep=$n
    grep -q "fake: lose" "$seq/fake.txt" && keep=$((n / 2))
    amp=$(cat "$seq/amplitude.txt"); limit=2; [[ $mode == ab ]] && limit=8
    awk -v a="$amp" -v l="$limit" 'BEGIN { exit !(a >= l) }' && keep=$((n / 3))
    grep -v '^#' "$seq/groundtruth.txt" | head -n "$keep" > "$traj"
    # Like the real run: --deterministic leaves track_ms empty and writes the timing sidecar.
    if [[ " $* " == *" --deterministic "* ]]; then
      { echo "timestamp,state,n_features,n_orb_matches,n_flow_matches,n_inliers,flow_budget,map_points,keyframes,track_ms,map_id"
        for ((i = 0; i < n; i++)); do echo "$i,ok,1000,300,0,250,0,500,5,,1"; done; } > "$stats"
      { echo "timestamp,track_ms,track_cpu_ms"
        for ((i = 0; i < n; i++)); do echo "$i,$((10 + i % 10)),1"; done; } > "${stats%.csv}.timing.csv"
    else
      { echo "timestamp,state,n_features,n_orb_matches,n_flow_matches,n_inliers,flow_budget,map_points,keyframes,track_ms"
        for ((i = 0; i < n; i++)); do echo "$i,ok,1000,300,0,250,0,500,5,$((10 + i % 10))"; done; } > "$stats"
    fi
    echo "run $mode: $keep of $n frames tracked"
    ;;
  eval)
    gt=$1; est=$2; json=$(opt --json "$@"); plot=$(opt --plot "$@")
    seq=$(dirname "$gt")
    ngt=$(grep -vc '^#' "$gt"); nest=$(grep -vc '^#' "$est")
    ate=$(grep -o 'ate=[0-9.]*' "$seq/fake.txt" | cut -d= -f2); ate=${ate:-0.5}
    amp=$(cat "$seq/amplitude.txt"); ate=$(awk -v a="$ate" -v s="$amp" 'BEGIN { print a * (1 + s) }')
    comp=$(awk -v a="$nest" -v b="$ngt" 'BEGIN { printf "%.6f", a / b }')
    s='{"rmse": R, "mean": R, "median": R, "std": 0.01, "min": 0.0, "max": R}'
    printf '{"n_gt": %d, "n_est": %d, "n_pairs": %d, "completion": %s, "align": "sim3", "scale": 1.0, "path_length_m": 100.0, "ate": %s, "ate_pct": %s, "rpe_trans": %s, "rpe_rot_deg": %s}\n' \
      "$ngt" "$nest" "$nest" "$comp" "${s//R/$ate}" "$ate" "${s//R/0.02}" "${s//R/0.1}" > "$json"
    # A 1x1 PNG.
    [[ -n "$plot" ]] && echo iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg== | base64 -d > "$plot"
    ;;
  *) echo "fake abslam: unknown subcommand $cmd" >&2; exit 2 ;;
esac
