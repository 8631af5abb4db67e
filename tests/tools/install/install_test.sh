#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then the installed abslam generates from outside the
# source tree: the shipped default scenario (its scenes beside it under share/abslam), and a
# scenario of the user's own in another folder whose scene exists only under the prefix's
# share/abslam/scenes (so the install prefix, not the source tree, supplied it).
#   install_test.sh BUILD_DIR OUT_DIR
set -u
BUILD=$(realpath "$1") OUT=$2
rm -rf "$OUT/install"
mkdir -p "$OUT/install/work"
OUT=$(realpath "$OUT/install")
PREFIX=$OUT/prefix
cmake --install "$BUILD" --prefix "$PREFIX" >"$OUT/install.log" || { cat "$OUT/install.log"; exit 1; }
for f in bin/abslam share/abslam/scenes/town/scene.yaml share/abslam/scenes/campus/scene.yaml \
  share/abslam/scenes/street/scene.yaml \
  share/abslam/scenarios/default.yaml share/doc/abslam/README.md share/doc/abslam/formats.md; do
  [[ -e "$PREFIX/$f" ]] || { echo "not installed: $f"; exit 1; }
done
cd "$OUT/work" || exit 1
"$PREFIX/bin/abslam" generate "$PREFIX/share/abslam/scenarios/default.yaml" -o shipped \
  --duration 0.5 --quiet >gen1.log 2>&1 || { cat gen1.log; exit 1; }
# A scene known only to the install prefix.
cp -r "$PREFIX/share/abslam/scenes/town" "$PREFIX/share/abslam/scenes/prefix-only-town"
mkdir -p mine
sed 's/^scene: .*/scene: prefix-only-town/' "$PREFIX/share/abslam/scenarios/default.yaml" >mine/own.yaml
grep -q '^scene: prefix-only-town' mine/own.yaml || echo 'scene: prefix-only-town' >>mine/own.yaml
"$PREFIX/bin/abslam" generate mine/own.yaml -o own --duration 0.5 --quiet >gen2.log 2>&1 ||
  { cat gen2.log; exit 1; }
for seq in shipped own; do
  n=$(ls "$seq/mav0/cam0/data" | grep -c '\.png$')
  [[ $n -ge 10 ]] || { echo "$seq: $n images, want >= 10"; exit 1; }
  [[ -f "$seq/manifest.json" ]] || { echo "$seq: no manifest.json"; exit 1; }
done
# Same scene content under another name: the same images.
cmp -s "shipped/mav0/cam0/data.csv" "own/mav0/cam0/data.csv" || { echo "frame lists differ"; exit 1; }
first=$(ls shipped/mav0/cam0/data | head -1)
cmp -s "shipped/mav0/cam0/data/$first" "own/mav0/cam0/data/$first" || { echo "first images differ"; exit 1; }
# A scene nowhere: exit 2 naming it.
sed 's/^scene: .*/scene: nowhere/' mine/own.yaml >mine/nowhere.yaml
"$PREFIX/bin/abslam" generate mine/nowhere.yaml -o nowhere --duration 0.5 --quiet >gen3.log 2>&1
rc=$?
[[ $rc -eq 2 ]] && grep -q "nowhere" gen3.log || { echo "missing scene: exit $rc"; cat gen3.log; exit 1; }
[[ ! -e nowhere ]] || { echo "a folder was left for the failed generate"; exit 1; }
echo "install: generate from $PREFIX works outside the source tree"
