#!/usr/bin/env bash
# ASan + UBSan build of the unit-labelled tests (and what they run, e.g. build-asan/abslam) in
# build-asan, then `ctest -L unit` there. Any sanitizer report fails: UBSan halts on the first
# error, ASan/LSan exit non-zero, and the log is also searched for reports a test swallowed.
# BUILD_DIR (default build-asan) and ABSLAM_ASAN_TARGETS (default: tools/ci/unit-targets.sh) adjust it.
set -euo pipefail
source "$(dirname "$0")/common.sh"
BUILD_DIR=${BUILD_DIR:-build-asan}
JOBS=${ABSLAM_CI_JOBS:-$(ci_cores)}
# -O1: sanitizer builds compile and run faster than -O3 and keep usable stacks; asserts stay on.
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1" \
  -DCMAKE_C_FLAGS_RELEASE="-O1 -g1" -DABSLAM_SANITIZE=ON -DABSLAM_BUILD_BENCHMARKS=OFF \
  -DABSLAM_BUILD_TESTS=ON >/dev/null
mapfile -t targets < <(if [[ -n "${ABSLAM_ASAN_TARGETS:-}" ]]; then tr ' ,' '\n\n' <<<"$ABSLAM_ASAN_TARGETS"; else bash tools/ci/unit-targets.sh; fi)
echo "asan: building ${#targets[@]} test target(s) in $BUILD_DIR: ${targets[*]}"
cmake --build "$BUILD_DIR" -j"$JOBS" --target "${targets[@]}"

export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=0:strict_string_checks=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$ROOT/tools/ci/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
log="$BUILD_DIR/ctest-asan.log"
status=0
(cd "$BUILD_DIR" && ctest --output-on-failure -L unit -j"$JOBS" --timeout 1200) 2>&1 | tee "$log" || status=1
# Reports from children whose exit status a test did not check.
if grep -E -q 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error: ' "$log"; then
  echo "asan: sanitizer report(s) in the test output:"
  grep -E -n 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error: ' "$log" | head -20
  status=1
fi
[[ $status -eq 0 ]] && echo "asan: ok" || echo "asan: FAILED"
exit $status
