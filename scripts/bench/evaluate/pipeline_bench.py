#!/usr/bin/env python3
"""Standard against adaptive lightmaps at the same texel budget (issue 8).

For every scene and resolution this runs the standard pipeline
(unwrap -> bake) and the adaptive one (... -> wavelet -> relax -> remap ->
bake, repeated for K passes). Each result is scored by `evaluate` against
reference irradiance, the adaptive layout with `--compare` against the
standard one. Every run goes to one CSV row: times, errors overall and at
transitions, texel densities and ratios. A stage that fails is recorded
with its one-line error and the sweep goes on. From the standard sweep the
script interpolates the "texels for equal error": the texel count a
standard layout would need to match an adaptive layout's error at
transitions (log-log over resolution).

  scripts/bench/evaluate/pipeline_bench.py --bin build/bin --out bench-out \
      --scenes hard_shadow,soft_shadow,small_occluders --resolutions 256,512,1024 --passes 3

Timings come from one run on a noisy machine: compare ratios, not absolutes.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
FIELDS = ["scene", "resolution", "method", "passes", "status", "seconds", "texels",
          "rmse", "relative_rmse", "p99", "rmse_transition", "p99_transition", "rmse_elsewhere",
          "transition_points", "density_transition", "density_elsewhere",
          "density_ratio_transition", "rmse_ratio_transition", "equal_error_texel_ratio"]


class StageError(Exception):
    pass


def run(tools, tool, *args):
    """Runs one stage; returns its wall time in seconds or raises StageError(one line)."""
    start = time.perf_counter()
    done = subprocess.run([tools[tool], *map(str, args), "--quiet"], capture_output=True, text=True)
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines()
        raise StageError(lines[-1] if lines else f"{tool} exited with {done.returncode}")
    return time.perf_counter() - start


def score(tools, scene, mesh, lightmap, json_path, points, compare=None):
    args = [scene, mesh, lightmap, "--points", points, "--json", json_path]
    if compare:
        args += ["--compare", *compare]
    run(tools, "evaluate", *args)
    with open(json_path) as f:
        return json.load(f)


def row_from(doc, base):
    layout = doc["layouts"][0]
    row = dict(base)
    row.update(status="ok", rmse=layout["all"]["rmse"], relative_rmse=layout["all"]["relative_rmse"],
               p99=layout["all"]["p99"], rmse_transition=layout["transition"]["rmse"],
               p99_transition=layout["transition"]["p99"], rmse_elsewhere=layout["elsewhere"]["rmse"],
               transition_points=doc["transition_points"],
               density_transition=layout["texel_density"]["transition"],
               density_elsewhere=layout["texel_density"]["elsewhere"])
    if "comparison" in doc:
        row.update(density_ratio_transition=doc["comparison"]["density_ratio_transition"],
                   rmse_ratio_transition=doc["comparison"]["rmse_ratio_transition"])
    return row


def standard(tools, scene_path, name, res, out, points):
    base = dict(scene=name, resolution=res, method="standard", passes=0, texels=res * res)
    layout, lm = os.path.join(out, "atlas.gltf"), os.path.join(out, "pass0.exr")
    try:
        seconds = run(tools, "unwrap", scene_path, "-o", layout, "--resolution", res)
        seconds += run(tools, "bake", layout, "-o", lm, "--resolution", res)
        row = row_from(score(tools, scene_path, layout, lm, os.path.join(out, "eval0.json"), points), base)
    except StageError as e:
        return dict(base, status="failed: " + str(e)), None
    row["seconds"] = round(seconds, 3)
    return row, seconds


def adaptive(tools, scene_path, name, res, out, points, passes, seconds):
    rows = []
    layout, lm = os.path.join(out, "atlas.gltf"), os.path.join(out, "pass0.exr")
    for k in range(1, passes + 1):
        base = dict(scene=name, resolution=res, method="adaptive", passes=k, texels=res * res)
        gradient, warp = os.path.join(out, f"gradient{k}.exr"), os.path.join(out, f"warp{k}.exr")
        new_layout, new_lm = os.path.join(out, f"adaptive{k}.gltf"), os.path.join(out, f"pass{k}.exr")
        try:
            seconds += run(tools, "wavelet", lm, "-o", gradient)
            seconds += run(tools, "relax", gradient, "-o", warp)
            seconds += run(tools, "remap", layout, warp, "-o", new_layout)
            seconds += run(tools, "bake", new_layout, "-o", new_lm, "--resolution", res)
            doc = score(tools, scene_path, new_layout, new_lm, os.path.join(out, f"eval{k}.json"), points,
                        compare=[os.path.join(out, "atlas.gltf"), os.path.join(out, "pass0.exr")])
        except StageError as e:
            rows.append(dict(base, status="failed: " + str(e)))
            break
        row = row_from(doc, base)
        row["seconds"] = round(seconds, 3)
        rows.append(row)
        layout, lm = new_layout, new_lm
    return rows


def equal_error_ratio(rows):
    """Per adaptive row: texels a standard layout needs for its transition RMSE, over its own texels."""
    for row in rows:
        if row["method"] != "adaptive" or row["status"] != "ok" or not row.get("rmse_transition"):
            continue
        sweep = sorted((r["texels"], r["rmse_transition"]) for r in rows
                       if r["scene"] == row["scene"] and r["method"] == "standard" and r["status"] == "ok"
                       and r.get("rmse_transition"))
        target = math.log(row["rmse_transition"])
        for (t0, e0), (t1, e1) in zip(sweep, sweep[1:]):
            l0, l1 = math.log(e0), math.log(e1)
            if min(l0, l1) <= target <= max(l0, l1) and l0 != l1:
                s = (target - l0) / (l1 - l0)
                texels = math.exp(math.log(t0) + s * (math.log(t1) - math.log(t0)))
                row["equal_error_texel_ratio"] = round(texels / row["texels"], 3)
                break


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"), help="folder of the built tools")
    p.add_argument("--tool", action="append", default=[], metavar="NAME=PATH", help="override one tool's path")
    p.add_argument("--scenes", default="hard_shadow,soft_shadow,small_occluders")
    p.add_argument("--resolutions", default="256,512,1024")
    p.add_argument("--passes", type=int, default=3)
    p.add_argument("--points", type=int, default=10000)
    p.add_argument("--out", default="bench-out")
    a = p.parse_args()
    tools = {t: os.path.join(a.bin, t) for t in ["unwrap", "bake", "wavelet", "relax", "remap", "evaluate"]}
    for override in a.tool:
        name, _, path = override.partition("=")
        tools[name] = path
    rows = []
    for name in a.scenes.split(","):
        scene_path = os.path.join(ROOT, "scenes", name + ".gltf")
        for res in map(int, a.resolutions.split(",")):
            out = os.path.join(a.out, f"{name}-{res}")
            os.makedirs(out, exist_ok=True)
            row, seconds = standard(tools, scene_path, name, res, out, a.points)
            rows.append(row)
            print(f"{name} {res} standard: {row['status']}", file=sys.stderr)
            if seconds is not None and a.passes > 0:
                for r in adaptive(tools, scene_path, name, res, out, a.points, a.passes, seconds):
                    rows.append(r)
                    print(f"{name} {res} adaptive K={r['passes']}: {r['status']}", file=sys.stderr)
    equal_error_ratio(rows)
    csv_path = os.path.join(a.out, "standard_vs_adaptive.csv")
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in FIELDS})
    print(csv_path)


if __name__ == "__main__":
    main()
