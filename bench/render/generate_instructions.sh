#!/usr/bin/env bash
# Instructions per generated frame: a cost figure for `abslam generate` that does not move with
# the machine's speed. On the shared 2-core VMs the same build's frames/s moved by up to 45 %
# within an hour (110-160 frames/s, 2026-12-12/13), so A/B timings of a renderer change need
# many interleaved runs; the instruction count (valgrind's cachegrind, JIT code included)
# differed by 0.01 % between runs.
#
#   bench/render/generate_instructions.sh ABSLAM SCENARIO.yaml [SHORT_S LONG_S]
#
# Generates SCENARIO for SHORT_S (default 1) and LONG_S (default 3) seconds under cachegrind,
# both at once, and prints (instructions(long) - instructions(short)) / (frames(long) -
# frames(short)): the per-frame cost with the set-up (scene build, shader compilation)
# cancelled out. Takes about a minute for the 640x480 default scenario. Exit 2 on bad input.
set -euo pipefail

usage() {
  echo "usage: $0 ABSLAM SCENARIO.yaml [SHORT_S LONG_S]" >&2
  exit 2
}
[[ $# -eq 2 || $# -eq 4 ]] || usage
abslam=$1
scenario=$2
short=${3:-1}
long=${4:-3}
[[ -x "$abslam" ]] || { echo "$0: $abslam: not an executable" >&2; exit 2; }
[[ -f "$scenario" ]] || { echo "$0: $scenario: no such scenario file" >&2; exit 2; }
command -v valgrind > /dev/null || { echo "$0: valgrind is not installed" >&2; exit 2; }
awk -v a="$short" -v b="$long" 'BEGIN { exit !(a > 0 && b > a) }' ||
  { echo "$0: expected 0 < SHORT_S < LONG_S, got $short and $long" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for d in "$short" "$long"; do
  valgrind --tool=cachegrind --cache-sim=no --smc-check=all-non-file \
    --cachegrind-out-file="$work/cg.$d" "$abslam" generate "$scenario" \
    --output "$work/seq.$d" --duration "$d" > "$work/log.$d" 2>&1 &
done
status=0
wait %1 || status=$?
wait %2 || status=$?
if [[ $status -ne 0 ]]; then
  echo "$0: abslam generate failed under valgrind; its output:" >&2
  cat "$work/log.$short" "$work/log.$long" >&2
  exit 1
fi
# Summed over the generator and its forked render workers (each prints its own total; a
# worker's includes the generator's count at the fork, which cancels out in the difference).
instructions() {
  grep "I *refs" "$work/log.$1" | sed 's/.*refs: *//; s/,//g' | awk '{ s += $1 } END { printf "%.0f\n", s }'
}
frames() { grep -o "^generate: [0-9]* frames" "$work/log.$1" | grep -o "[0-9]*"; }
di=$(($(instructions "$long") - $(instructions "$short")))
df=$(($(frames "$long") - $(frames "$short")))
awk -v i="$di" -v f="$df" 'BEGIN { printf "%.2f M instructions per frame (over %d frames)\n", i / f / 1e6, f }'
