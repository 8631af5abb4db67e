#!/usr/bin/env bash
# The table step of tools/demo.sh (tools/demo-table.sh) on a short default sequence: it must
# print exactly two rows, orb then ab, each with four finite numbers, and no traceback.
#   demo_table_test.sh ABSLAM SOURCE_DIR OUT_DIR
set -u
ABSLAM=$(realpath "$1") SRC=$2 OUT=$3
rm -rf "$OUT/demo"
mkdir -p "$OUT/demo"
"$ABSLAM" generate "$SRC/scenarios/default.yaml" -o "$OUT/demo/default" --duration 2.5 --quiet \
  >/dev/null || { echo "generate failed"; exit 1; }
bash "$SRC/tools/demo-table.sh" "$ABSLAM" "$OUT/demo/default" "$OUT/demo" >"$OUT/demo/table.txt" 2>&1
rc=$?
cat "$OUT/demo/table.txt"
[[ $rc -eq 0 ]] || { echo "demo-table.sh exit $rc"; exit 1; }
num='[0-9]+\.[0-9]+'
rows=$(grep -E "^(orb|ab) +$num +$num +$num +$num$" "$OUT/demo/table.txt" | awk '{ print $1 }' | tr '\n' ' ')
[[ "$rows" == "orb ab " ]] || { echo "table rows: '$rows', want 'orb ab '"; exit 1; }
if grep -qiE "traceback|error|nan" "$OUT/demo/table.txt"; then echo "the table step printed an error"; exit 1; fi
# Both modes track the first 2.5 s of the default road (completion 1.0 in scenarios/baseline.json).
awk '$1 == "orb" || $1 == "ab" { if ($2 < 0.9 || $2 > 1) { print "completion outside [0.9, 1]: " $0; bad = 1 } } END { exit bad }' \
  "$OUT/demo/table.txt" || exit 1
echo "demo table: 2 rows parse"
