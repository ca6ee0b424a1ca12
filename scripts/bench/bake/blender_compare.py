#!/usr/bin/python3
"""Our baker against Blender 3.4's Cycles bake, measured in one run.

Usage: scripts/bench/bake/blender_compare.py BUILD_DIR [table|curve] [--scenes ...]
           [--resolutions ...] [--samples ...] [--supersample ...] [--threads 2]
           [--reference-samples 1024] [--work DIR] [--out FILE] [--results DIR]

Both modes: `unwrap` gives a shipped scene (scenes/NAME.gltf) its lightmap
UVs (TEXCOORD_1); `bake` and Blender (blender_bake.py, headless) bake direct
diffuse light into them at the same resolution and sample count with the
same number of threads, and both fill 2 texels of gutter in the same call
(Blender's bake margin; our `bake --margin 2`, compose's fill), so that
bilinear lookups at chart borders do not read black; `evaluate` measures both
lightmaps against the same reference irradiance (--reference-samples shadow
rays per emitter triangle, so that the reference's own noise stays below the
bakes'). Our time is the whole `bake` process (reading the scene and
building the BVH included); Blender's is its bake call alone, so the
speed-up is a lower bound.

table (issue 3): every --scenes × --resolutions at one sample count (default
64), ours with its defaults and with --no-early-exit; writes the table
between the <!-- blender:begin --> and <!-- blender:end --> markers of --out
(default docs/bake.md).

curve (issue 8, run time against error for the baker alone): one scene and
resolution (default soft_shadow, 512²), ours at every --samples (default
1 4 16 64 256) × --supersample (default 1 2), with and without the early
exit, and Cycles at every --samples; writes bake_time_error.csv and
bake_time_error.png (error against time, log-log) to --results (default
docs/benchmarks) and the table between <!-- bake-curve:begin --> and
<!-- bake-curve:end --> of --out (default docs/benchmarks.md). About 10 min
at load 5 on 2 cores, 2/3 of it in Blender.
"""
import argparse
import csv
import json
import os
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[3]
MARGIN = 2  # texels of gutter fill on both sides: Blender's bake margin, our bake --margin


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


def load():
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def now():
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())


def unwrap(build, name, resolution, work):
    mesh = work / f"{name}_{resolution}.gltf"
    run([build / "bin" / "unwrap", ROOT / "scenes" / f"{name}.gltf", "-o", mesh, "--resolution", resolution, "--quiet"])
    return mesh


def bake_ours(build, mesh, resolution, samples, supersample, early_exit, threads, out):
    """Seconds of our bake process, gutter fill included; the filled lightmap goes to `out`."""
    options = ["--samples", samples, "--supersample", supersample] + ([] if early_exit else ["--no-early-exit"])
    seconds, _ = timed([build / "bin" / "bake", mesh, "-o", out, "--resolution", resolution, "--margin", MARGIN,
                        "--threads", threads, "--quiet"] + options)
    return seconds


def bake_blender(mesh, resolution, samples, threads, out):
    """(seconds of the bake call, seconds of the whole Blender process)."""
    seconds, result = timed(["blender", "-b", "--factory-startup", "--python",
                             ROOT / "scripts" / "bench" / "bake" / "blender_bake.py", "--",
                             mesh, out, resolution, samples, threads, MARGIN], env=blender_env())
    line = next(l for l in result.stdout.splitlines() if l.startswith("BAKE "))
    return json.loads(line[5:])["seconds"], seconds


def error(build, name, mesh, lightmap, reference_samples, threads):
    """(RMSE, RMSE at transitions) in lux, by `evaluate`."""
    report = lightmap.with_suffix(".json")
    run([build / "bin" / "evaluate", ROOT / "scenes" / f"{name}.gltf", mesh, lightmap, "--json", report,
         "--reference-samples", reference_samples, "--threads", threads, "--quiet"])
    layout = json.loads(report.read_text())["layouts"][0]
    return layout["all"]["rmse"], layout["transition"]["rmse"]


