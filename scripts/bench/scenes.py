"""Every scene of scenes/ (the closed-form ones too) and the two real
ones through `scripts/lightmap` with its defaults (warp layout at the
default cell S, one pass, direct light) at 256²: the pipeline's own report.json comparison of
the final layout against the standard one (evaluate, 160 000 points, after
compose's gutter fill), and its picture, standard left and adaptive right
(scripts/pictures' compare.png).
"""
import json
import shutil

import benchlib
from benchlib import markdown_table, met, number

TITLE = "Every scene, one pass at 256²"
RESOLUTION = 256


def scene_files(quick):
    files = sorted(benchlib.SCENES.glob("*.gltf")) + sorted((benchlib.SCENES / "real").glob("*.glb"))
    return [f for f in files if f.stem in ("demo", "plane_point")] if quick else files


def row_of(ctx, scene):
    pipeline = benchlib.Pipeline(ctx, scene, ctx.work / scene.stem, RESOLUTION)
    failure = pipeline.make("report.json") or pipeline.make("pictures.stamp")
    if failure:
        return [scene.stem] + ["–"] * 7 + [f"failed: {failure}"], None
    ev = json.loads((pipeline.out / "report.json").read_text())["evaluate"]
    adaptive, standard = ev["layouts"]
    c = ev["comparison"]
    picture = ctx.output(f"{scene.stem}.png")
    shutil.copyfile(pipeline.out / "compare.png", picture)
    return [scene.stem, ev["transition_points"],
            f"{number(standard['texel_density']['transition'], 4)} → "
            f"{number(adaptive['texel_density']['transition'], 4)}",
            number(c["density_ratio_transition"], 3, "×"), number(c["density_ratio_elsewhere"], 3, "×"),
            number(c["rmse_ratio_transition"], 3, "×"), number(c["rmse_ratio_all"], 3, "×"),
            number(c["bytes_rgba16f"][0] / c["bytes_rgba16f"][1], 3, "×"), "ok"], picture


def run(ctx, options):
    rows, pictures = [], []
    for scene in scene_files(ctx.quick):
        row, picture = row_of(ctx, scene)
        benchlib.log(f"{scene.stem}: {row[-1]}")
        rows.append(row)
        if picture:
            pictures.append(f"![{scene.stem}: standard left, adaptive right]({picture.name})")
    table = markdown_table(["scene", "transition points", "texels/m² at transitions, standard → adaptive",
                            "density at transitions ×", "elsewhere ×", "RMSE at transitions ×", "RMSE overall ×",
                            "bytes (RGBA16F) ×", "status"], rows)
    ok = [r for r in rows if r[-1] == "ok"]
    losing = [r[0] for r in ok if r[5] != "–" and float(r[5].rstrip("×")) > 1]
    summary = [["scenes whose transition error the default pipeline raises (one pass, 256², equal texels)",
                f"{len(losing)} of {len(ok)}" + (f": {', '.join(losing)}" if losing else ""), "0",
                met(not losing and len(ok) == len(rows))]]
    return summary, "\n\n".join([__doc__.strip(), "Ratios are adaptive ÷ standard at the same texel budget.", table]
                       + pictures) + "\n"
