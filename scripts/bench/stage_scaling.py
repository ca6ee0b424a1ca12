#!/usr/bin/python3
"""Each pipeline stage's time and memory as the texel count grows (issue 8), in one run.

From the top of the repository, after scripts/setup (the plot needs Debian's
python3-matplotlib; without it the CSV and the table are still written):

  scripts/bench/stage_scaling.py

means

  scripts/bench/stage_scaling.py --bin build/bin --work build/bench/scaling --results docs/benchmarks \\
      --scene demo --resolutions 256,512,1024,2048

For each resolution it runs one adaptive pass of scripts/lightmap.mk from
scratch (EFFECTS=direct, PASSES=1, pipeline defaults: unwrap, bake, wavelet,
relax, remap, bake again, compose) in --work/SCENE-RES, one stage at a time
(make -j1). scripts/stage records each stage's wall time, CPU time (user +
system, all threads) and peak resident memory. Written to --results:
- stage_scaling.csv: one row per resolution and stage;
- stage_scaling.png: wall time, CPU time and peak memory against texels,
  log-log, one line per stage, with reference slopes N and N log N;
- stage_scaling.md: the tables and the fitted exponents (slope of log time,
  or log memory, against log texels over the two largest resolutions), with
  the machine, the date and the load average before and after.
On 2026-12-13, at load 9-14 on the shared 2-core machine, the demo took 20 min
up to 1024^2, 15 min of it relax at 1024^2 (250 s CPU): relax at 2048^2 on the
demo's gradient needs some 1000 s CPU more, so give --timeout.
"""
import argparse
import csv
import json
import math
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
MAKEFILE = ROOT / "scripts" / "lightmap.mk"
# The stages of one pass in pipeline order, as scripts/lightmap.mk names them, and their labels.
STAGES = [("unwrap", "unwrap"), ("bake-pass0", "bake"), ("wavelet1", "wavelet"), ("relax1", "relax"),
          ("remap1", "remap"), ("bake-pass1", "bake again"), ("compose", "compose")]
FIELDS = ["scene", "resolution", "texels", "stage", "wall_s", "cpu_s", "peak_rss_mib"]


