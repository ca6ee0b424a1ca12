#!/usr/bin/python3
"""Standard against adaptive lightmaps at the same texel budget (issue 8), and pictures of every scene (issue 7).

From the top of the repository, after scripts/setup (plots need Debian's
python3-matplotlib: `apt-get install python3-matplotlib`; without it the
CSVs are still written):

  scripts/bench/evaluate/pipeline_bench.py

is the whole benchmark; it means

  scripts/bench/evaluate/pipeline_bench.py --bin build/bin --work build/bench/pipeline \
      --results docs/benchmarks --images docs/images \
      --scenes hard_shadow,soft_shadow,small_occluders,demo \
      --runs 256:3,512:2,hard_shadow@1024:1 \
      --sweep 128,192,256,384,512,768,1024,1536,2048,hard_shadow@3072,hard_shadow@4096,demo@3072,demo@4096 \
      --pictures all --picture-resolution 256 --points 40000 --samples 64 --reference-samples 64

and takes about 70 min from scratch on the shared 2-core machine at load
5-12, most of it in relax: per scene at 256^2 with K = 3, 2.5-4.5 min; at
512^2 with K = 2, about 8 min; hard_shadow at 1024^2 with K = 1, 13 min; the
standard sweep 6 min (docs/benchmarks.md has the time of every stage).
The soft-shadow sweep above the noise floor is the same script on one scene
with its own --work and --results:

  scripts/bench/evaluate/pipeline_bench.py --scenes soft_shadow --samples 1024 --reference-samples 1024 \
      --runs 256:2,512:1 --sweep 128,192,256,384,512,768,1024,1536,2048 --pictures= \
      --work build/bench/soft-s1024 --results docs/benchmarks/soft_shadow_1024spp

Experiments, each one CSV in --results:
- standard_vs_adaptive.csv: per scene and [SCENE@]RES:K of --runs, the standard
  layout (unwrap -> bake) and the adaptive one after k = 1..K passes
  (... -> wavelet -> relax -> remap -> bake), same RES x RES texels; error
  overall and at transitions, texel density, ratios to the standard layout,
  and the pipeline's run time up to that lightmap. stage_times.csv holds
  every stage's time and peak memory.
- standard_sweep.csv and equal_error.csv: the standard layout at every
  --sweep resolution, and the texel count at which its error (at transitions,
  and overall) equals each adaptive result's, as a ratio to the adaptive
  texel count: interpolated log-log between the sweep points that bracket
  it, and from a power-law fit over the whole sweep. --sweep-from takes the
  sweep from an earlier run's standard_sweep.csv instead (new adaptive runs
  against the old standard layouts, which are the same when only relax,
  remap or the wavelet options changed).
- scenes.csv: every --pictures scene at --picture-resolution after one
  pass, with its side-by-side picture copied to --images as
  SCENE-compare.png (scripts/pictures; the texel grid is in --work's
  SCENE-RES/texels.png).
Plots in --results: error_vs_texels.png, error_vs_time.png; summary.md holds
every table in markdown; machine.txt the date, CPU and load. Only the
experiments that ran are written, so a partial run (--pictures= or --runs=)
keeps the other CSVs.

Every lightmap comes from scripts/lightmap.mk (EFFECTS=direct, pipeline
defaults) in --work/SCENE-RES and is scored after compose's gutter fill, in
float (--work/SCENE-RES/filledK.exr), so that points at chart borders do not
blend in the raw bake's empty gutter. make is incremental: a rerun redoes only
the stages whose inputs or tool changed (after a rebuilt relax: relax and
everything after it) and reuses the other stages' recorded times; --fresh
starts over. A stage that fails is recorded with its one-line error and the
run goes on. Times come from one run on a shared machine: compare ratios.
"""
import argparse
import csv
import json
import math
import os
import pathlib
import platform
import shutil
import subprocess
import sys
import time

