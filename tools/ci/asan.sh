#!/usr/bin/env bash
# ASan + UBSan (clang) build in build-asan, ONE `cmake --build -jN` of: the unit-labelled test
# executables (tools/ci/unit-targets.sh), the abslam program they drive, and the libFuzzer targets
# (built here so that tools/ci/fuzz.sh only runs them). Then `ctest -L unit` there. Any sanitizer
# report fails: UBSan and ASan halt on the first error, LSan exits non-zero, and the log is also
# searched for reports from children whose exit status a test did not check.
# BUILD_DIR (default build-asan), ABSLAM_CI_JOBS (default: cores) and ABSLAM_ASAN_TARGETS
# (default: the unit tests) adjust it.
set -euo pipefail
source "$(dirname "$0")/common.sh"
BUILD_DIR=${BUILD_DIR:-build-asan}
JOBS=${ABSLAM_CI_JOBS:-$(ci_cores)}
ci_configure_sanitize "$BUILD_DIR"
mapfile -t targets < <(if [[ -n "${ABSLAM_ASAN_TARGETS:-}" ]]; then tr ' ,' '\n\n' <<<"$ABSLAM_ASAN_TARGETS"; else bash tools/ci/unit-targets.sh; fi)
fuzz=()
for t in $(ci_fuzz_targets); do fuzz+=("fuzz_$t"); done
echo "asan: one build of ${#targets[@]} test target(s), abslam and ${#fuzz[@]} fuzz target(s) in $BUILD_DIR (-j$JOBS)"
t0=$SECONDS
cmake --build "$BUILD_DIR" -j"$JOBS" --target "${targets[@]}" abslam "${fuzz[@]}"
echo "asan: build took $((SECONDS - t0)) s"

ci_sanitizer_env
log="$BUILD_DIR/ctest-asan.log"
status=0
t0=$SECONDS
(cd "$BUILD_DIR" && ctest --output-on-failure -L unit -j"$JOBS" --timeout 1200) 2>&1 | tee "$log" || status=1
echo "asan: ctest took $((SECONDS - t0)) s"
if grep -E -q 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error: ' "$log"; then
  echo "asan: sanitizer report(s) in the test output:"
  grep -E -n 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error: ' "$log" | head -20
  status=1
fi
[[ $status -eq 0 ]] && echo "asan: ok" || echo "asan: FAILED"
exit $status