def run_pipeline(args, resolution):
    """One pass at `resolution` from scratch: its folder, and None or why it stopped early.

    make runs in its own session, so that a run past --timeout is stopped with every stage it started."""
    out = args.work / f"{args.scene}-{resolution}"
    if out.exists():
        shutil.rmtree(out)
    make = subprocess.Popen(["make", "--no-print-directory", "-s", "-j1", "-f", str(MAKEFILE),
                             f"SCENE={ROOT / 'scenes' / (args.scene + '.gltf')}", f"OUT={out}", f"BIN={args.bin}",
                             f"RESOLUTION={resolution}", "PASSES=1", "EFFECTS=direct", str(out / "final.exr")],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        _, errors = make.communicate(timeout=args.timeout or None)
    except subprocess.TimeoutExpired:
        os.killpg(make.pid, signal.SIGTERM)
        make.communicate()
        return out, f"stopped after {args.timeout:g} s"
    if make.returncode != 0:
        lines = [l for l in errors.splitlines() if l.strip()]
        return out, lines[-1] if lines else f"make exited with {make.returncode}"
    return out, None


def stage_rows(scene, resolution, out):
    """The CSV rows of the stages of one run that finished, from the records scripts/stage wrote in OUT/.stages."""
    rows = []
    for name, label in STAGES:
        path = out / ".stages" / f"{name}.json"
        if not path.exists():
            continue
        record = json.loads(path.read_text())
        rows.append(dict(scene=scene, resolution=resolution, texels=resolution ** 2, stage=label,
                         wall_s=record["seconds"], cpu_s=record["cpu_seconds"],
                         peak_rss_mib=round(record["peak_rss_kib"] / 1024, 1)))
    return rows


def with_totals(rows):
    """rows plus one 'total' row per complete run: summed times, largest peak (the stages run one at a time)."""
    totals = []
    for resolution in dict.fromkeys(r["resolution"] for r in rows):
        run = [r for r in rows if r["resolution"] == resolution]
        if len(run) < len(STAGES):
            continue
        totals.append(dict(run[0], stage="total", wall_s=round(sum(r["wall_s"] for r in run), 3),
                           cpu_s=round(sum(r["cpu_s"] for r in run), 2),
                           peak_rss_mib=max(r["peak_rss_mib"] for r in run)))
    return rows + totals


def series(rows, stage, key):
    """(texels, value) of one stage, by texel count."""
    return sorted((r["texels"], r[key]) for r in rows if r["stage"] == stage)


def exponent(points):
    """Slope of log value against log texels between the two largest texel counts (None if not positive)."""
    if len(points) < 2 or min(points[-2][1], points[-1][1]) <= 0:
        return None
    (n0, v0), (n1, v1) = points[-2], points[-1]
    return math.log(v1 / v0) / math.log(n1 / n0)


def plot(rows, path):
    """Wall time, CPU time and peak memory against texels, log-log, with reference slopes N and N log N."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("no plot: matplotlib is missing (apt-get install python3-matplotlib)")
        return
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    for ax, key, label in ((axes[0], "wall_s", "wall time, s"), (axes[1], "cpu_s", "CPU time (user + system), s"),
                           (axes[2], "peak_rss_mib", "peak memory, MiB")):
        for stage in [label for _, label in STAGES] + ["total"]:
            points = series(rows, stage, key)
            style = dict(color="k", linewidth=2) if stage == "total" else {}
            ax.plot([n for n, _ in points], [v for _, v in points], "o-", label=stage, **style)
        # The reference slopes start from the smallest run's total and span every texel count measured.
        texels = sorted({r["texels"] for r in rows})
        n0, v0 = series(rows, "total", key)[0]
        ax.plot(texels, [v0 * n / n0 for n in texels], ":", color="0.5", label="∝ N")
        ax.plot(texels, [v0 * n * math.log(n) / (n0 * math.log(n0)) for n in texels], "--", color="0.5",
                label="∝ N log N")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("texels N")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_title("wall time per stage (one run, shared machine)")
    axes[1].set_title("CPU time per stage")
    axes[2].set_title("peak resident memory per stage")
    axes[2].legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def number(value):
    return "–" if value is None else f"{value:.3g}"


def table(rows, key, header):
    """Markdown: one row per stage, one column per resolution, then the exponent."""
    resolutions = list(dict.fromkeys(r["resolution"] for r in rows))
    lines = ["| " + " | ".join([header] + [f"{res}²" for res in resolutions] + ["exponent"]) + " |",
             "|" + "---|" * (len(resolutions) + 2)]
    for stage in dict.fromkeys(r["stage"] for r in rows):
        by_res = {r["resolution"]: r[key] for r in rows if r["stage"] == stage}
        lines.append("| " + " | ".join([stage] + [number(by_res.get(res)) for res in resolutions] +
                                       [number(exponent(series(rows, stage, key)))]) + " |")
    return "\n".join(lines)


def summary(rows, scene, started, finished, stops):
    """The three tables as markdown; `stops`: one line per run that did not finish."""
    return "\n\n".join([
        f"Scene {scene}; started {started}; finished {finished}.", *stops,
        "Exponent: slope of log value against log texels between the two largest resolutions "
        "(1 = linear in the texel count).",
        table(rows, "wall_s", "wall s"), table(rows, "cpu_s", "CPU s"), table(rows, "peak_rss_mib", "peak MiB")]) + "\n"


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    log(f"wrote {path}")


def machine():
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    load = " ".join(open("/proc/loadavg").read().split()[:3])
    return f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} ({cpu}, {os.cpu_count()} cores, load average {load})"


def log(message):
    print(message, file=sys.stderr, flush=True)


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bin", type=pathlib.Path, default=ROOT / "build" / "bin", help="folder of the built tools")
    p.add_argument("--work", type=pathlib.Path, default=ROOT / "build" / "bench" / "scaling",
                   help="folder of the pipeline runs")
    p.add_argument("--results", type=pathlib.Path, default=ROOT / "docs" / "benchmarks", help="CSV, plot and table")
    p.add_argument("--scene", default="demo", help="a scene of scenes/, without .gltf")
    p.add_argument("--resolutions", default="256,512,1024,2048", help="atlas sides, comma-separated")
    p.add_argument("--timeout", type=float, default=0,
                   help="seconds after which a resolution's run is stopped (0 = none); its finished stages count")
    a = p.parse_args()
    a.bin, a.work = a.bin.resolve(), a.work.resolve()
    a.resolutions = [int(r) for r in a.resolutions.split(",") if r]
    return a


def main():
    a = parse_args()
    for folder in (a.work, a.results):
        folder.mkdir(parents=True, exist_ok=True)
    started = machine()
    rows, stops = [], []
    for resolution in a.resolutions:
        start = time.perf_counter()
        out, stop = run_pipeline(a, resolution)
        rows += stage_rows(a.scene, resolution, out)
        log(f"{a.scene} {resolution}^2: {time.perf_counter() - start:.0f} s, {stop or 'ok'}")
        if stop:
            stops.append(f"{resolution}²: {stop}; the stages from the one it was in on have no figures.")
    rows = with_totals(rows)
    write_csv(a.results / "stage_scaling.csv", rows)
    plot(rows, a.results / "stage_scaling.png")
    (a.results / "stage_scaling.md").write_text(summary(rows, a.scene, started, machine(), stops))
    log(f"wrote {a.results / 'stage_scaling.md'}")


if __name__ == "__main__":
    main()