# What fitted in one session on the shared 2-core machine (relax takes 0.5-2.5 min per pass at 256², 13 min at 1024²).
DEFAULT_RUNS = "256:3,512:2,hard_shadow@1024:1"
# Beyond 1024² so that the adaptive errors are bracketed; K >= 2 on hard_shadow and the demo needs 4096².
DEFAULT_SWEEP = "128,192,256,384,512,768,1024,1536,2048,hard_shadow@3072,hard_shadow@4096,demo@3072,demo@4096"
ROOT = pathlib.Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "scripts"))
import report  # noqa: E402  (scripts/report.py: how the pipeline scores a bake)
MAKEFILE = ROOT / "scripts" / "lightmap.mk"
METRICS = ["rmse", "relative_rmse", "mean_abs", "p99", "rmse_transition", "mean_abs_transition", "p99_transition",
           "rmse_elsewhere",
           "transition_points", "density_transition", "density_elsewhere",
           "density_ratio_transition", "density_ratio_elsewhere", "rmse_ratio_transition", "rmse_ratio_all"]
RUN_FIELDS = ["scene", "resolution", "texels", "method", "passes", "status", "seconds", "cpu_seconds"] + METRICS
SWEEP_FIELDS = ["scene", "resolution", "texels", "status", "seconds", "cpu_seconds", "rmse", "rmse_transition",
                "mean_abs", "mean_abs_transition", "p99_transition", "density_transition"]
EQUAL_FIELDS = ["scene", "resolution", "passes", "metric", "adaptive_rmse", "standard_texels_for_equal_error",
                "texel_ratio", "note", "fit_exponent", "fit_texels", "fit_ratio"]
STAGE_FIELDS = ["scene", "resolution", "stage", "seconds", "cpu_seconds", "peak_rss_kib"]
SCENE_FIELDS = ["scene", "resolution", "status", "transition_points", "density_standard_transition",
                "density_adaptive_transition", "density_ratio_transition", "density_ratio_elsewhere",
                "rmse_ratio_transition", "rmse_ratio_all"]


class Pipeline:
    """One scene at one resolution: a folder of scripts/lightmap.mk outputs."""

    def __init__(self, args, scene, resolution):
        self.args, self.scene, self.resolution = args, scene, resolution
        self.scene_path = ROOT / "scenes" / f"{scene}.gltf"
        self.out = args.work / f"{scene}-{resolution}"

    def layout(self, k):
        return self.out / ("atlas.gltf" if k == 0 else f"adaptive{'' if k == 1 else k}.gltf")

    def lightmap(self, k):
        return self.out / f"pass{k}.exr"

    def make(self, passes, target):
        """Builds OUT/target with PASSES=passes; returns None or the failed stage's one-line error."""
        done = subprocess.run(["make", "--no-print-directory", "-s", "-f", str(MAKEFILE),
                               f"SCENE={self.scene_path}", f"OUT={self.out}", f"BIN={self.args.bin}",
                               f"RESOLUTION={self.resolution}", f"PASSES={max(passes, 1)}", "EFFECTS=direct",
                               f"SAMPLES={self.args.samples}",
                               str(self.out / target)], capture_output=True, text=True)
        if done.returncode == 0:
            return None
        lines = [l for l in done.stderr.splitlines() if l.strip() and not l.startswith("make")]
        return lines[-1] if lines else f"make exited with {done.returncode}"

    def stages(self):
        """The recorded stages by name (scripts/stage writes OUT/.stages/NAME.json)."""
        folder = self.out / ".stages"
        return {p.stem: json.loads(p.read_text()) for p in folder.glob("*.json")} if folder.is_dir() else {}

    def seconds_up_to(self, k, clock="seconds"):
        """Run time of the pipeline up to pass k's lightmap: unwrap, bake, then k times wavelet..bake.

        clock: "seconds" (wall) or "cpu_seconds" (user + system, all threads)."""
        names = ["unwrap", "bake-pass0"] + [f"{s}{j}" for j in range(1, k + 1)
                                              for s in ("wavelet", "relax", "remap", "bake-pass")]
        stages = self.stages()
        if not all(clock in stages.get(n, {}) for n in names):
            return None
        return round(sum(stages[n][clock] for n in names), 3)

    def filled(self, k):
        """Pass k's lightmap after compose's gutter fill, in float, scored as the pipeline's report does."""
        result = self.out / f"filled{k}.exr"
        if not is_fresh(result, [self.args.bin / "compose", self.lightmap(k)]):
            run_tool(report.gutter_fill_command(self.args.bin, self.lightmap(k), result))
        return result

    def evaluate(self, k):
        """evaluate's JSON for pass k's layout and filled lightmap, against the standard layout when k > 0."""
        result = self.out / f"evaluate{k}-{self.args.points}-r{self.args.reference_samples}.json"
        maps = [self.filled(k)] + ([self.filled(0)] if k > 0 else [])
        if not is_fresh(result, [self.args.bin / "evaluate", self.layout(k), self.layout(0)] + maps):
            command = [str(self.args.bin / "evaluate"), str(self.scene_path), str(self.layout(k)), str(maps[0]),
                       "--points", str(self.args.points), "--reference-samples", str(self.args.reference_samples),
                       "--json", str(result), "--quiet"]
            run_tool(command + (["--compare", str(self.layout(0)), str(maps[1])] if k > 0 else []))
        return json.loads(result.read_text())


