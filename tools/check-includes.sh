#!/usr/bin/env bash
# Enforces the layering of docs/architecture.md on #include lines: a module includes only itself and the
# modules listed as allowed for it. slam/ never includes sim/ or tools/. Exit 1 on a violation.
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"

declare -A ALLOWED=(
  [slam/util]=""
  [slam/geometry]="slam/util"
  [slam/feature]="slam/geometry slam/util"
  [slam/solve]="slam/geometry slam/util"
  [slam/map]="slam/feature slam/geometry slam/util"
  [slam/match]="slam/map slam/feature slam/geometry slam/util"
  [slam/optimize]="slam/map slam/geometry slam/util"
  [slam/tracking]="slam/match slam/optimize slam/solve slam/map slam/feature slam/geometry slam/util"
  [slam/mapping]="slam/match slam/optimize slam/solve slam/map slam/feature slam/geometry slam/util"
  [slam/io]="slam/map slam/feature slam/geometry slam/util"
  [slam/eval]="slam/io slam/geometry slam/util"
  [slam/place]="slam/map slam/feature slam/geometry slam/util"
  [slam/loop]="slam/place slam/mapping slam/match slam/optimize slam/solve slam/map slam/feature slam/geometry slam/util"
  [slam/system]="slam/loop slam/place slam/tracking slam/mapping slam/match slam/optimize slam/solve slam/map slam/feature slam/io slam/geometry slam/util"
  [sim/scenario]="slam/geometry slam/util"
  [sim/geometry]=""
  [sim/road]="sim/geometry sim/scenario slam/geometry slam/util"
  [sim/physics]="sim/road sim/scenario slam/geometry slam/util"
  [sim/render]="sim/geometry slam/geometry slam/util"
  [sim/sensors]="sim/physics sim/road sim/scenario slam/geometry slam/util"
  [sim/writer]="sim/sensors sim/scenario slam/io slam/geometry slam/util"
  [sim/generate]="sim/writer sim/render sim/sensors sim/physics sim/road sim/geometry sim/scenario slam/geometry slam/util"
  [sim/shake]="slam/io slam/feature slam/geometry slam/util"
)

status=0
while IFS= read -r -d '' file; do
  module=$(dirname "$file")
  [[ -v "ALLOWED[$module]" ]] || { echo "check-includes: $file: module '$module' has no layering rule"; status=1; continue; }
  allowed=" $module ${ALLOWED[$module]} "
  while IFS= read -r inc; do
    target=$(dirname "$inc")
    case "$target" in slam/*|sim/*|tools/*) ;; *) continue ;; esac
    if [[ "$allowed" != *" $target "* ]]; then
      echo "check-includes: $file includes \"$inc\": $module may not depend on $target"
      status=1
    fi
  done < <(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$file")
done < <(find slam sim \( -name "*.h" -o -name "*.cc" \) -print0 | sort -z)
exit $status
