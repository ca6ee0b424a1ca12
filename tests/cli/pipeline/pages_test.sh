#!/usr/bin/env bash
# A level larger than one atlas: room.glb at 16 texels per metre needs four
# 256² pages. The pipeline bakes, relaxes and re-bakes every page (page p's
# files in OUT/page<p>), two pages' bakes overlap in time under -j2, compose
# finishes all pages into one final.gltf whose every lightmapped primitive
# reads its own page's lightmap, and a second make has nothing to do. In the
# warp layout, the adaptive error at transitions over all pages is below the
# standard one's (remap's mesh layout is ~1x on this scene: docs/remap.md).
#   pages_test.sh SOURCE_DIR BIN_DIR [LAYOUT]
set -euo pipefail
src=$1 bin=$2 layout=${3:-warp}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: pages ($layout layout): $*"; exit 1; }
make_args=(--no-print-directory -s -f "$src/scripts/lightmap.mk" SCENE="$src/scenes/real/room.glb" OUT="$out"
           BIN="$bin" RESOLUTION=256 TEXELS_PER_UNIT=16 SAMPLES=8 LAYOUT="$layout" EFFECTS=direct,ao)
make -j 2 "${make_args[@]}" >/dev/null 2>"$out/make.err" || { cat "$out/make.err"; fail "make failed"; }

pages=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["atlas"]["pages"])' "$out/atlas-report.json")
[ "$pages" -ge 3 ] || fail "room.glb at 16 texels per metre on 256² pages made $pages pages"
for ((p = 0; p < pages; ++p)); do
  dir=$out; [ "$p" -eq 0 ] || dir=$out/page$p
  for file in pass0.exr gradient.exr warp.exr pass1.exr ao.exr final.exr final.png; do
    [ -s "$dir/$file" ] || fail "page $p has no $file"
  done
done
[ "$(grep -c "lightmap pages of 256" "$out/make.err")" -eq 1 ] || fail "unwrap did not say once how many pages it made"

/usr/bin/python3 - "$out" "$pages" <<'PY' || fail "the stage records or final.gltf are wrong"
import itertools, json, pathlib, sys
out, pages = pathlib.Path(sys.argv[1]), int(sys.argv[2])
stages = [json.loads((out / ".stages" / f"bake-pass0{'' if p == 0 else f'-page{p}'}.json").read_text()) for p in range(pages)]
if not any(a["start_unix_s"] < b["end_unix_s"] and b["start_unix_s"] < a["end_unix_s"]
           for a, b in itertools.combinations(stages, 2)):
    sys.exit("make -j2 baked the pages one after another")
gltf = json.loads((out / "final.gltf").read_text())
images = {t: gltf["images"][tex["source"]]["uri"] for t, tex in enumerate(gltf["textures"])}
lightmap_of_page = {}
for mesh in gltf["meshes"]:
    for primitive in mesh["primitives"]:
        if "TEXCOORD_1" not in primitive["attributes"]:
            continue
        page = primitive.get("extras", {}).get("lightmap_page", 0)
        moz = gltf["materials"][primitive["material"]]["extensions"]["MOZ_lightmap"]
        lightmap_of_page.setdefault(page, set()).add(images[moz["index"]])
if sorted(lightmap_of_page) != list(range(pages)):
    sys.exit(f"lightmapped primitives on pages {sorted(lightmap_of_page)} of {pages}")
if any(len(uris) != 1 for uris in lightmap_of_page.values()) or \
        len(set.union(*lightmap_of_page.values())) != pages:
    sys.exit(f"pages and lightmap images do not match one to one: {lightmap_of_page}")
PY

ratio=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["evaluate"]["comparison"]["rmse_ratio_transition"])' \
        "$out/report.json")
[ "$layout" = mesh ] || python3 -c "import sys; sys.exit(0 if $ratio < 1 else 1)" || fail "the adaptive layout's error at transitions is ${ratio}x the standard one's"
make -q "${make_args[@]}" || fail "a second make still has work to do"
echo "pipeline pages ($layout layout): $pages pages, ${ratio}x the standard error at transitions"
