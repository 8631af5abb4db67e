#!/usr/bin/env bash
# Reformats every tracked C++ file (.cc, .h) in place with the pinned clang-format (14), the
# single command for a whole-tree reformat commit:
#   bash tools/ci/format-all.sh && git commit -am "clang-format the whole tree"   (lead only)
# Safe: the files are all first-party (no vendored code is tracked), the result is idempotent,
# and the only include reorderings it makes are within blocks of system headers (checked on
# 2026-12-12: flow_matcher.cc, shake_test.cc, process.cc). Equivalent to
#   git ls-files -z '*.cc' '*.h' | xargs -0 clang-format-14 -i
set -euo pipefail
source "$(dirname "$0")/common.sh"
FORMAT=${CLANG_FORMAT:-clang-format-14}
command -v "$FORMAT" >/dev/null || FORMAT=clang-format
git ls-files -z '*.cc' '*.h' '*.cpp' '*.hpp' | xargs -0 -r "$FORMAT" -i
echo "format-all: $(git ls-files '*.cc' '*.h' '*.cpp' '*.hpp' | wc -l) file(s) formatted; $(git diff --name-only | wc -l) changed"
