#!/usr/bin/env bash
# Exit codes and messages of `abslam suite`, `suite merge`, `stress` and `shake` on bad input
# (exit 2 naming the item), and a small end-to-end run through the real binary
# with the stand-in subcommands. Usage: cli_exit_codes.sh ABSLAM FAKE_ABSLAM
set -u
ABSLAM=$1; FAKE=$2
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail=0
expect() {  # expect CODE PATTERN -- command...
  local code=$1 pattern=$2; shift 3
  "$@" > "$T/out" 2>&1; local rc=$?
  if [[ $rc -ne $code ]] || ! grep -q -- "$pattern" "$T/out"; then
    echo "FAIL: '$*' gave exit $rc (want $code) and output:"; cat "$T/out"; echo "(wanted /$pattern/)"; fail=1
  else
    echo "ok: exit $code, /$pattern/: $*"
  fi
}
mkdir -p "$T/scen"
printf 'name: good\n# fake: ate=0.4\n' > "$T/scen/good.yaml"
printf 'name: Bad Name\n' > "$T/bad.yaml"
printf '{"abslam_baseline": 1, "runs": [' > "$T/broken.json"
printf 'name: typo\nroad:\n  bumps:\n    - {at_m: 40, height_m: high}\n' > "$T/typo.yaml"
common=(--abslam "$FAKE" --cache "$T/cache" -j 2 --duration 5)
expect 2 "3/2" -- "$ABSLAM" suite "$T/scen" --shard 3/2 "${common[@]}" --report "$T/r"
expect 2 "unknown system 'fast'" -- "$ABSLAM" suite "$T/scen" --modes orb,fast "${common[@]}" --report "$T/r"
# System files: strict keys, the program, variables, placeholders; nothing runs.
printf 'name: s1\nargv: ["/bin/true"]\noutput: {path: t.txt}\ntimeot_s: 3\n' > "$T/unknown-key.yaml"
printf 'name: s2\noutput: {path: t.txt}\n' > "$T/no-argv.yaml"
printf 'name: s3\nargv: ["/bin/true"]\noutput: {format: tum}\n' > "$T/no-path.yaml"
printf 'name: s4\nargv: ["/bin/true"]\noutput: {path: t, format: g2o}\n' > "$T/bad-format.yaml"
printf 'name: s5\nargv: ["/bin/true"]\noutput: {path: t, time_unit: minutes}\n' > "$T/bad-unit.yaml"
printf 'name: s6\nargv: ["%s/nowhere/slam"]\noutput: {path: t}\n' "$T" > "$T/no-binary.yaml"
printf 'name: s7\nargv: ["${ABSLAM_CLI_TEST_UNSET}/slam"]\noutput: {path: t}\n' > "$T/unset.yaml"
printf 'name: s8\nargv: ["/bin/true", "{sequence}"]\noutput: {path: t}\n' > "$T/placeholder.yaml"
: > "$T/not-exec"; chmod 644 "$T/not-exec"
printf 'name: s9\nargv: ["%s/not-exec"]\noutput: {path: t}\n' "$T" > "$T/not-exec.yaml"
printf 'name: v1\nbuiltin: ab\nsettings: {Flow.nosuch: 1}\n' > "$T/variant-key.yaml"
printf 'name: v2\nbuiltin: orb\nsettings: {Flow.budget: -3}\n' > "$T/variant-range.yaml"
unset ABSLAM_CLI_TEST_UNSET
expect 2 "unknown-key.yaml: timeot_s: unknown key" -- "$ABSLAM" suite "$T/scen" --systems "ab,$T/unknown-key.yaml" "${common[@]}" --report "$T/rs"
expect 2 "no-argv.yaml: argv: required key missing" -- "$ABSLAM" suite "$T/scen" --systems "$T/no-argv.yaml" "${common[@]}" --report "$T/rs"
expect 2 "no-path.yaml: output.path: required key missing" -- "$ABSLAM" suite "$T/scen" --systems "$T/no-path.yaml" "${common[@]}" --report "$T/rs"
expect 2 "bad-format.yaml: output.format" -- "$ABSLAM" suite "$T/scen" --systems "$T/bad-format.yaml" "${common[@]}" --report "$T/rs"
expect 2 "bad-unit.yaml: output.time_unit" -- "$ABSLAM" suite "$T/scen" --systems "$T/bad-unit.yaml" "${common[@]}" --report "$T/rs"
expect 2 "no-binary.yaml: argv\[0\]: .*no such program" -- "$ABSLAM" suite "$T/scen" --systems "$T/no-binary.yaml" "${common[@]}" --report "$T/rs"
expect 2 "not-exec.yaml: argv\[0\]: .*not executable" -- "$ABSLAM" suite "$T/scen" --systems "$T/not-exec.yaml" "${common[@]}" --report "$T/rs"
expect 2 "unset.yaml: argv\[0\]: environment variable ABSLAM_CLI_TEST_UNSET is not set" -- "$ABSLAM" stress "$T/scen/good.yaml" --systems "$T/unset.yaml" "${common[@]}" --report "$T/rs"
expect 2 "variant-key.yaml: settings: Flow.nosuch: unknown key" -- "$ABSLAM" suite "$T/scen" --systems "ab,$T/variant-key.yaml" "${common[@]}" --report "$T/rs"
expect 2 "variant-range.yaml: settings: Flow.budget: expected an integer >= 1" -- "$ABSLAM" stress "$T/scen/good.yaml" --systems "$T/variant-range.yaml" "${common[@]}" --report "$T/rs"
expect 2 "unknown placeholder {sequence}" -- "$ABSLAM" suite "$T/scen" --modes "$T/placeholder.yaml" "${common[@]}" --report "$T/rs"
[[ -e "$T/rs" ]] && { echo "FAIL: a bad system file still ran jobs"; fail=1; }
expect 2 "broken.json" -- "$ABSLAM" suite "$T/scen" --baseline "$T/broken.json" "${common[@]}" --report "$T/r"
expect 2 "bad.yaml" -- "$ABSLAM" suite "$T/scen" "$T/bad.yaml" "${common[@]}" --report "$T/r"
[[ -e "$T/r/results.json" ]] && { echo "FAIL: a bad scenario without --keep-going still ran"; fail=1; }
expect 2 "bad.yaml" -- "$ABSLAM" suite "$T/scen" "$T/bad.yaml" --keep-going "${common[@]}" --report "$T/r"
[[ -e "$T/r/results.json" ]] || { echo "FAIL: --keep-going did not run the valid scenarios"; fail=1; }
expect 2 "bumps\[0\].height_m" -- "$ABSLAM" suite "$T/typo.yaml" "${common[@]}" --report "$T/r"
expect 2 "nothing.yaml" -- "$ABSLAM" suite "$T/nothing.yaml" "${common[@]}" --report "$T/r"
expect 2 "results.json" -- "$ABSLAM" suite merge "$T/nowhere" --report "$T/m"
expect 2 "amplitudes" -- "$ABSLAM" stress "$T/scen/good.yaml" --amplitudes 1,x "${common[@]}" --report "$T/s"
expect 2 "success-ate: expected a number > 0" -- "$ABSLAM" stress "$T/scen/good.yaml" --success-ate -1 "${common[@]}" --report "$T/s"
expect 2 "success-completion: expected a number in \[0, 1\]" -- "$ABSLAM" stress "$T/scen/good.yaml" --success-completion 2 "${common[@]}" --report "$T/s"
expect 2 "not a sequence folder" -- "$ABSLAM" shake "$T/scen" -o "$T/shaken" --amp-deg 1
expect 2 "amp-deg" -- "$ABSLAM" shake "$T/scen" -o "$T/shaken"
# A good run: update the baseline, pass against it, shards 1/2 + 2/2 merged.
expect 0 "baseline rewritten" -- "$ABSLAM" suite "$T/scen" --baseline "$T/base.json" --update-baseline "${common[@]}" --report "$T/r0"
expect 0 "report:" -- "$ABSLAM" suite "$T/scen" --baseline "$T/base.json" "${common[@]}" --report "$T/r1"
printf 'name: good\n# fake: ate=0.9\n' > "$T/scen/good.yaml"
expect 1 "regression" -- "$ABSLAM" suite "$T/scen" --baseline "$T/base.json" "${common[@]}" --report "$T/r2"
expect 0 "report:" -- "$ABSLAM" suite "$T/scen" --shard 1/2 "${common[@]}" --report "$T/s1"
expect 0 "report:" -- "$ABSLAM" suite "$T/scen" --shard 2/2 "${common[@]}" --report "$T/s2"
expect 0 "merged 2 result" -- "$ABSLAM" suite merge "$T/s1" "$T/s2" --report "$T/m"
exit $fail
