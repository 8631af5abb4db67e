#!/usr/bin/env bash
# clang-format check (the version pinned in .clang-format: 14) on C++ files changed vs the
# merge base, or on every tracked file when there is no base (tools/ci/common.sh). Exit 1 when a
# file would be reformatted; the fix is `clang-format-14 -i FILE` (tools/ci/format-all.sh: all).
set -euo pipefail
source "$(dirname "$0")/common.sh"
FORMAT=${CLANG_FORMAT:-clang-format-14}
command -v "$FORMAT" >/dev/null || FORMAT=clang-format
want=$(sed -n 's/^# clang-format \([0-9]*\).*/\1/p' .clang-format | head -1)
have=$("$FORMAT" --version | sed -n 's/.*version \([0-9]*\).*/\1/p')
if [[ -n "$want" && "$want" != "$have" ]]; then
  echo "format-check: .clang-format pins clang-format $want, found $have ($FORMAT)" >&2
  exit 2
fi
mapfile -t files < <(ci_cxx_files)
echo "format-check: $(ci_scope): ${#files[@]} file(s)"
bad=()
for f in "${files[@]}"; do
  "$FORMAT" --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [[ ${#bad[@]} -gt 0 ]]; then
  printf 'format-check: not clang-formatted: %s\n' "${bad[@]}"
  echo "format-check: ${#bad[@]} of ${#files[@]} file(s) need \`$FORMAT -i\`"
  exit 1
fi
echo "format-check: ok"
