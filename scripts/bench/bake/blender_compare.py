#!/usr/bin/python3
"""Our baker against Blender 3.4's Cycles bake, measured in one run.

Usage: scripts/bench/bake/blender_compare.py BUILD_DIR [--scenes hard_shadow soft_shadow]
           [--resolutions 512 1024] [--samples 64] [--threads 2] [--work DIR] [--out docs/bake.md]

For each shipped scene (scenes/NAME.gltf) and resolution: `unwrap` gives the
lightmap UVs (TEXCOORD_1); `bake` and Blender (blender_bake.py, headless)
bake direct diffuse light into them at the same resolution and sample count
with the same number of threads, and both fill 2 texels of gutter (Blender's
bake margin; our `compose --dilate 2`, as the pipeline does), so that
bilinear lookups at chart borders do not read black; `evaluate` measures
both lightmaps against the same reference irradiance. Our time is the whole
`bake` and `compose` processes (reading the scene and building the BVH
included); Blender's is its bake call alone, so the speed-up is a lower bound. Writes the table between the
<!-- blender:begin --> and <!-- blender:end --> markers of --out.
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[3]
BEGIN, END = "<!-- blender:begin -->", "<!-- blender:end -->"
MARGIN = 2  # texels of gutter fill on both sides: Blender's bake margin, our compose --dilate


def blender_env():
    # Blender embeds the system Python; a pyenv python3 first on PATH makes it
    # look for its modules (numpy) in the wrong installation.
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep) if ".pyenv" not in p)
    return env


def run(cmd, **kw):
    return subprocess.run([str(c) for c in cmd], check=True, capture_output=True, text=True, **kw)


def timed(cmd, **kw):
    start = time.perf_counter()
    out = run(cmd, **kw)
    return time.perf_counter() - start, out


def error(build, scene, mesh, lightmap, work):
    report = work / (lightmap.stem + ".json")
    run([build / "bin" / "evaluate", scene, mesh, lightmap, "--json", report, "--quiet"])
    layout = json.loads(report.read_text())["layouts"][0]
    return layout["all"]["rmse"], layout["transition"]["rmse"]


def compare(build, name, resolution, samples, threads, work):
    scene = ROOT / "scenes" / f"{name}.gltf"
    mesh = work / f"{name}_{resolution}.gltf"
    run([build / "bin" / "unwrap", scene, "-o", mesh, "--resolution", resolution, "--quiet"])
    baked, ours = work / f"{name}_{resolution}_bake.exr", work / f"{name}_{resolution}_ours.exr"
    bake_seconds, _ = timed([build / "bin" / "bake", mesh, "-o", baked, "--resolution", resolution,
                             "--samples", samples, "--threads", threads, "--quiet"])
    # The pipeline's gutter fill, as wide as Blender's bake margin (MARGIN texels).
    fill_seconds, _ = timed([build / "bin" / "compose", "--direct", baked, "--dilate", MARGIN,
                             "--pixel-type", "float", "-o", ours, "--threads", threads, "--quiet"])
    our_seconds = bake_seconds + fill_seconds
    theirs = work / f"{name}_{resolution}_blender.exr"
    blender_seconds, out = timed(["blender", "-b", "--factory-startup", "--python",
                                  ROOT / "scripts" / "bench" / "bake" / "blender_bake.py", "--",
                                  mesh, theirs, resolution, samples, threads, MARGIN], env=blender_env())
    line = next(l for l in out.stdout.splitlines() if l.startswith("BAKE "))
    bake_call = json.loads(line[5:])["seconds"]
    return {"scene": name, "resolution": resolution, "samples": samples, "ours_s": our_seconds,
            "blender_bake_s": bake_call, "blender_process_s": blender_seconds,
            "ours_error": error(build, scene, mesh, ours, work),
            "blender_error": error(build, scene, mesh, theirs, work)}


def table(rows, threads):
    lines = ["| scene | res | samples | ours (s, bake + fill processes) | Blender bake call (s) | Blender process (s) | "
             "speed-up (bake call / ours) | RMSE lx ours | RMSE lx Blender | transitions RMSE ours | Blender |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['scene']} | {r['resolution']}² | {r['samples']} | {r['ours_s']:.2f} | "
                     f"{r['blender_bake_s']:.2f} | {r['blender_process_s']:.2f} | "
                     f"{r['blender_bake_s'] / r['ours_s']:.1f}× | {r['ours_error'][0]:.4f} | "
                     f"{r['blender_error'][0]:.4f} | {r['ours_error'][1]:.4f} | {r['blender_error'][1]:.4f} |")
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    lines += ["", f"{threads} threads each; load average {load} at the end; "
                  f"{time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}."]
    return "\n".join(lines)


def write(out, text):
    doc = out.read_text() if out.exists() else ""
    if BEGIN not in doc:
        doc += f"\n{BEGIN}\n{END}\n"
    head, rest = doc.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    out.write_text(head + BEGIN + "\n" + text + "\n" + END + tail)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build", type=pathlib.Path)
    parser.add_argument("--scenes", nargs="+", default=["hard_shadow", "soft_shadow"])
    parser.add_argument("--resolutions", nargs="+", type=int, default=[512, 1024])
    parser.add_argument("--samples", type=int, default=64)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--work", type=pathlib.Path, default=pathlib.Path("/tmp/blender_compare"))
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "docs" / "bake.md")
    args = parser.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    rows = [compare(args.build.resolve(), name, r, args.samples, args.threads, args.work)
            for name in args.scenes for r in args.resolutions]
    text = table(rows, args.threads)
    write(args.out, text)
    print(text)


if __name__ == "__main__":
    sys.exit(main())