def is_fresh(result, inputs):
    """True when `result` exists and is newer than every input."""
    return result.exists() and all(p.stat().st_mtime < result.stat().st_mtime for p in inputs)


def run_tool(command):
    """Runs one tool; raises RuntimeError with its last stderr line when it fails (warnings are ignored)."""
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines()
        raise RuntimeError(lines[-1] if lines else f"{pathlib.Path(command[0]).name} exited with {done.returncode}")


def metrics(doc):
    """The CSV's metric columns from one evaluate JSON (layout 0, and the comparison when present)."""
    layout, comparison = doc["layouts"][0], doc.get("comparison", {})
    return dict(rmse=layout["all"]["rmse"], relative_rmse=layout["all"]["relative_rmse"],
                mean_abs=layout["all"]["mean_abs"], p99=layout["all"]["p99"],
                rmse_transition=layout["transition"]["rmse"], mean_abs_transition=layout["transition"]["mean_abs"],
                p99_transition=layout["transition"]["p99"],
                rmse_elsewhere=layout["elsewhere"]["rmse"], transition_points=doc["transition_points"],
                density_transition=layout["texel_density"]["transition"],
                density_elsewhere=layout["texel_density"]["elsewhere"],
                **{key: comparison.get(key) for key in ("density_ratio_transition", "density_ratio_elsewhere",
                                                        "rmse_ratio_transition", "rmse_ratio_all")})


def scored_row(pipeline, k, failure):
    """One CSV row for pass k (0 = standard) of a pipeline whose make run ended with `failure` (or None)."""
    row = dict(scene=pipeline.scene, resolution=pipeline.resolution, texels=pipeline.resolution ** 2,
               method="standard" if k == 0 else "adaptive", passes=k)
    if not pipeline.lightmap(k).exists():
        return dict(row, status="failed: " + (failure or "no lightmap"))
    try:
        row.update(metrics(pipeline.evaluate(k)))
    except RuntimeError as e:
        return dict(row, status="failed: " + str(e))
    return dict(row, status="ok", seconds=pipeline.seconds_up_to(k),
                cpu_seconds=pipeline.seconds_up_to(k, "cpu_seconds"))


def run_adaptive(pipeline, passes):
    """Rows for the standard layout and passes 1..K of one scene and resolution, and its stage rows."""
    start = time.perf_counter()
    failure = pipeline.make(passes, f"pass{passes}.exr")
    log(f"{pipeline.scene} {pipeline.resolution}^2 K={passes}: {time.perf_counter() - start:.0f} s, "
        f"{failure or 'ok'}")
    rows = [scored_row(pipeline, k, failure) for k in range(passes + 1)]
    # Records of stages run before scripts/stage recorded CPU time have none.
    stages = [dict(scene=pipeline.scene, resolution=pipeline.resolution, stage=name, seconds=s["seconds"],
                   cpu_seconds=s.get("cpu_seconds"), peak_rss_kib=s["peak_rss_kib"])
              for name, s in sorted(pipeline.stages().items())]
    return rows, stages


def run_standard(pipeline):
    start = time.perf_counter()
    failure = pipeline.make(0, "pass0.exr")
    log(f"{pipeline.scene} {pipeline.resolution}^2 standard: {time.perf_counter() - start:.0f} s, "
        f"{failure or 'ok'}")
    return scored_row(pipeline, 0, failure)


