#!/usr/bin/env bash
# The pipeline on a shipped scene: every named file appears, `make -q` then
# reports it up to date, and changing only relax options re-runs relax and
# what follows it, not unwrap or the first bake; PASSES=2 then adds a second
# pass's files and leaves the first's alone.
#   pipeline_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1 bin=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() { make --no-print-directory -s -f "$src/scripts/lightmap.mk" SCENE="$src/scenes/hard_shadow.gltf" OUT="$out" \
          BIN="$bin" RESOLUTION=96 SAMPLES=16 EFFECTS=direct,ao "$@" >/dev/null; }
run
for file in atlas.gltf pass0.exr gradient.exr warp.exr adaptive.gltf pass1.exr ao.exr final.exr final.gltf \
            final.png report.json compare.png texels.png layout-standard.png layout-adaptive.png; do
  [ -s "$out/$file" ] || { echo "FAIL: $file missing"; exit 1; }
done
grep -q '"image": "final.exr"' "$out/final.gltf" || { echo "FAIL: final.gltf does not reference final.exr"; exit 1; }
run -q || { echo "FAIL: make -q says the finished run is out of date"; exit 1; }
atlas_before=$(stat -c %Y "$out/atlas.gltf") pass0_before=$(stat -c %Y "$out/pass0.exr") warp_before=$(stat -c %Y "$out/warp.exr")
sleep 1
run RELAX_OPTS="--gain 8"
[ "$(stat -c %Y "$out/atlas.gltf")" = "$atlas_before" ] || { echo "FAIL: relax options re-ran unwrap"; exit 1; }
[ "$(stat -c %Y "$out/pass0.exr")" = "$pass0_before" ] || { echo "FAIL: relax options re-ran the first bake"; exit 1; }
[ "$(stat -c %Y "$out/warp.exr")" != "$warp_before" ] || { echo "FAIL: relax options did not re-run relax"; exit 1; }
adaptive_before=$(stat -c %Y "$out/adaptive.gltf")
sleep 1
run RELAX_OPTS="--gain 8" PASSES=2
for file in gradient2.exr warp2.exr adaptive2.gltf pass2.exr; do
  [ -s "$out/$file" ] || { echo "FAIL: PASSES=2 made no $file"; exit 1; }
done
[ "$(stat -c %Y "$out/adaptive.gltf")" = "$adaptive_before" ] || { echo "FAIL: PASSES=2 re-made pass 1's layout"; exit 1; }
echo "pipeline: 1 passed, 0 failed"
