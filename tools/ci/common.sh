# Shared by the tools/ci scripts (sourced): repo root, the diff base and changed-file lists.
#
# "Changed" (the format and tidy steps check changed files only; docs/ci.md):
#   1. ABSLAM_CI_BASE=<rev> when set: the files changed between <rev> and the work tree;
#   2. else the merge base of HEAD with the first of origin/main, main, origin/HEAD,
#      origin/master that is not HEAD itself: every commit of the branch under test;
#   3. else (a fresh clone of main: HEAD is the tip of main) HEAD~1: the last commit;
#   4. else (a single-commit repository) no base: every tracked file.
# Files not committed yet always count as changed (a developer running the checks locally).
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$ROOT"

ci_base() {
  if [[ -n "${ABSLAM_CI_BASE:-}" ]]; then
    git rev-parse --verify -q "${ABSLAM_CI_BASE}^{commit}" && return 0
    echo "ci: ABSLAM_CI_BASE=${ABSLAM_CI_BASE} is not a commit" >&2
    return 1
  fi
  local ref base head
  head=$(git rev-parse -q --verify HEAD 2>/dev/null) || return 1
  for ref in origin/main main origin/HEAD origin/master; do
    git rev-parse -q --verify "$ref^{commit}" >/dev/null 2>&1 || continue
    base=$(git merge-base HEAD "$ref" 2>/dev/null) || continue
    [[ "$base" != "$head" ]] && { echo "$base"; return 0; }
  done
  git rev-parse -q --verify "HEAD~1^{commit}" 2>/dev/null && return 0
  return 1
}

# Tracked C++ files (optionally under the given folders), changed vs the base when there is one
# (added/copied/modified/renamed, still present), else all of them. NUL-free, one per line.
ci_cxx_files() {
  local base
  if base=$(ci_base); then
    git diff --name-only --diff-filter=ACMR "$base" -- "$@" | grep -E '\.(cc|h|cpp|hpp)$' || true
    # Files not committed yet count as changed too (a developer running the checks).
    git ls-files --others --exclude-standard -- "$@" | grep -E '\.(cc|h|cpp|hpp)$' || true
  else
    git ls-files -- "$@" | grep -E '\.(cc|h|cpp|hpp)$' || true
  fi | sort -u | while read -r f; do [[ -f "$f" ]] && echo "$f"; done
}

ci_scope() {
  local base
  if base=$(ci_base); then
    echo "files changed since ${base:0:12} ($(git log --oneline "$base..HEAD" 2>/dev/null | wc -l) commit(s))"
  else
    echo "all tracked files (no base)"
  fi
}

ci_cores() { nproc 2>/dev/null || echo 2; }

# The one sanitizer build of CI (tools/ci/asan.sh and tools/ci/fuzz.sh share it): clang, ASan +
# UBSan, -O1 (faster to build and run than -O3, usable stacks), unit tests and the libFuzzer
# targets (-DABSLAM_FUZZ=ON) in one tree, so the libraries are compiled once for both.
ci_configure_sanitize() {
  local dir=$1
  if [[ -f "$dir/CMakeCache.txt" ]] && ! grep -q '^CMAKE_CXX_COMPILER:FILEPATH=.*clang++' "$dir/CMakeCache.txt"; then
    echo "ci: $dir was configured with another compiler; starting it afresh" >&2
    rm -rf "$dir"
  fi
  CC=clang CXX=clang++ cmake -S "$ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1" -DCMAKE_C_FLAGS_RELEASE="-O1 -g1" \
    -DABSLAM_SANITIZE=ON -DABSLAM_FUZZ=ON -DABSLAM_BUILD_TESTS=ON -DABSLAM_BUILD_BENCHMARKS=OFF >/dev/null
}

ci_fuzz_targets() { echo scenario tum_trajectory settings_yaml euroc_sensor_yaml kitti_calib results_json; }

ci_sanitizer_env() {
  export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=0:strict_string_checks=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
  export LSAN_OPTIONS="suppressions=$ROOT/tools/ci/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
}
