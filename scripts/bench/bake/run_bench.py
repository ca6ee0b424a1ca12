#!/usr/bin/env python3
"""Runs bench_bake once and writes its tables into docs/bake.md.

Usage: scripts/bench/bake/run_bench.py BUILD_DIR [--out docs/bake.md] [--repetitions N]

All ratios come from one run (the machine is shared and noisy): the baker's
rays/s over the bare Embree loop's rays/s on the same logged rays, the
2-thread over the 1-thread bake time, and the early exit's time and error.
Every case runs N times in random order (baker and bare loop interleaved)
and the tables take the medians.
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys

BEGIN = "<!-- bench:begin -->"
END = "<!-- bench:end -->"


def run(build, repetitions):
    exe = pathlib.Path(build) / "bin" / "bench_bake"
    out = subprocess.run([str(exe), "--benchmark_format=json", f"--benchmark_repetitions={repetitions}",
                          "--benchmark_enable_random_interleaving=true"],
                         check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def parse(data):
    """The median row of each case (the only row of a single-repetition case)."""
    rows = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        parts = b["run_name"].split("/") if "run_name" in b else b["name"].split("/")
        key = tuple(p for p in parts if ":" not in p and p not in ("real_time", "process_time"))
        if b.get("run_type") == "aggregate" or key not in rows:
            rows[key] = b
    return rows


def tables(data):
    rows = parse(data)
    scene = {"0": "hard (point light)", "1": "soft (area light)"}
    validity = {"0": "every ray", "1": "skips (default)"}
    lines = ["| scene | res | validity test | threads | wall (ms) | CPU (ms) | rays | of which validity | Mrays/s wall | Mrays/CPU-s | bare 1-ray Mrays/CPU-s | bare stream Mrays/CPU-s | baker / best bare (CPU) | (wall) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    speedups = []
    cpu_rate = lambda x: x["rays"] / x["cpu_time"] / 1e3 if x else float("nan")
    wall_rate = lambda x: x["rays"] / x["real_time"] / 1e3 if x else float("nan")
    for s in ("0", "1"):
        for res in ("512", "1024"):
            for v in ("0", "1"):
                t1 = rows.get(("BM_Bake", s, res, "1", v))
                for th in ("1", "2"):
                    b = rows.get(("BM_Bake", s, res, th, v))
                    if not b:
                        continue
                    bare = [rows.get(("BM_Bare", s, res, "2", m, v)) for m in ("0", "1")]
                    bare_cpu = [cpu_rate(x) for x in bare]
                    rate, rate_cpu = wall_rate(b), cpu_rate(b)
                    cells = (f"| {scene[s]} | {res}² | {validity[v]} | {th} | {b['real_time']:.0f} | {b['cpu_time']:.0f} | "
                             f"{b['rays']:.3g} | {b.get('validity_rays', float('nan')):.3g} | {rate:.2f} | {rate_cpu:.2f} | ")
                    if th == "2":
                        wall_ratio = rate / max(wall_rate(x) for x in bare)
                        cells += f"{bare_cpu[0]:.2f} | {bare_cpu[1]:.2f} | {rate_cpu / max(bare_cpu):.0%} | {wall_ratio:.0%} |"
                    else:
                        cells += "| | | |"
                    lines.append(cells)
                t2 = rows.get(("BM_Bake", s, res, "2", v))
                b1, b2 = rows.get(("BM_Bare", s, res, "1", "1", v)), rows.get(("BM_Bare", s, res, "2", "1", v))
                bare = f"{b1['real_time'] / b2['real_time']:.2f}× | {b1['cpu_time'] / b2['cpu_time']:.2f}" if b1 and b2 else " | "
                if t1 and t2:
                    speedups.append(f"| {scene[s]} | {res}² | {validity[v]} | {t1['real_time'] / t2['real_time']:.2f}× | "
                                    f"{t1['cpu_time'] / t2['cpu_time']:.2f} | {bare} |")
    lines += ["", "| scene | res | validity test | 1 → 2 threads wall speed-up | CPU(1) / CPU(2) (1 = no threading overhead) | "
                  "bare stream loop 1 → 2 threads wall | bare CPU(1) / CPU(2) |",
              "|---|---|---|---|---|---|---|"] + speedups
    lines += ["", "| early exit | time (ms) | rays | penumbra points | RMS error / peak vs 1024 spp |", "|---|---|---|---|---|"]
    for arg, label in (("1", "on (kEarlyExitSamples first samples)"), ("0", "off")):
        b = rows.get(("BM_EarlyExit", arg))
        if b:
            lines.append(f"| {label} | {b['real_time']:.0f} | {b['rays']:.3g} | {b['penumbra_points']:.0f} | "
                         f"{b['rms_error_of_peak']:.2e} |")
    ctx = data.get("context", {})
    lines += ["", f"Machine: {ctx.get('num_cpus', '?')} CPUs at {ctx.get('mhz_per_cpu', '?')} MHz, "
                  f"load average {ctx.get('load_avg', '?')} at the start and {data.get('load_at_end', '?')} "
                  f"at the end (shared with other jobs), {ctx.get('date', '')}."]
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("build")
    parser.add_argument("--out", default=str(pathlib.Path(__file__).resolve().parents[3] / "docs" / "bake.md"))
    parser.add_argument("--json", help="use this bench_bake JSON output instead of running it")
    parser.add_argument("--repetitions", type=int, default=5)
    args = parser.parse_args()
    if args.json:
        data = json.load(open(args.json))
    else:
        data = run(args.build, args.repetitions)
        data["load_at_end"] = [round(x, 2) for x in os.getloadavg()]
    text = tables(data)
    out = pathlib.Path(args.out)
    doc = out.read_text() if out.exists() else f"{BEGIN}\n{END}\n"
    head, rest = doc.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    out.write_text(head + BEGIN + "\n" + text + "\n" + END + tail)
    print(text)


if __name__ == "__main__":
    sys.exit(main())
