#!/usr/bin/env bash
# `make -j2` bakes the effect layers that depend only on the final layout (the
# last direct pass, ao, indirect) at the same time: in the start/end times that
# scripts/stage records, two of the three bakes overlap. As a check of the
# check, the same three bakes at -j1 never overlap. Run times are never compared.
#   parallel_layers_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1 bin=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
layers=("$out/pass1.exr" "$out/ao.exr" "$out/indirect.exr")
bake() { make --no-print-directory -s -j "$1" -f "$src/scripts/lightmap.mk" SCENE="$src/scenes/hard_shadow.gltf" \
           OUT="$out" BIN="$bin" RESOLUTION=64 SAMPLES=16 EFFECTS=direct,ao,indirect "${layers[@]}" >/dev/null 2>&1; }
# Prints the pairs of the three bake stages whose [start, end] intervals overlap.
overlapping() {
  /usr/bin/python3 - "$out/.stages" <<'PY'
import itertools, json, pathlib, sys
stages = [json.loads((pathlib.Path(sys.argv[1]) / f"bake-{n}.json").read_text()) for n in ("pass1", "ao", "indirect")]
for a, b in itertools.combinations(stages, 2):
    if a["start_unix_s"] < b["end_unix_s"] and b["start_unix_s"] < a["end_unix_s"]:
        print(a["stage"], b["stage"])
PY
}
bake 2
[ -n "$(overlapping)" ] || { echo "FAIL: make -j2 ran the ao, indirect and last direct bakes one after another"; exit 1; }
rm -f "${layers[@]}"
bake 1
[ -z "$(overlapping)" ] || { echo "FAIL: make -j1 overlapped $(overlapping | head -n 1): the stage times are wrong"; exit 1; }
echo "pipeline parallel layers: 1 passed, 0 failed"
