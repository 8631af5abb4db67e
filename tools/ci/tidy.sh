#!/usr/bin/env bash
# clang-tidy (checks in .clang-tidy: bugprone, performance, modernize) on the .cc files of slam/
# and sim/ changed vs the merge base; with no base, on every .cc there. At most
# ABSLAM_TIDY_MAX_FILES files (default 40) and ABSLAM_TIDY_BUDGET_S seconds (default 420) so the
# step fits in CI; files left out are listed. Needs a compile_commands.json: BUILD_DIR (default
# build-asan, the clang tree tools/ci/asan.sh configures; configured here when missing).
# Exit 1 on any bugprone-*/performance-* finding (WarningsAsErrors).
set -euo pipefail
source "$(dirname "$0")/common.sh"
BUILD_DIR=${BUILD_DIR:-build-asan}
TIDY=${CLANG_TIDY:-clang-tidy-14}
command -v "$TIDY" >/dev/null || TIDY=clang-tidy
MAX_FILES=${ABSLAM_TIDY_MAX_FILES:-40}
BUDGET_S=${ABSLAM_TIDY_BUDGET_S:-420}
JOBS=${ABSLAM_CI_JOBS:-$(ci_cores)}
[[ -f "$BUILD_DIR/compile_commands.json" ]] || ci_configure_sanitize "$BUILD_DIR"
mapfile -t files < <(ci_cxx_files slam sim | grep -E '\.cc$' || true)
echo "tidy: $(ci_scope): ${#files[@]} .cc file(s) in slam/ and sim/"
if [[ ${#files[@]} -gt $MAX_FILES ]]; then
  echo "tidy: checking the first $MAX_FILES (ABSLAM_TIDY_MAX_FILES); left out: ${files[*]:$MAX_FILES}"
  files=("${files[@]:0:$MAX_FILES}")
fi
[[ ${#files[@]} -eq 0 ]] && { echo "tidy: nothing to check"; exit 0; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
start=$SECONDS
# xargs -P runs JOBS clang-tidy processes; each writes its own log. A file not reached within
# the budget is skipped (reported below), never half-checked.
printf '%s\n' "${files[@]}" | xargs -P "$JOBS" -I{} bash -c '
  f="$1"; log="$2/$(echo "$f" | tr / _).log"
  if (( SECONDS - $3 > $4 )); then echo "$f" >> "$2/skipped"; exit 0; fi
  if ! "$5" -p "$6" --quiet "$f" > "$log" 2>&1; then echo "$f" >> "$2/failed"; fi
' _ {} "$out" "$start" "$BUDGET_S" "$TIDY" "$BUILD_DIR" || true
cat "$out"/*.log 2>/dev/null | grep -E 'warning:|error:' | sort -u > "$out/findings" || true
errors=$(grep -c 'error:' "$out/findings" || true)
warnings=$(grep -c 'warning:' "$out/findings" || true)
grep -E 'warning:|error:' "$out/findings" | head -200 || true
[[ -f "$out/skipped" ]] && echo "tidy: budget of ${BUDGET_S}s spent; skipped: $(tr '\n' ' ' < "$out/skipped")"
echo "tidy: ${#files[@]} file(s), $errors error(s), $warnings advisory warning(s), $((SECONDS - start)) s"
if [[ -f "$out/failed" ]]; then
  echo "tidy: FAILED on: $(tr '\n' ' ' < "$out/failed")"
  exit 1
fi
echo "tidy: ok"
