#!/usr/bin/env bash
# One command for a fresh Debian 12 machine (and CI, through .ci/run): install dependencies,
# build, run the tests, then the hardening checks of tools/ci/checks.sh (include layering,
# clang-format and clang-tidy on changed files, the ASan+UBSan build running the unit tests,
# 20 s of fuzzing per target). Any failure fails the command (exit 1; 2 when setup fails).
# Default test labels: unit + scenario (short rendered runs). ABSLAM_TEST_LABELS overrides,
# e.g. ABSLAM_TEST_LABELS=full for the long suite. ABSLAM_CHECKS selects the checks
# ("include format asan tidy fuzz" by default; "none" skips them). Per-step wall times and the
# load average are printed at the end. docs/ci.md explains each step.
set -uo pipefail
cd "$(dirname "$0")/.."
t_all=$SECONDS
load_start=$(cut -d' ' -f1-3 /proc/loadavg)
bash tools/install-deps.sh || { echo "test: installing the dependencies failed" >&2; exit 2; }
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${ABSLAM_CI_JOBS:-$(nproc)}
source tools/ci/steps.sh
step() {
  echo "=== test: $1"
  timed_step "$@"
}
configure_and_build() {
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${ABSLAM_CMAKE_ARGS:-} >/dev/null &&
    cmake --build "$BUILD_DIR" -j"$JOBS"
}
run_tests() {
  (cd "$BUILD_DIR" && ctest --output-on-failure -L "${ABSLAM_TEST_LABELS:-unit|scenario}" -j"$JOBS" --timeout 1200)
}
if step build configure_and_build; then
  step ctest run_tests
fi
if [[ "${ABSLAM_CHECKS:-}" != "none" ]]; then
  step checks bash tools/ci/checks.sh
fi
echo "=== test: summary ($(nproc) cores; load average at start $load_start, at end $(cut -d' ' -f1-3 /proc/loadavg))"
print_steps "$t_all"
exit $steps_failed
