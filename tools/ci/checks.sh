#!/usr/bin/env bash
# Hardening checks of issue 6, in order: include-direction check, clang-format on changed files,
# ASan+UBSan build (clang; one build of the unit tests, abslam and the fuzz targets in build-asan)
# + unit tests, clang-tidy on changed .cc files of slam/ and sim/, fuzzers (20 s each, 2 at once).
# "Changed" is defined in tools/ci/common.sh (docs/ci.md). Every step runs; the summary lists each
# step's wall time and result; exit 1 if any failed. tools/test.sh (CI) runs this after the normal
# build and tests. ABSLAM_CHECKS="include format asan tidy fuzz" selects steps.
set -uo pipefail
cd "$(dirname "$0")/../.."
STEPS=${ABSLAM_CHECKS:-include format asan tidy fuzz}
# clang, clang-format and clang-tidy are in tools/install-deps.sh's package list.
bash tools/install-deps.sh || { echo "checks: installing the dependencies failed" >&2; exit 2; }

# CPU seconds (user + system) used so far by the finished children of this shell: a step's CPU
# time does not depend on what else the machine runs, its wall time does.
# Sets CPU_NOW (`times` must run in this shell, not in a $(...) subshell).
cpu_now() {
  local f
  f=$(mktemp)
  times >"$f"
  CPU_NOW=$(tail -1 "$f" | awk '{ s = 0; for (i = 1; i <= 2; i++) { split($i, a, "m"); sub("s", "", a[2]); s += a[1] * 60 + a[2] } printf "%d", s }')
  rm -f "$f"
}
declare -a names walls cpus results
failed=0
run_step() {
  local name=$1
  shift
  [[ " $STEPS " == *" $name "* ]] || return 0
  echo "=== checks: $name: $*"
  local t0=$SECONDS c0 rc=0
  cpu_now
  c0=$CPU_NOW
  "$@" || rc=$?
  names+=("$name")
  walls+=($((SECONDS - t0)))
  cpu_now
  cpus+=($((CPU_NOW - c0)))
  if [[ $rc -eq 0 ]]; then results+=("ok"); else results+=("FAILED ($rc)"); failed=1; fi
}
t_all=$SECONDS
run_step include bash tools/check-includes.sh
run_step format bash tools/ci/format-check.sh
run_step asan bash tools/ci/asan.sh
run_step tidy env BUILD_DIR=build-asan bash tools/ci/tidy.sh
run_step fuzz bash tools/ci/fuzz.sh
echo "=== checks: summary ($(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg))"
printf '  %-8s %7s %9s  %s\n' step wall cpu result
for i in "${!names[@]}"; do printf '  %-8s %5d s %7d s  %s\n' "${names[$i]}" "${walls[$i]}" "${cpus[$i]}" "${results[$i]}"; done
cpu_now
printf '  %-8s %5d s %7d s\n' total $((SECONDS - t_all)) "$CPU_NOW"
exit $failed
