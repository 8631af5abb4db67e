#!/usr/bin/env bash
# Hardening checks of issue 6, in order: include-direction check, clang-format on changed files,
# ASan+UBSan build + unit tests (build-asan), clang-tidy on slam/ and sim/, fuzzers (20 s each).
# Every step runs; the summary lists each step's wall time and result; exit 1 if any failed.
# Installs clang, clang-format, clang-tidy and libclang-rt-14-dev when missing (the optional
# extras of tools/install-deps.sh, without its browser). ABSLAM_CHECKS="include format asan tidy
# fuzz" selects steps.
set -uo pipefail
cd "$(dirname "$0")/../.."
STEPS=${ABSLAM_CHECKS:-include format asan tidy fuzz}
bash tools/install-deps.sh || { echo "checks: installing the dependencies failed" >&2; exit 2; }
missing=()
for p in clang libclang-rt-14-dev clang-format clang-tidy; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "checks: installing ${missing[*]}" >&2
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  { $SUDO apt-get update -qq && $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null; } ||
    { echo "checks: installing ${missing[*]} failed" >&2; exit 2; }
fi

declare -a names times results
failed=0
run_step() {
  local name=$1
  shift
  [[ " $STEPS " == *" $name "* ]] || return 0
  echo "=== checks: $name: $*"
  local t0=$SECONDS rc=0
  "$@" || rc=$?
  names+=("$name")
  times+=($((SECONDS - t0)))
  if [[ $rc -eq 0 ]]; then results+=("ok"); else results+=("FAILED ($rc)"); failed=1; fi
}
t_all=$SECONDS
run_step include bash tools/check-includes.sh
run_step format bash tools/ci/format-check.sh
run_step asan bash tools/ci/asan.sh
run_step tidy env BUILD_DIR=build-asan bash tools/ci/tidy.sh
run_step fuzz bash tools/ci/fuzz.sh
echo "=== checks: summary ($(nproc) cores)"
for i in "${!names[@]}"; do printf '  %-8s %5d s  %s\n' "${names[$i]}" "${times[$i]}" "${results[$i]}"; done
printf '  %-8s %5d s\n' total $((SECONDS - t_all))
exit $failed
