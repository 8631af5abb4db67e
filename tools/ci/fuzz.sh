#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan+UBSan, -DABSLAM_FUZZ=ON) in build-fuzz and runs each
# for ABSLAM_FUZZ_SECONDS (default 20) from its committed seed corpus fuzz/corpus/<target>/ plus
# fuzz/regressions/<target>/, with the dictionary fuzz/dict/<target>.dict. New inputs go to a
# scratch corpus, never into the repo. A crash, leak, timeout or sanitizer report fails; the
# reproducer is printed: copy it into fuzz/open/<target>/ until the reader is fixed, then into
# fuzz/regressions/<target>/ so that test_fuzz_replay keeps it fixed.
# Usage: tools/ci/fuzz.sh [target ...]   (default: every target)
set -euo pipefail
source "$(dirname "$0")/common.sh"
BUILD_DIR=${BUILD_DIR:-build-fuzz}
SECONDS_EACH=${ABSLAM_FUZZ_SECONDS:-20}
JOBS=${ABSLAM_CI_JOBS:-$(ci_cores)}
TARGETS=(scenario tum_trajectory settings_yaml euroc_sensor_yaml kitti_calib results_json)
[[ $# -gt 0 ]] && TARGETS=("$@")
for tool in clang clang++; do
  command -v $tool >/dev/null || { echo "fuzz: $tool missing (tools/install-deps.sh --with-extras)" >&2; exit 2; }
done
CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1" -DCMAKE_C_FLAGS_RELEASE="-O1 -g1" \
  -DABSLAM_FUZZ=ON -DABSLAM_SANITIZE=ON -DABSLAM_BUILD_TESTS=OFF -DABSLAM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$BUILD_DIR" -j"$JOBS" --target $(printf 'fuzz_%s ' "${TARGETS[@]}")

export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$ROOT/tools/ci/lsan.supp:print_suppressions=0"
status=0
for t in "${TARGETS[@]}"; do
  work="$BUILD_DIR/fuzz-work/$t"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  seeds=("fuzz/corpus/$t")
  [[ -d "fuzz/regressions/$t" ]] && seeds+=("fuzz/regressions/$t")
  dict=()
  [[ -f "fuzz/dict/$t.dict" ]] && dict=(-dict="fuzz/dict/$t.dict")
  start=$SECONDS
  if "$BUILD_DIR/fuzz/fuzz_$t" "$work/corpus" "${seeds[@]}" "${dict[@]}" -max_total_time="$SECONDS_EACH" \
      -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
      -artifact_prefix="$work/artifacts/" >"$work/log.txt" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt")
    echo "fuzz: $t ok: ${runs:-?} runs in $((SECONDS - start)) s, corpus $(ls "$work/corpus" | wc -l) new"
  else
    status=1
    echo "fuzz: $t FAILED after $((SECONDS - start)) s; reproducer(s):"
    ls "$work/artifacts/"* 2>/dev/null | sed 's/^/  /'
    grep -E 'what\(\)|SUMMARY|runtime error|ERROR: (Address|Leak|libFuzzer)|in abslam::' "$work/log.txt" |
      head -12 | cut -c1-220 | sed 's/^/  /' 
    echo "  (copy the reproducer into fuzz/open/$t/, and into fuzz/regressions/$t/ once fixed)"
  fi
done
exit $status
