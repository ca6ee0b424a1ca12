#!/usr/bin/env python3
"""Runs bench_unwrap and prints the comparison with xatlas (issue 2) as a
Markdown table: coverage, L2 and L-infinity stretch, charts, wall time
(charts + pack), CPU time of the whole unwrap, and the packings tried.

Usage: scripts/bench/unwrap/run.py [BUILD_DIR]   (default: build)
"""
import json
import os
import subprocess
import sys

# xatlas at its 2022 head, 2 threads, padding 2, resolution 1024 (issue 2):
# coverage default / brute force, L2 stretch, charts, seconds charts + pack.
XATLAS = {
    "teapot": (0.590, 0.637, 1.0016, 52, 0.07, 0.07),
    "spot": (0.635, 0.636, 1.0032, 39, 0.30, 0.07),
    "fandisk": (0.628, 0.666, 1.0010, 15, 0.22, 0.08),
    "rocker-arm": (0.579, 0.619, 1.0028, 43, 6.3, 0.11),
    "stanford-bunny": (0.545, 0.599, 1.0082, 62, 18.0, 0.15),
    "beast": (0.535, 0.603, 1.0779, 985, 10.4, 0.19),
}


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    binary = os.path.join(build, "bin", "bench_unwrap")
    out = subprocess.run([binary, "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    rows = {b["name"].split("/")[1]: b for b in json.loads(out)["benchmarks"] if "error_occurred" not in b}
    print("| mesh | coverage ours / xatlas bf | L2 stretch ours / xatlas | L∞ ours | charts ours / xatlas |"
          " time ours: charts + pack (s) | ours: CPU s, all threads | xatlas: charts + pack (s) | packings |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, (_, bf, l2, charts, xt_charts, xt_pack) in XATLAS.items():
        if name not in rows:
            print(f"| {name} | (missing) | | | | | | | |")
            continue
        b = rows[name]
        print(f"| {name} | {b['coverage']:.3f} / {bf:.3f} | {b['l2_stretch']:.4f} / {l2:.4f} |"
              f" {b['linf_stretch']:.2f} | {int(b['charts'])} / {charts} |"
              f" {b['seconds_charts']:.2f} + {b['seconds_pack']:.2f} | {b['cpu_seconds']:.2f} | {xt_charts} + {xt_pack} |"
              f" {int(b['pack_attempts'])} |")


if __name__ == "__main__":
    main()