def write_between(out, begin, end, text):
    doc = out.read_text() if out.exists() else ""
    if begin not in doc:
        doc += f"\n{begin}\n{end}\n"
    head, rest = doc.split(begin, 1)
    _, tail = rest.split(end, 1)
    out.write_text(head + begin + "\n" + text + "\n" + end + tail)


# --- table (issue 3) ---------------------------------------------------------

def compare(build, name, resolution, samples, args):
    work = args.work
    mesh = unwrap(build, name, resolution, work)
    theirs = work / f"{name}_{resolution}_blender.exr"
    call_seconds, process_seconds = bake_blender(mesh, resolution, samples, args.threads, theirs)
    blender_error = error(build, name, mesh, theirs, args.reference_samples, args.threads)
    rows = []
    for early_exit in (True, False):
        ours = work / f"{name}_{resolution}_ours{'' if early_exit else '_full'}.exr"
        seconds = bake_ours(build, mesh, resolution, samples, 1, early_exit, args.threads, ours)
        rows.append({"scene": name, "resolution": resolution, "samples": samples,
                     "options": "defaults" if early_exit else "--no-early-exit", "ours_s": seconds,
                     "blender_bake_s": call_seconds, "blender_process_s": process_seconds,
                     "ours_error": error(build, name, mesh, ours, args.reference_samples, args.threads),
                     "blender_error": blender_error})
    return rows


def table(rows, threads, started):
    lines = ["| scene | res | samples | ours | ours (s, bake process with --margin) | Blender bake call (s) | "
             "Blender process (s) | speed-up (bake call / ours) | RMSE lx ours | RMSE lx Blender | "
             "transitions RMSE ours | Blender |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['scene']} | {r['resolution']}² | {r['samples']} | {r['options']} | {r['ours_s']:.2f} | "
                     f"{r['blender_bake_s']:.2f} | {r['blender_process_s']:.2f} | "
                     f"{r['blender_bake_s'] / r['ours_s']:.1f}× | {r['ours_error'][0]:.4f} | "
                     f"{r['blender_error'][0]:.4f} | {r['ours_error'][1]:.4f} | {r['blender_error'][1]:.4f} |")
    lines += ["", f"{threads} threads each; started {started}, finished {now()}, load average {load()} at the end."]
    return "\n".join(lines)


def run_table(build, args):
    started = f"{now()} (load {load()})"
    rows = [row for name in args.scenes for r in args.resolutions for row in compare(build, name, r, args.samples[0], args)]
    text = table(rows, args.threads, started)
    write_between(args.out, "<!-- blender:begin -->", "<!-- blender:end -->", text)
    print(text)


# --- curve (issue 8) ---------------------------------------------------------

CURVE_FIELDS = ["baker", "samples", "supersample", "early_exit", "seconds", "process_seconds", "rmse",
                "rmse_transition", "load_1min"]


def curve_rows(build, args):
    name, resolution, work = args.scenes[0], args.resolutions[0], args.work
    mesh = unwrap(build, name, resolution, work)
    for samples in args.samples:
        for supersample in args.supersample:
            for early_exit in (True, False):
                out = work / f"curve_ours_s{samples}_k{supersample}_{'ee' if early_exit else 'full'}.exr"
                seconds = bake_ours(build, mesh, resolution, samples, supersample, early_exit, args.threads, out)
                rmse, rmse_transition = error(build, name, mesh, out, args.reference_samples, args.threads)
                yield {"baker": "ours", "samples": samples, "supersample": supersample, "early_exit": int(early_exit),
                       "seconds": seconds, "process_seconds": seconds, "rmse": rmse,
                       "rmse_transition": rmse_transition, "load_1min": os.getloadavg()[0]}
        out = work / f"curve_blender_s{samples}.exr"
        seconds, process_seconds = bake_blender(mesh, resolution, samples, args.threads, out)
        rmse, rmse_transition = error(build, name, mesh, out, args.reference_samples, args.threads)
        yield {"baker": "cycles", "samples": samples, "supersample": 1, "early_exit": 0, "seconds": seconds,
               "process_seconds": process_seconds, "rmse": rmse, "rmse_transition": rmse_transition,
               "load_1min": os.getloadavg()[0]}


