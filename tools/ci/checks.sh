#!/usr/bin/env bash
# Hardening checks, in order: include-direction check, clang-format on changed files,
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

source tools/ci/steps.sh
run_step() {
  [[ " $STEPS " == *" $1 "* ]] || return 0
  echo "=== checks: $1: ${*:2}"
  timed_step "$@" || true
}
t_all=$SECONDS
run_step include bash tools/check-includes.sh
run_step format bash tools/ci/format-check.sh
run_step asan bash tools/ci/asan.sh
run_step tidy env BUILD_DIR=build-asan bash tools/ci/tidy.sh
run_step fuzz bash tools/ci/fuzz.sh
echo "=== checks: summary ($(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg))"
print_steps "$t_all"
exit $steps_failed