def read_sweep(path, scenes):
    """The standard sweep rows of an earlier run's standard_sweep.csv, for the given scenes."""
    numeric = {"resolution": int, "texels": int}
    rows = []
    for row in csv.DictReader(open(path)):
        if row["scene"] in scenes:
            rows.append({k: numeric.get(k, float)(v) if v and k not in ("scene", "status") else v or None
                         for k, v in row.items()})
    return rows


def equal_error_texels(sweep, target):
    """Fewest texels at which the standard layout's error reaches `target`, log-log between sweep points.

    sweep: (texels, rmse) sorted by texels. Returns (texels or None, note)."""
    if sweep and sweep[0][1] <= target:
        return None, f"standard error is below it already at {sweep[0][0]} texels"
    rises = []
    for (t0, e0), (t1, e1) in zip(sweep, sweep[1:]):
        if e1 <= target < e0:
            s = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            # Error that grows with texels means noise, not resolution, sets it: the crossing is unreliable.
            note = f"unreliable: standard error rises from {', '.join(rises)} texels" if rises else ""
            return math.exp(math.log(t0) + s * (math.log(t1) - math.log(t0))), note
        if e1 > e0:
            rises.append(f"{t0} to {t1}")
    return None, f"standard error stays above it up to {sweep[-1][0]} texels" if sweep else "no sweep"


def power_law_texels(sweep, target):
    """Texels at which a least-squares fit rmse = c * texels^b over the whole sweep reaches `target`.

    Steadier than interpolating between neighbours where the standard error is bumpy (the chart borders'
    alignment with the shadows changes with the resolution). Returns (texels or None, b or None)."""
    if len(sweep) < 2:
        return None, None
    xs, ys = [math.log(t) for t, _ in sweep], [math.log(e) for _, e in sweep]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    if b >= 0:
        return None, b
    return math.exp(mx + (math.log(target) - my) / b), b


def equal_error_rows(run_rows, sweep_rows):
    rows = []
    for row in run_rows:
        if row["method"] != "adaptive" or row["status"] != "ok":
            continue
        for metric in ("rmse_transition", "rmse"):
            sweep = sorted((r["texels"], r[metric]) for r in sweep_rows
                           if r["scene"] == row["scene"] and r["status"] == "ok" and r.get(metric))
            if not row.get(metric):
                continue
            texels, note = equal_error_texels(sweep, row[metric])
            fit, exponent = power_law_texels(sweep, row[metric])
            if fit and fit > sweep[-1][0]:
                note = "; ".join(filter(None, [note, "fit extrapolated beyond the sweep"]))
            rows.append(dict(scene=row["scene"], resolution=row["resolution"], passes=row["passes"],
                             metric=metric, adaptive_rmse=row[metric],
                             standard_texels_for_equal_error=round(texels) if texels else "",
                             texel_ratio=round(texels / row["texels"], 3) if texels else "", note=note,
                             fit_exponent=round(exponent, 3) if exponent is not None else "",
                             fit_texels=round(fit) if fit else "",
                             fit_ratio=round(fit / row["texels"], 3) if fit else ""))
    return rows


def picture_row(pipeline, images):
    """One pass on a scene: its densities, and its standard/adaptive picture copied to `images`."""
    failure = pipeline.make(1, "pictures.stamp")
    log(f"{pipeline.scene} {pipeline.resolution}^2 pictures: {failure or 'ok'}")
    row = dict(scene=pipeline.scene, resolution=pipeline.resolution)
    if failure:
        return dict(row, status="failed: " + failure)
    shutil.copyfile(pipeline.out / "compare.png", images / f"{pipeline.scene}-compare.png")
    scored = scored_row(pipeline, 1, None)
    standard = scored_row(pipeline, 0, None)
    return dict(row, status=scored["status"], transition_points=scored.get("transition_points"),
                density_standard_transition=standard.get("density_transition"),
                density_adaptive_transition=scored.get("density_transition"),
                **{key: scored.get(key) for key in ("density_ratio_transition", "density_ratio_elsewhere",
                                                    "rmse_ratio_transition", "rmse_ratio_all")})


