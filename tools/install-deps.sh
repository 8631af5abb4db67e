#!/usr/bin/env bash
# Installs exactly the Debian 12 packages that building, testing and the demo need.
# Idempotent: when every package is already present it returns in well under a second.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libopencv-dev libeigen3-dev libceres-dev
  libbullet-dev libassimp-dev libosmesa6-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev
  libgtest-dev libbenchmark-dev
  libcairo2-dev libssl-dev
  parallel
  # lld: the linker CMake picks when present (faster links of the test executables).
  lld
  # CI checks (tools/ci/checks.sh, run by tools/test.sh): the sanitizer + libFuzzer build (clang
  # and its runtime libraries), clang-format and clang-tidy (version 14, pinned in .clang-format).
  clang libclang-rt-14-dev clang-format clang-tidy
)
# Optional extras: pass --with-extras for the report screenshot check (headless browser).
EXTRAS=(chromium)
if [[ "${1:-}" == "--with-extras" ]]; then PACKAGES+=("${EXTRAS[@]}"); fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
