#!/usr/bin/env python3
"""relax's run time against the texel count, one process per gradient.

    scaling.py BUILD_DIR GRADIENT.exr... [--repetitions N]

Runs `bench_relax`'s BM_RelaxGradient on each gradient in a process of its
own, as the pipeline runs `relax` (in one process the small sizes reuse the
pages the runs before them faulted in, docs/benchmarks.md "Session 7"),
alternating the gradients over the repetitions, and prints a Markdown table
of the median wall and CPU times with each one's ratio to the smallest
gradient's, and the ratios of the largest to every other.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys


def run_once(bench, gradient):
    out = subprocess.run([bench, gradient, "--benchmark_filter=BM_RelaxGradient/", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    (result,) = json.loads(out)["benchmarks"]
    scale = {"ms": 1e-3, "s": 1.0, "us": 1e-6, "ns": 1e-9}[result["time_unit"]]
    return result["real_time"] * scale, result["cpu_time"] * scale, result


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("build")
    parser.add_argument("gradients", nargs="+")
    parser.add_argument("--repetitions", type=int, default=3)
    args = parser.parse_args()
    bench = os.path.join(args.build, "bin", "bench_relax")
    times = {g: [] for g in args.gradients}
    last = {}
    for _ in range(args.repetitions):
        for g in args.gradients:
            wall, cpu, result = run_once(bench, g)
            times[g].append((wall, cpu))
            last[g] = result
    rows = []
    for g in args.gradients:
        wall = statistics.median(t[0] for t in times[g])
        cpu = statistics.median(t[1] for t in times[g])
        size = re.search(r"/(\d+x\d+)(/|$)", last[g]["name"]).group(1)
        rows.append((g, size, wall, cpu, int(last[g]["steps"])))
    base = rows[0]
    print("| gradient | size | wall s | CPU s | wall / first | steps |")
    print("|---|---|---|---|---|---|")
    for g, size, wall, cpu, steps in rows:
        print(f"| {g} | {size} | {wall:.3f} | {cpu:.3f} | {wall / base[2]:.1f}× | {steps} |")
    largest = rows[-1]
    for g, size, wall, cpu, _ in rows[:-1]:
        print(f"\n{largest[1]} / {size}: {largest[2] / wall:.1f}× wall, {largest[3] / cpu:.1f}× CPU", end="")
    print(f"\n({args.repetitions} repetitions, medians; load {' '.join(f'{x:.2f}' for x in os.getloadavg())} at the end)")

if __name__ == "__main__":
    sys.exit(main())