def plot(results, run_rows, sweep_rows):
    """error_vs_texels.png and error_vs_time.png, one panel per scene; skipped without matplotlib."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("no plots: matplotlib is missing (apt-get install python3-matplotlib)")
        return
    scenes = sorted({r["scene"] for r in run_rows + sweep_rows})
    if not scenes:
        return
    for x_key, x_label, name in (("texels", "texels", "error_vs_texels.png"),
                                 ("seconds", "pipeline run time, s (one run, shared machine)", "error_vs_time.png")):
        fig, axes = plt.subplots(1, len(scenes), figsize=(4.2 * len(scenes), 3.8), squeeze=False)
        for ax, scene in zip(axes[0], scenes):
            ok = lambda r: r["scene"] == scene and r["status"] == "ok" and r.get(x_key) and r.get("rmse_transition")
            sweep = sorted((r for r in sweep_rows if ok(r)), key=lambda r: r["texels"])
            ax.plot([r[x_key] for r in sweep], [r["rmse_transition"] for r in sweep], "o-", color="0.4",
                    label="standard, at transitions")
            ax.plot([r[x_key] for r in sweep], [r["rmse"] for r in sweep], "o--", color="0.7",
                    label="standard, overall")
            for res in sorted({r["resolution"] for r in run_rows if r["scene"] == scene}):
                # From the standard layout at this budget (K = 0) through the passes.
                passes = sorted((r for r in run_rows if ok(r) and r["resolution"] == res), key=lambda r: r["passes"])
                if not passes:
                    continue
                line, = ax.plot([r[x_key] for r in passes], [r["rmse_transition"] for r in passes], "s-",
                                label=f"{res}², K = 0..{passes[-1]['passes']}, at transitions")
                ax.plot([r[x_key] for r in passes], [r["rmse"] for r in passes], "s:", color=line.get_color(),
                        label=f"{res}², K = 0..{passes[-1]['passes']}, overall")
                for r in passes[1:]:
                    ax.annotate(f"K={r['passes']}", (r[x_key], r["rmse_transition"]), fontsize=7,
                                textcoords="offset points", xytext=(4, 4))
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_title(scene)
            ax.set_xlabel(x_label)
            ax.set_ylabel("RMSE, lx")
            ax.grid(True, which="both", alpha=0.3)
        axes[0][0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(results / name, dpi=90)
        plt.close(fig)


def number(value, digits=3, suffix=""):
    return "–" if value in (None, "") else f"{value:.{digits}g}{suffix}"


def markdown_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return "\n".join(lines + ["| " + " | ".join(map(str, row)) + " |" for row in rows])


def stage_table(stage_rows, clock="seconds"):
    """One row per scene and resolution: `clock` seconds per stage, passes 1, 2, ... joined by ' / '."""
    table = []
    for key in dict.fromkeys((r["scene"], r["resolution"]) for r in stage_rows):
        stages = {r["stage"]: r for r in stage_rows if (r["scene"], r["resolution"]) == key}
        seconds = lambda name: number(stages[name].get(clock), 3) if name in stages else "–"
        passes = sorted(int(n[len("relax"):]) for n in stages if n.startswith("relax"))
        per_pass = lambda stage: " / ".join(seconds(f"{stage}{k}") for k in passes)
        table.append([key[0], f"{key[1]}²", seconds("unwrap"), seconds("bake-pass0"), per_pass("wavelet"),
                      per_pass("relax"), per_pass("remap"), per_pass("bake-pass"),
                      number(max(r["peak_rss_kib"] for r in stages.values()) / 1024, 3)])
    return table


def sweep_table(sweep_rows):
    """Header and rows: one row per scene, the standard layout's RMSE at transitions / overall per resolution."""
    resolutions = sorted({r["resolution"] for r in sweep_rows})
    rows = []
    for scene in dict.fromkeys(r["scene"] for r in sweep_rows):
        by_res = {r["resolution"]: r for r in sweep_rows if r["scene"] == scene}
        rows.append([scene] + [f"{number(by_res[res].get('rmse_transition'))} / {number(by_res[res].get('rmse'))}"
                               if res in by_res else "–" for res in resolutions])
    return ["standard RMSE lx, at transitions / overall"] + [f"{res}²" for res in resolutions], rows


