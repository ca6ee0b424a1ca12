#!/usr/bin/env python3
"""Runs bench_unwrap and prints the comparison with xatlas (issue 2) as a
Markdown table: coverage, L2 and L-infinity stretch, charts, CPU time of the
whole unwrap (all threads), wall time (charts + pack), and the packings tried.

With --baseline, a second build's bench_unwrap (say, of main) runs too,
interleaved with ours mesh by mesh and run by run, so that both see the same
machine load; a second table compares the two. CPU seconds are the least over
--runs runs: load only ever adds to them.

Usage: scripts/bench/unwrap/run.py [BUILD_DIR] [--baseline BUILD_DIR] [--runs N]
       (default: build, no baseline, 1 run)
"""
import argparse
import json
import os
import subprocess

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


def bench(build, mesh):
    """One run of one mesh: the benchmark's counters, or None when it failed."""
    binary = os.path.join(build, "bin", "bench_unwrap")
    out = subprocess.run([binary, "--benchmark_format=json", f"--benchmark_filter=^unwrap/{mesh}/"],
                         check=True, capture_output=True, text=True).stdout
    rows = [b for b in json.loads(out)["benchmarks"] if "error_occurred" not in b]
    return rows[0] if rows else None


def best_runs(builds, runs):
    """Per build, per mesh: the run with the least CPU time, runs interleaved across builds."""
    best = [{} for _ in builds]
    for mesh in XATLAS:
        for _ in range(runs):
            for i, build in enumerate(builds):
                b = bench(build, mesh)
                if b and (mesh not in best[i] or b["cpu_seconds"] < best[i][mesh]["cpu_seconds"]):
                    best[i][mesh] = b
    return best


def xatlas_table(rows):
    print("| mesh | coverage ours / xatlas bf | L2 stretch ours / xatlas | L∞ ours | charts ours / xatlas |"
          " ours: CPU s, all threads | ours: wall charts + pack (s) | xatlas: charts + pack (s) | packings |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, (_, bf, l2, charts, xt_charts, xt_pack) in XATLAS.items():
        if name not in rows:
            print(f"| {name} | (missing) | | | | | | | |")
            continue
        b = rows[name]
        print(f"| {name} | {b['coverage']:.3f} / {bf:.3f} | {b['l2_stretch']:.4f} / {l2:.4f} |"
              f" {b['linf_stretch']:.2f} | {int(b['charts'])} / {charts} | {b['cpu_seconds']:.3f} |"
              f" {b['seconds_charts']:.2f} + {b['seconds_pack']:.2f} | {xt_charts} + {xt_pack} | {int(b['pack_attempts'])} |")


def baseline_table(rows, base):
    print("| mesh | CPU s: baseline → ours | coverage | L2 stretch | L∞ stretch | charts | packings |")
    print("|---|---|---|---|---|---|---|")
    for name in XATLAS:
        if name not in rows or name not in base:
            print(f"| {name} | (missing) | | | | | |")
            continue
        a, b = base[name], rows[name]
        print(f"| {name} | {a['cpu_seconds']:.3f} → {b['cpu_seconds']:.3f} | {a['coverage']:.3f} → {b['coverage']:.3f} |"
              f" {a['l2_stretch']:.4f} → {b['l2_stretch']:.4f} | {a['linf_stretch']:.2f} → {b['linf_stretch']:.2f} |"
              f" {int(a['charts'])} → {int(b['charts'])} | {int(a['pack_attempts'])} → {int(b['pack_attempts'])} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build", nargs="?", default="build")
    parser.add_argument("--baseline", help="a second build directory to compare with, run interleaved")
    parser.add_argument("--runs", type=int, default=1, help="runs per mesh and build; the least CPU time is kept")
    args = parser.parse_args()
    builds = [args.build] + ([args.baseline] if args.baseline else [])
    best = best_runs(builds, args.runs)
    xatlas_table(best[0])
    if args.baseline:
        print()
        baseline_table(best[0], best[1])


if __name__ == "__main__":
    main()
