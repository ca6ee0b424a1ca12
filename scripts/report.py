#!/usr/bin/env python3
"""report.py OUTDIR BIN SCENE FINAL_LAYOUT FINAL_LIGHTMAP [--warp FINAL_WARP] [--points N]

Gathers one pipeline run into a single JSON document on standard output:
every stage's command, time and peak memory (OUTDIR/.stages), the tools' own
reports (atlas-report.json, remap*-report.json), and an `evaluate` run that
compares the adaptive layout with the standard one on the same surface
points (error and texel density at shadow edges and elsewhere), each direct
bake scored after compose's gutter fill (OUTDIR/filled-*.exr), as a GPU
would read it. With lightmap pages, FINAL_LIGHTMAP and FINAL_WARP name page
0's files; page p's are the same names in OUTDIR/page<p>/, and evaluate
scores every page.
With --table, prints the short human-readable summary instead (the demo's).
"""
import json
import pathlib
import subprocess
import sys


def load_json(path):
    with open(path) as f:
        return json.load(f)


def stage_records(out):
    stages = sorted((out / ".stages").glob("*.json"), key=lambda p: p.stat().st_mtime)
    return [load_json(p) for p in stages]


def tool_reports(out):
    reports = {}
    for path in sorted(out.glob("*-report.json")):
        reports[path.stem.removesuffix("-report")] = load_json(path)
    return reports


def gutter_fill_command(bin_dir, lightmap, result):
    """compose writing the direct bake `lightmap` after its gutter fill, in float, to `result`: how a
    bake is scored (here and in scripts/bench/evaluate/pipeline_bench.py). A raw bake holds 0 in its
    gutter, and the bilinear lookup of a point within half a texel of a chart border would blend it in.
    compose's seam blend is left out: the error it could add or remove is not the layout's."""
    return [str(bin_dir / "compose"), "--direct", str(lightmap), "--pixel-type", "float",
            "-o", str(result), "--quiet"]


def gutter_filled(bin_dir, lightmap):
    """The direct bake `lightmap` after compose's gutter fill, as filled-NAME beside it."""
    lightmap = pathlib.Path(lightmap)
    result = lightmap.parent / f"filled-{lightmap.name}"
    subprocess.run(gutter_fill_command(bin_dir, lightmap, result), check=True)
    return result


def page_files(out, path):
    """`path` (a file of page 0, in OUT) for every lightmap page of the atlas: page p's is in OUT/page<p>/
    under the same name (scripts/lightmap.mk)."""
    pages = load_json(out / "atlas-report.json")["atlas"].get("pages", 1)
    name = pathlib.Path(path).name
    return [pathlib.Path(path)] + [out / f"page{p}" / name for p in range(1, pages)]


def evaluation(out, bin_dir, scene, final_layout, final_lightmap, warp, points):
    result = out / "evaluate.json"
    through = [flag for w in page_files(out, warp) for flag in ("--warp", str(w))] if warp else []
    # Without --points, evaluate's default, which is chosen for a stable RMSE at transitions.
    count = ["--points", str(points)] if points else []
    final = [str(gutter_filled(bin_dir, lightmap)) for lightmap in page_files(out, final_lightmap)]
    standard = [str(gutter_filled(bin_dir, lightmap)) for lightmap in page_files(out, out / "pass0.exr")]
    subprocess.run([str(bin_dir / "evaluate"), scene, final_layout, *final, *through,
                    "--compare", str(out / "atlas.gltf"), *standard,
                    *count, "--json", str(result), "--quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    return load_json(result)


def options(out):
    folder = out / ".options"
    return {p.name: p.read_text() for p in sorted(folder.glob("*"))} if folder.is_dir() else {}


def table(report):
    lines = ["stage              seconds   peak MiB"]
    for stage in report["stages"]:
        lines.append(f"{stage['stage']:<16} {stage['seconds']:>9.2f} {stage['peak_rss_kib'] / 1024:>10.1f}")
    lines.append(f"{'total':<16} {sum(s['seconds'] for s in report['stages']):>9.2f}")
    ev = report["evaluate"]
    adaptive, standard = ev["layouts"][0], ev["layouts"][1]
    lines.append("")
    lines.append(f"texels: {standard['width']}x{standard['height']} in both layouts; "
                 f"{ev['points']} surface points, {ev['transition_points']} at light/shadow transitions")
    lines.append("                      standard    adaptive    ratio")
    for key, label in (("transition", "at transitions"), ("elsewhere", "elsewhere")):
        s, a = standard["texel_density"][key], adaptive["texel_density"][key]
        lines.append(f"texels/m2 {label:<15} {s:>9.1f} {a:>11.1f} {a / s if s else 0:>8.2f}x")
    for key, label in (("transition", "at transitions"), ("all", "overall")):
        s, a = standard[key]["rmse"], adaptive[key]["rmse"]
        lines.append(f"RMSE lx   {label:<15} {s:>9.4f} {a:>11.4f} {a / s if s else 0:>8.2f}x")
    for key, label in (("bytes_rgba16f", "RGBA16F"), ("bytes_bc6h", "BC6H")):
        a, s = ev["comparison"][key]
        lines.append(f"KiB {label:<21} {s / 1024:>9.1f} {a / 1024:>11.1f} {a / s if s else 0:>8.2f}x")
    return "\n".join(lines)


def main(argv):
    if len(argv) >= 3 and argv[1] == "--table":
        print(table(load_json(argv[2])))
        return 0
    if len(argv) < 6:
        print(__doc__, file=sys.stderr)
        return 2
    out, bin_dir = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    scene, final_layout, final_lightmap = argv[3], argv[4], argv[5]
    points = int(argv[argv.index("--points") + 1]) if "--points" in argv else None
    warp = argv[argv.index("--warp") + 1] if "--warp" in argv else None
    report = {
        "scene": scene,
        "options": options(out),
        "stages": stage_records(out),
        "reports": tool_reports(out),
        "layout": "warp" if warp else "mesh",
        "evaluate": evaluation(out, bin_dir, scene, final_layout, final_lightmap, warp, points),
    }
    json.dump(report, sys.stdout, indent=2)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
