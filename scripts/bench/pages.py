"""room.glb at one texel density as one 1024² atlas and as 512² pages (the
pages a scene too large for one atlas gets, docs/unwrap.md "Pages"):
the pipeline's defaults (warp layout, one pass, direct light) under
`make -j2`, so that the pages' stages run side by side. Per run: pages and
their coverage, the time of every stage summed and the wall time of the
whole make, and the pipeline's own comparison of the warp layout against
the standard one (evaluate on 160 000 points over all pages).
"""
import json
import subprocess
import time

import benchlib
from benchlib import markdown_table, met, number

TITLE = "Lightmap pages: one atlas against pages at the same density"
SCENE = benchlib.SCENES / "real" / "room.glb"
DENSITY = 32  # texels per metre: one 1024² atlas holds room.glb up to ~34


def add_arguments(p):
    p.add_argument("--density", type=float, default=DENSITY, help="texels per metre of both runs")


def run_pipeline(ctx, resolution, density):
    pipeline = benchlib.Pipeline(ctx, SCENE, ctx.work / f"room-{resolution}", resolution,
                                 variables=[f"TEXELS_PER_UNIT={density:g}"])
    pipeline.out.mkdir(parents=True, exist_ok=True)
    started = time.time()
    subprocess.run(pipeline.make_command("-j", "2") + [str(pipeline.out / "report.json")], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.time() - started
    report = json.loads((pipeline.out / "report.json").read_text())
    atlas = report["reports"]["atlas"]
    stages = report["stages"]
    return {"resolution": resolution, "pages": atlas["atlas"]["pages"],
            "coverage": atlas.get("page_coverage", [atlas["coverage"]]), "wall": wall,
            "stage_seconds": sum(s["seconds"] for s in stages),
            "bake_seconds": sum(s["seconds"] for s in stages if s["stage"].startswith("bake")),
            "comparison": report["evaluate"]["comparison"]}


def row(r):
    c = r["comparison"]
    return [f"{r['resolution']}² × {r['pages']}", " ".join(f"{x:.2f}" for x in r["coverage"]),
            number(r["stage_seconds"], 3, " s"), number(r["bake_seconds"], 3, " s"), number(r["wall"], 3, " s"),
            number(c["rmse_ratio_transition"], 3, "×"), number(c["density_ratio_transition"], 3, "×")]


def run(ctx, options):
    one = run_pipeline(ctx, 1024, options.density)
    pages = run_pipeline(ctx, 512, options.density)
    table = markdown_table(["atlas", "coverage per page", "stages summed", "bakes summed", "make -j2 wall",
                            "RMSE at transitions, warp ÷ standard", "texel density at transitions ×"],
                           [row(one), row(pages)])
    gain = pages["comparison"]["rmse_ratio_transition"]
    summary = [["pages: room.glb at 32 texels/m on 512² pages, warp layout's error at transitions ÷ standard",
                f"{number(gain, 3, '×')} over {pages['pages']} pages ({number(one['comparison']['rmse_ratio_transition'], 3, '×')} on one 1024² atlas)",
                "< 1×", met(gain < 1)],
               ["pages: make -j2 wall time, 512² pages ÷ one 1024² atlas",
                number(pages["wall"] / one["wall"], 3, "×"), "no target", ""]]
    return summary, "\n\n".join([__doc__.strip(), f"Both at {options.density:g} texels per metre.", table]) + "\n"
