#!/usr/bin/env bash
# Runs each libFuzzer target (clang, ASan+UBSan, -DABSLAM_FUZZ=ON; built by tools/ci/asan.sh in
# the same build-asan tree, so here the build is a no-op when that ran) for ABSLAM_FUZZ_SECONDS
# (default 20) from its committed seed corpus fuzz/corpus/<target>/ plus fuzz/regressions/<target>/,
# with the dictionary fuzz/dict/<target>.dict. New inputs go to a scratch corpus, never into the
# repo. A crash, leak, timeout or sanitizer report fails; the reproducer is printed: copy it into
# fuzz/open/<target>/ until the reader is fixed, then into fuzz/regressions/<target>/ so that
# test_fuzz_replay keeps it fixed.
# Usage: tools/ci/fuzz.sh [target ...]   (default: every target)
set -euo pipefail
source "$(dirname "$0")/common.sh"
BUILD_DIR=${BUILD_DIR:-build-asan}
SECONDS_EACH=${ABSLAM_FUZZ_SECONDS:-20}
JOBS=${ABSLAM_CI_JOBS:-$(ci_cores)}
read -r -a TARGETS <<<"$(ci_fuzz_targets)"
[[ $# -gt 0 ]] && TARGETS=("$@")
for tool in clang clang++; do
  command -v $tool >/dev/null || { echo "fuzz: $tool missing (tools/install-deps.sh installs it)" >&2; exit 2; }
done
ci_configure_sanitize "$BUILD_DIR"
cmake --build "$BUILD_DIR" -j"$JOBS" --target $(printf 'fuzz_%s ' "${TARGETS[@]}")

ci_sanitizer_env
# One target: 0 when clean; its report goes to $work/summary.txt.
run_one() {
  local t=$1 work="$BUILD_DIR/fuzz-work/$1" start=$SECONDS
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  local seeds=("fuzz/corpus/$t") dict=()
  [[ -d "fuzz/regressions/$t" ]] && seeds+=("fuzz/regressions/$t")
  [[ -f "fuzz/dict/$t.dict" ]] && dict=(-dict="fuzz/dict/$t.dict")
  if "$BUILD_DIR/fuzz/fuzz_$t" "$work/corpus" "${seeds[@]}" "${dict[@]}" -max_total_time="$SECONDS_EACH" \
      -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
      -artifact_prefix="$work/artifacts/" >"$work/log.txt" 2>&1; then
    local runs
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt")
    echo "fuzz: $t ok: ${runs:-?} runs in $((SECONDS - start)) s, corpus $(ls "$work/corpus" | wc -l) new" >"$work/summary.txt"
    return 0
  fi
  {
    echo "fuzz: $t FAILED after $((SECONDS - start)) s; reproducer(s):"
    ls "$work/artifacts/"* 2>/dev/null | sed 's/^/  /'
    grep -E 'what\(\)|SUMMARY|runtime error|ERROR: (Address|Leak|libFuzzer)|in abslam::' "$work/log.txt" |
      head -12 | cut -c1-220 | sed 's/^/  /'
    echo "  (copy the reproducer into fuzz/open/$t/, and into fuzz/regressions/$t/ once fixed)"
  } >"$work/summary.txt"
  return 1
}

# JOBS targets at a time (one core each): 6 targets x 20 s take 60 s on 2 cores.
status=0
pids=()
names=()
for t in "${TARGETS[@]}"; do
  run_one "$t" &
  pids+=($!)
  names+=("$t")
  if [[ ${#pids[@]} -ge $JOBS ]]; then
    wait "${pids[0]}" || status=1
    cat "$BUILD_DIR/fuzz-work/${names[0]}/summary.txt"
    pids=("${pids[@]:1}")
    names=("${names[@]:1}")
  fi
done
for i in "${!pids[@]}"; do
  wait "${pids[$i]}" || status=1
  cat "$BUILD_DIR/fuzz-work/${names[$i]}/summary.txt"
done
exit $status
