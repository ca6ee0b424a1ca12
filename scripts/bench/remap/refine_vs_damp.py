#!/usr/bin/env python3
"""Refinement against --no-refine on the same warp, for docs/remap.md.

usage: refine_vs_damp.py BIN SCENE.gltf OUT [SCENE.gltf OUT ...]

Each OUT is the pipeline folder of the SCENE before it (scripts/lightmap SCENE OUT ...) holding
atlas.gltf, warp.exr and pass1.exr. For each, remap runs on atlas.gltf and
warp.exr with and without --no-refine (reports in OUT/bench-remap-*.json), and
evaluate measures the texel density of each result against atlas.gltf (the
standard layout) on the same points. Prints one Markdown row per run.
"""
import json
import os
import subprocess
import sys
import tempfile
import time


def run_remap(bin_dir, out, refine):
    tag = "refine" if refine else "norefine"
    mesh = os.path.join(out, f"bench-remap-{tag}.gltf")
    report = os.path.join(out, f"bench-remap-{tag}.json")
    cmd = [os.path.join(bin_dir, "remap"), os.path.join(out, "atlas.gltf"), os.path.join(out, "warp.exr"),
           "-o", mesh, "--report", report, "--quiet"] + ([] if refine else ["--no-refine"])
    start = time.monotonic()
    subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
    seconds = time.monotonic() - start
    with open(report) as f:
        return mesh, json.load(f), seconds


def density_ratios(bin_dir, scene, out, mesh):
    with tempfile.NamedTemporaryFile(suffix=".json") as tmp:
        subprocess.run([os.path.join(bin_dir, "evaluate"), scene, mesh, os.path.join(out, "pass1.exr"),
                        "--compare", os.path.join(out, "atlas.gltf"), "--quiet", "--json", tmp.name],
                       check=True, stdout=subprocess.DEVNULL)
        with open(tmp.name) as f:
            c = json.load(f)["comparison"]
    return c["density_ratio_transition"], c["density_ratio_elsewhere"]


def main():
    if len(sys.argv) < 4 or len(sys.argv) % 2 != 0:
        sys.exit(__doc__)
    bin_dir = sys.argv[1]
    print("| scene | mode | triangles in → out | remap wall s | damping rounds | vertices damped | min kept |"
          " density at transitions | elsewhere |")
    print("|---|---|---|---|---|---|---|---|---|")
    for scene, out in zip(sys.argv[2::2], sys.argv[3::2]):
        for refine in (True, False):
            mesh, r, seconds = run_remap(bin_dir, out, refine)
            transition, elsewhere = density_ratios(bin_dir, scene, out, mesh)
            d = r["damping"]
            print(f"| {os.path.basename(scene)} | {'refine' if refine else '--no-refine'} | "
                  f"{r['triangles']['in']} → {r['triangles']['out']} | {seconds:.2f} | {d['rounds']} | "
                  f"{d['vertices_damped']} of {r['vertices']['out']} | {d['min_factor']:.3g} | "
                  f"{transition:.3f}× | {elsewhere:.3f}× |")


if __name__ == "__main__":
    main()