def summary(run_rows, sweep_rows, equal_rows, scene_rows, stage_rows):
    """The results as markdown tables (summary.md), to paste into docs/benchmarks.md."""
    runs = markdown_table(
        ["scene", "texels", "K", "run time s", "CPU s", "RMSE at transitions lx (× standard)", "RMSE overall lx (×)",
         "texels/m² at transitions (×)", "status"],
        [[r["scene"], f"{r['resolution']}²", r["passes"], number(r.get("seconds"), 4), number(r.get("cpu_seconds"), 4),
          f"{number(r.get('rmse_transition'))} ({number(r.get('rmse_ratio_transition'))})",
          f"{number(r.get('rmse'))} ({number(r.get('rmse_ratio_all'))})",
          f"{number(r.get('density_transition'), 4)} ({number(r.get('density_ratio_transition'))})",
          r["status"]] for r in run_rows])
    equal = markdown_table(
        ["scene", "adaptive", "K", "error measure", "adaptive RMSE lx", "standard texels for it", "ratio",
         "ratio by power-law fit (exponent)", "note"],
        [[r["scene"], f"{r['resolution']}²", r["passes"], r["metric"], number(r["adaptive_rmse"]),
          r["standard_texels_for_equal_error"] or "–", number(r["texel_ratio"] or None, 3, "×"),
          f"{number(r['fit_ratio'] or None, 3, '×')} ({number(r['fit_exponent'] or None)})",
          r["note"]] for r in equal_rows])
    scenes = markdown_table(
        ["scene", "transition points", "texels/m² at transitions, standard → adaptive", "elsewhere ×",
         "RMSE at transitions ×", "RMSE overall ×", "status"],
        [[r["scene"], r.get("transition_points", "–"),
          f"{number(r.get('density_standard_transition'), 4)} → {number(r.get('density_adaptive_transition'), 4)}"
          f" ({number(r.get('density_ratio_transition'))}×)", number(r.get("density_ratio_elsewhere")),
          number(r.get("rmse_ratio_transition")), number(r.get("rmse_ratio_all")), r["status"]]
         for r in scene_rows])
    stage_header = ["scene", "texels", "unwrap", "bake", "wavelet", "relax", "remap", "bake again", "peak MiB"]
    stages, cpu = (markdown_table(stage_header, stage_table(stage_rows, clock)) for clock in ("seconds", "cpu_seconds"))
    sections = [("## Standard against adaptive", runs, run_rows),
                ("## Standard sweep", markdown_table(*sweep_table(sweep_rows)), sweep_rows),
                ("## Texels for equal error", equal, equal_rows), ("## Every scene, one pass", scenes, scene_rows),
                ("## Wall seconds per stage (pass 1 / 2 / 3)", stages, stage_rows),
                ("## CPU seconds per stage (pass 1 / 2 / 3)", cpu, stage_rows)]
    return "\n\n".join(part for title, table, rows in sections if rows for part in (title, table)) + "\n"


def write_csv(path, fields, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: "" if row.get(k) is None else row[k] for k in fields})
    log(f"wrote {path}")


def machine():
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    load = open("/proc/loadavg").read().split()[:3]
    return f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; {cpu}; {os.cpu_count()} cores; " \
           f"{platform.platform()}; load average {' '.join(load)}"


def log(message):
    print(message, file=sys.stderr, flush=True)


def parse_run(text):
    """'[SCENE@]RES:K' -> (SCENE or None, RES, K)."""
    scene, _, run = text.rpartition("@")
    res, passes = map(int, run.split(":"))
    return scene or None, res, passes


def parse_sweep(text):
    """'[SCENE@]RES' -> (SCENE or None, RES)."""
    scene, _, res = text.rpartition("@")
    return scene or None, int(res)


def sweep_of(sweep, scene):
    """The --sweep resolutions that apply to one scene."""
    return [res for only, res in sweep if only in (None, scene)]


