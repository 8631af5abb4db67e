#!/usr/bin/env bash
# Prints the test executables whose abslam_test() block is labelled `unit` (or has no label,
# which abslam_test makes `unit`), from every tests/**/CMakeLists.txt. One name per line.
set -euo pipefail
cd "$(dirname "$0")/../.."
find tests -name CMakeLists.txt -print0 | sort -z | xargs -0 cat | tr '\n' ' ' |
  grep -o 'abslam_test([^)]*)' |
  while read -r block; do
    name=$(sed -n 's/.*NAME[[:space:]]\+\([A-Za-z0-9_]\+\).*/\1/p' <<<"$block")
    [[ -z "$name" ]] && continue
    if [[ "$block" == *LABELS* ]]; then
      labels=$(sed -n 's/.*LABELS[[:space:]]\+\([^)]*\)).*/\1/p' <<<"$block")
      [[ " $labels " == *" unit "* ]] || continue
    fi
    echo "$name"
  done
