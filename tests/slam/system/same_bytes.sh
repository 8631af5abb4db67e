#!/usr/bin/env bash
# Same-bytes check for refactors of the SLAM library: runs a candidate abslam and a reference
# abslam (or reference outputs already on disk) over sequence folders in both modes under
# --deterministic and compares TRAJ.txt and STATS.csv byte for byte.
#
#   same_bytes.sh [-j N] [-r REF_ABSLAM | -b BASELINE_DIR] -w WORK_DIR NEW_ABSLAM SEQ_DIR...
#
# -r REF_ABSLAM    reference binary; its outputs are cached in WORK_DIR/ref/<name>-<mode>/
#                  (delete that folder to recompute them).
# -b BASELINE_DIR  reference outputs already on disk: BASELINE_DIR/<name>-<mode>/{TRAJ.txt,
#                  STATS.csv} or BASELINE_DIR/<name>/<mode>/{TRAJ.txt,STATS.csv}.
# -j N             runs at a time (default 2).
# <name> is the sequence folder's base name. Exit 0 when every pair is identical, 1 otherwise,
# 2 on bad arguments. One line per run: SAME / DIFF / FAIL, then the sha256 of TRAJ.txt.
set -u

jobs=2
ref_bin=""
baseline=""
work=""
while getopts "j:r:b:w:" opt; do
  case "$opt" in
    j) jobs="$OPTARG" ;;
    r) ref_bin="$OPTARG" ;;
    b) baseline="$OPTARG" ;;
    w) work="$OPTARG" ;;
    *) echo "usage: $0 [-j N] [-r REF_ABSLAM | -b BASELINE_DIR] -w WORK_DIR NEW_ABSLAM SEQ_DIR..." >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [[ $# -lt 2 || -z "$work" || (-z "$ref_bin" && -z "$baseline") ]]; then
  echo "usage: $0 [-j N] [-r REF_ABSLAM | -b BASELINE_DIR] -w WORK_DIR NEW_ABSLAM SEQ_DIR..." >&2
  exit 2
fi
new_bin="$1"
shift
[[ -x "$new_bin" ]] || { echo "$new_bin: not an executable" >&2; exit 2; }
[[ -z "$ref_bin" || -x "$ref_bin" ]] || { echo "$ref_bin: not an executable" >&2; exit 2; }
mkdir -p "$work/new" "$work/ref" || exit 2

# run_one BIN OUT_DIR SEQ MODE: TRAJ.txt and STATS.csv of one deterministic run in OUT_DIR.
run_one() {
  local bin="$1" out="$2" seq="$3" mode="$4"
  mkdir -p "$out"
  nice -n 10 "$bin" run "$seq" --mode "$mode" --deterministic --quiet -o "$out/TRAJ.txt" \
    --stats "$out/STATS.csv" >"$out/log.txt" 2>&1
}

# reference_dir NAME MODE: where the reference outputs of one run are (computed when needed).
reference_dir() {
  local name="$1" mode="$2"
  if [[ -n "$baseline" ]]; then
    if [[ -f "$baseline/$name-$mode/TRAJ.txt" ]]; then echo "$baseline/$name-$mode"; else echo "$baseline/$name/$mode"; fi
  else
    echo "$work/ref/$name-$mode"
  fi
}

check_one() {
  local seq="$1" mode="$2" name
  name="$(basename "$seq")"
  local ref new="$work/new/$name-$mode"
  ref="$(reference_dir "$name" "$mode")"
  if [[ -n "$ref_bin" && ! -f "$ref/TRAJ.txt" ]]; then
    run_one "$ref_bin" "$ref.tmp" "$seq" "$mode" && rm -rf "$ref" && mv "$ref.tmp" "$ref"
  fi
  rm -rf "$new"
  if ! run_one "$new_bin" "$new" "$seq" "$mode" || [[ ! -f "$ref/TRAJ.txt" ]]; then
    echo "FAIL $name $mode (see $new/log.txt, reference $ref)"
    return 1
  fi
  local sha
  sha="$(sha256sum "$new/TRAJ.txt" | cut -d' ' -f1)"
  if cmp -s "$ref/TRAJ.txt" "$new/TRAJ.txt" && cmp -s "$ref/STATS.csv" "$new/STATS.csv"; then
    echo "SAME $name $mode $sha"
  else
    echo "DIFF $name $mode $sha (reference $ref, new $new)"
    return 1
  fi
}

status=0
pids=()
results="$work/results.txt"
: >"$results"
for seq in "$@"; do
  for mode in orb ab; do
    (check_one "$seq" "$mode" >>"$results") &
    pids+=($!)
    while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n; done
  done
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
sort "$results"
grep -qv '^SAME' "$results" && status=1
exit $status