def runs_of(runs, scene):
    """(RES, K) of the runs that apply to one scene."""
    return [(res, passes) for only, res, passes in runs if only in (None, scene)]


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bin", type=pathlib.Path, default=ROOT / "build" / "bin", help="folder of the built tools")
    p.add_argument("--work", type=pathlib.Path, default=ROOT / "build" / "bench" / "pipeline",
                   help="folder of the pipeline runs")
    p.add_argument("--results", type=pathlib.Path, default=ROOT / "docs" / "benchmarks", help="CSVs and plots")
    p.add_argument("--images", type=pathlib.Path, default=ROOT / "docs" / "images", help="pictures per scene")
    p.add_argument("--scenes", default="hard_shadow,soft_shadow,small_occluders,demo")
    p.add_argument("--runs", default=DEFAULT_RUNS,
                   help="[SCENE@]RES:K, comma-separated: resolution and most passes, for every scene or one")
    p.add_argument("--sweep", default=DEFAULT_SWEEP,
                   help="[SCENE@]RES, comma-separated: standard layout resolutions, for every scene or one")
    p.add_argument("--sweep-from", type=pathlib.Path,
                   help="standard_sweep.csv of an earlier run: its rows stand for --sweep (nothing is re-run)")
    p.add_argument("--pictures", default="all", help="scenes to picture, 'all' for scenes/*.gltf, '' for none")
    p.add_argument("--picture-resolution", type=int, default=256, help="resolution of the --pictures runs")
    p.add_argument("--points", type=int, default=40000, help="evaluate's surface points")
    p.add_argument("--reference-samples", type=int, default=64,
                   help="evaluate's shadow rays per emissive triangle per point")
    p.add_argument("--samples", type=int, default=64, help="bake's samples per texel (SAMPLES of lightmap.mk)")
    p.add_argument("--fresh", action="store_true", help="delete --work first")
    a = p.parse_args()
    a.bin, a.work = a.bin.resolve(), a.work.resolve()
    a.scenes = [s for s in a.scenes.split(",") if s]
    a.runs = [parse_run(r) for r in a.runs.split(",") if r]
    a.sweep = [parse_sweep(r) for r in a.sweep.split(",") if r]
    a.pictures = sorted(p.stem for p in (ROOT / "scenes").glob("*.gltf")) if a.pictures == "all" \
        else [s for s in a.pictures.split(",") if s]
    return a


def main():
    a = parse_args()
    if a.fresh and a.work.exists():
        shutil.rmtree(a.work)
    for folder in (a.work, a.results, a.images):
        folder.mkdir(parents=True, exist_ok=True)
    started = machine()
    run_rows, stage_rows = [], []
    for scene in a.scenes:
        for res, passes in runs_of(a.runs, scene):
            rows, stages = run_adaptive(Pipeline(a, scene, res), passes)
            run_rows += rows
            stage_rows += stages
    sweep_rows = read_sweep(a.sweep_from, a.scenes) if a.sweep_from else \
        [next(r for r in run_rows if r["scene"] == scene and r["resolution"] == res and r["passes"] == 0)
         if res in dict(runs_of(a.runs, scene)) else run_standard(Pipeline(a, scene, res))
         for scene in a.scenes for res in sweep_of(a.sweep, scene)]
    scene_rows = [picture_row(Pipeline(a, scene, a.picture_resolution), a.images) for scene in a.pictures]
    equal_rows = equal_error_rows(run_rows, sweep_rows)
    # Only the experiments that ran: a partial rerun (say --pictures '') keeps the other CSVs.
    for name, fields, rows in (("standard_vs_adaptive.csv", RUN_FIELDS, run_rows),
                               ("stage_times.csv", STAGE_FIELDS, stage_rows),
                               ("standard_sweep.csv", SWEEP_FIELDS, sweep_rows),
                               ("equal_error.csv", EQUAL_FIELDS, equal_rows),
                               ("scenes.csv", SCENE_FIELDS, scene_rows)):
        if rows:
            write_csv(a.results / name, fields, rows)
    plot(a.results, run_rows, sweep_rows)
    (a.results / "summary.md").write_text(summary(run_rows, sweep_rows, equal_rows, scene_rows, stage_rows))
    (a.results / "machine.txt").write_text(f"started: {started}\nfinished: {machine()}\n")
    log(f"wrote {a.results / 'machine.txt'}")


if __name__ == "__main__":
    main()
