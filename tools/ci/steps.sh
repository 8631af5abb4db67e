# Timed steps for tools/test.sh and tools/ci/checks.sh (sourced): each step's wall time, its CPU
# time and its result, and the summary table printed at the end.
# A step's CPU time (user + system of the finished children of this shell) does not depend on
# what else the machine runs; its wall time does.

declare -a step_names step_walls step_cpus step_results
steps_failed=0

# Sets CPU_NOW to the CPU seconds used so far by the finished children of this shell (`times`
# must run in this shell, not in a $(...) subshell).
cpu_now() {
  local f
  f=$(mktemp)
  times >"$f"
  CPU_NOW=$(tail -1 "$f" | awk '{ s = 0; for (i = 1; i <= 2; i++) { split($i, a, "m"); sub("s", "", a[2]); s += a[1] * 60 + a[2] } printf "%d", s }')
  rm -f "$f"
}

# timed_step NAME COMMAND...: runs COMMAND, records NAME's wall and CPU time and result (a failure
# sets steps_failed=1), and returns COMMAND's exit code.
timed_step() {
  local name=$1 t0=$SECONDS c0 rc=0
  shift
  cpu_now
  c0=$CPU_NOW
  "$@" || rc=$?
  step_names+=("$name")
  step_walls+=($((SECONDS - t0)))
  cpu_now
  step_cpus+=($((CPU_NOW - c0)))
  if [[ $rc -eq 0 ]]; then step_results+=("ok"); else step_results+=("FAILED ($rc)"); steps_failed=1; fi
  return $rc
}

# print_steps T_START: the table of recorded steps, then the total since T_START (a $SECONDS
# value) with the CPU time of every finished child.
print_steps() {
  local i
  printf '  %-8s %7s %9s  %s\n' step wall cpu result
  for i in "${!step_names[@]}"; do
    printf '  %-8s %5d s %7d s  %s\n' "${step_names[$i]}" "${step_walls[$i]}" "${step_cpus[$i]}" "${step_results[$i]}"
  done
  cpu_now
  printf '  %-8s %5d s %7d s\n' total $((SECONDS - $1)) "$CPU_NOW"
}