def series(rows):
    """(label, style, rows by samples) for each curve of the plot."""
    for supersample in sorted({r["supersample"] for r in rows if r["baker"] == "ours"}):
        for early_exit, style in ((1, "o-"), (0, "s--")):
            label = f"ours, K = {supersample}, early exit {'on' if early_exit else 'off'}"
            yield label, style, [r for r in rows if r["baker"] == "ours" and r["supersample"] == supersample
                                 and r["early_exit"] == early_exit]
    yield "Cycles 3.4 (bake call)", "k^-", [r for r in rows if r["baker"] == "cycles"]


def plot(rows, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, key, what in ((axes[0], "rmse", "overall"), (axes[1], "rmse_transition", "at transitions")):
        for label, style, curve in series(rows):
            ax.plot([r["seconds"] for r in curve], [r[key] for r in curve], style, label=label)
            for r in curve:
                ax.annotate(str(r["samples"]), (r["seconds"], r[key]), fontsize=7, textcoords="offset points",
                            xytext=(3, 3))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("bake time, s (ours: the bake process with --margin; Cycles: its bake call)")
        ax.set_ylabel(f"RMSE {what}, lx")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def curve_table(rows, threads, started):
    lines = ["| baker | samples | K | early exit | time (s) | RMSE lx | transitions RMSE lx | load (1 min) |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        early_exit = ("on" if r["early_exit"] else "off") if r["baker"] == "ours" else "–"
        lines.append(f"| {r['baker']} | {r['samples']} | {r['supersample']} | {early_exit} | {r['seconds']:.2f} | "
                     f"{r['rmse']:.4f} | {r['rmse_transition']:.4f} | {r['load_1min']:.1f} |")
    lines += ["", f"{threads} threads each; {os.cpu_count()} CPUs; started {started}, finished {now()}, "
                  f"load average {load()} at the end."]
    return "\n".join(lines)


def run_curve(build, args):
    started = f"{now()} (load {load()})"
    rows = []
    for row in curve_rows(build, args):
        rows.append(row)
        print(row, flush=True)
    args.results.mkdir(parents=True, exist_ok=True)
    with open(args.results / "bake_time_error.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=CURVE_FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    title = (f"{args.scenes[0]}, {args.resolutions[0]}², {args.threads} threads, "
             f"{os.cpu_count()} shared CPUs, {now()}, load {load()}")
    plot(rows, args.results / "bake_time_error.png", title)
    text = curve_table(rows, args.threads, started)
    write_between(args.out, "<!-- bake-curve:begin -->", "<!-- bake-curve:end -->", text)
    print(text)


DEFAULTS = {"table": {"scenes": ["hard_shadow", "soft_shadow"], "resolutions": [512, 1024], "samples": [64],
                      "out": ROOT / "docs" / "bake.md"},
            "curve": {"scenes": ["soft_shadow"], "resolutions": [512], "samples": [1, 4, 16, 64, 256],
                      "out": ROOT / "docs" / "benchmarks.md"}}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build", type=pathlib.Path)
    parser.add_argument("mode", nargs="?", choices=sorted(DEFAULTS), default="table")
    parser.add_argument("--scenes", nargs="+")
    parser.add_argument("--resolutions", nargs="+", type=int)
    parser.add_argument("--samples", nargs="+", type=int)
    parser.add_argument("--supersample", nargs="+", type=int, default=[1, 2], help="curve: K values")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--reference-samples", type=int, default=1024)
    parser.add_argument("--work", type=pathlib.Path, default=pathlib.Path("/tmp/blender_compare"))
    parser.add_argument("--out", type=pathlib.Path)
    parser.add_argument("--results", type=pathlib.Path, default=ROOT / "docs" / "benchmarks")
    args = parser.parse_args()
    for key, value in DEFAULTS[args.mode].items():
        if getattr(args, key) is None:
            setattr(args, key, value)
    args.work.mkdir(parents=True, exist_ok=True)
    (run_curve if args.mode == "curve" else run_table)(args.build.resolve(), args)


if __name__ == "__main__":
    sys.exit(main())
