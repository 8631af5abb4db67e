# Shared by the tools/ci scripts (sourced): repo root, the diff base and changed-file lists.
# ABSLAM_CI_BASE=<rev> fixes the base; otherwise the merge base with origin/main (or origin/HEAD)
# when it differs from HEAD; otherwise there is no base and callers check every file.
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$ROOT"

ci_base() {
  if [[ -n "${ABSLAM_CI_BASE:-}" ]]; then
    git rev-parse --verify -q "${ABSLAM_CI_BASE}^{commit}" && return 0
    echo "ci: ABSLAM_CI_BASE=${ABSLAM_CI_BASE} is not a commit" >&2
    return 1
  fi
  local ref base head
  head=$(git rev-parse -q HEAD 2>/dev/null) || return 1
  for ref in origin/main origin/HEAD origin/master; do
    base=$(git merge-base HEAD "$ref" 2>/dev/null) || continue
    [[ "$base" != "$head" ]] && { echo "$base"; return 0; }
  done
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
  if base=$(ci_base); then echo "files changed since ${base:0:12}"; else echo "all tracked files (no base)"; fi
}

ci_cores() { nproc 2>/dev/null || echo 2; }
