#!/usr/bin/python3
"""Several relax binaries on the same gradients, through this tree's remap, bake and evaluate (issues #5/#8).

  scripts/bench/evaluate/gutter_compare.py --relax 60e1e49=TREE_60e1e49/build/bin/relax \\
      --relax e891222=TREE_e891222/build/bin/relax --relax this=build/bin/relax \\
      --scenes demo,hard_shadow --results docs/benchmarks/session6_quality

(TREE_x: a worktree detached at commit x, e.g. `git worktree add --detach TREE x`, with relax built.)
For every LABEL=RELAX: a folder of this tree's tools (--bin) with `relax` replaced by RELAX, then
pipeline_bench.py at RESOLUTION, K = 1, against the standard sweep of --sweep (unwrap, bake and
wavelet are this tree's, so every relax gets the same gradient), then remap_gutter_report on the
relaxed warp: how the gutters between charts came out (Chebyshev distance across each gutter crossing,
how far the chart borders lean) and what remap made of it (pairs of charts closer than the padding in
its first round, vertices damped). Writes gutters.csv to --results and prints it as a markdown table.
Build first: cmake --build build --target unwrap bake wavelet remap evaluate compose remap_gutter_report.
"""
import argparse
import csv
import json
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[3]
TOOLS = ("unwrap", "bake", "wavelet", "remap", "evaluate", "compose")
GUTTER_KEYS = ("tight_crossings", "tight_gap_p05", "tight_gap_median", "tight_tilt_median", "tight_tilt_p95",
               "short_fraction", "undamped_too_close_pairs", "undamped_least_chart_distance")


def tool_folder(work, label, bin_dir, relax):
    """work/bin-LABEL: this tree's tools, with RELAX as relax."""
    folder = work / f"bin-{label}"
    folder.mkdir(parents=True, exist_ok=True)
    for name, target in [(t, bin_dir / t) for t in TOOLS] + [("relax", relax)]:
        link = folder / name
        if link.is_symlink() or link.exists():
            link.unlink()
        link.symlink_to(pathlib.Path(target).resolve())
    return folder


def gutter_report(bin_dir, out):
    done = subprocess.run([str(bin_dir / "remap_gutter_report"), str(out / "atlas.gltf"), str(out / "gradient.exr"),
                           str(out / "warp.exr")], capture_output=True, text=True, check=True)
    pairs = (line.split(maxsplit=1) for line in done.stdout.splitlines())
    return {key: value for key, value in pairs if key in GUTTER_KEYS}


def equal_error(results, scene, resolution):
    for row in csv.DictReader(open(results / "equal_error.csv")):
        if row["scene"] == scene and int(row["resolution"]) == resolution and row["metric"] == "rmse_transition":
            return row
    return {}


def adaptive_row(results, scene, resolution):
    for row in csv.DictReader(open(results / "standard_vs_adaptive.csv")):
        if row["scene"] == scene and int(row["resolution"]) == resolution and row["passes"] == "1":
            return row
    return {}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--relax", action="append", required=True, metavar="LABEL=RELAX", help="a relax binary to compare")
    p.add_argument("--bin", type=pathlib.Path, default=ROOT / "build" / "bin", help="this tree's built tools")
    p.add_argument("--work", type=pathlib.Path, default=ROOT / "build" / "bench" / "gutters")
    p.add_argument("--results", type=pathlib.Path, default=ROOT / "build" / "bench" / "gutters")
    p.add_argument("--scenes", default="demo,hard_shadow")
    p.add_argument("--resolution", type=int, default=256)
    p.add_argument("--sweep", type=pathlib.Path, default=ROOT / "docs" / "benchmarks" / "standard_sweep.csv",
                   help="standard_sweep.csv of an earlier run (the standard layout does not depend on relax)")
    a = p.parse_args()
    rows = []
    for spec in a.relax:
        label, relax = spec.split("=", 1)
        tools = tool_folder(a.work, label, a.bin, relax)
        results = a.work / f"results-{label}"
        subprocess.run([sys.executable, str(ROOT / "scripts/bench/evaluate/pipeline_bench.py"), "--bin", str(tools),
                        "--work", str(a.work / label), "--results", str(results), "--scenes", a.scenes,
                        "--runs", f"{a.resolution}:1", "--sweep-from", str(a.sweep), "--pictures="], check=True)
        for scene in a.scenes.split(","):
            out = a.work / label / f"{scene}-{a.resolution}"
            remap = json.loads((out / "remap1-report.json").read_text())
            adaptive, ratio = adaptive_row(results, scene, a.resolution), equal_error(results, scene, a.resolution)
            rows.append(dict(relax=label, scene=scene, resolution=a.resolution,
                             rmse_ratio_transition=adaptive.get("rmse_ratio_transition"),
                             density_ratio_transition=adaptive.get("density_ratio_transition"),
                             texels_for_equal_error=ratio.get("texel_ratio"),
                             vertices_damped=remap["damping"]["vertices_damped"], vertices_out=remap["vertices"]["out"],
                             damping_rounds=remap["damping"]["rounds"], **gutter_report(a.bin, out)))
    a.results.mkdir(parents=True, exist_ok=True)
    with open(a.results / "gutters.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print("| " + " | ".join(rows[0]) + " |")
    print("|" + "---|" * len(rows[0]))
    for row in rows:
        print("| " + " | ".join(str(v) for v in row.values()) + " |")


if __name__ == "__main__":
    main()
