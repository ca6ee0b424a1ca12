"""The baker's speed: bake time and rays per second against a bare Embree
loop replaying the same rays, 1 → 2 threads, the early exit's time and
error, what textured albedo costs the indirect bake, and what baking
through a warp costs on a real scene.

`bench_bake` (Google Benchmark, scripts/bench/bake/) bakes a floor (8 m,
4608 triangles) with three boxes, lit by a point light (hard shadows) or an
emissive quad (soft shadows), at 512² and 1024². The bare loop replays the
rays the same bake traced, logged once in Embree's layouts: one
rtcOccluded1 per shadow ray, or rtcOccluded1M streams of 64 as the baker
batches them. Every case runs --repetitions times in random order (baker
and bare loop interleaved, so both see the same load) and the tables take
the medians; all ratios come from one run. The albedo cases bake a 4 m
room's indirect light at 128² (64 paths, 2 bounces, 1 thread) whose walls
and floor carry a 1024² texture of random colours tiled 8×.

The warped bake times `bake` on living_room.glb at 1024² (the real
scene, 1 thread, direct light, 64 samples) plain and through the warp the
pipeline relaxes for it (its defaults: one pass, S = 2), the two
interleaved --repetitions times; `--baseline DIR` times another build's
`bake` (e.g. main's build/bin) in the same run, interleaved with this one,
and checks that both write the same bytes.
"""
import pathlib
import resource
import statistics
import subprocess
import time

import benchlib
from benchlib import markdown_table, met, span

TITLE = "bake: rays per second against bare Embree, threads, early exit, albedo"

SCENE = {"0": "hard (point light)", "1": "soft (area light)"}
VALIDITY = {"0": "every ray", "1": "skips (default)"}


WARPED_SCENE = benchlib.SCENES / "real" / "living_room.glb"


def add_arguments(parser):
    parser.add_argument("--repetitions", type=int, help="runs of every case (default 5, --quick 1)")
    parser.add_argument("--baseline", type=pathlib.Path, metavar="DIR",
                        help="another build's tools (e.g. main's build/bin): its warped bake timed beside this one")
    parser.add_argument("--warped-only", action="store_true", help="only the warped bake")


def cases(data):
    """The median row of each case by its arguments, e.g. ('BM_Bake', '1', '512', '2', '1')."""
    rows = {}
    for name, b in benchlib.medians(data).items():
        key = tuple(p for p in name.split("/") if ":" not in p and p not in ("real_time", "process_time"))
        rows[key] = b
    return rows


def cpu_rate(b):
    """Millions of rays per CPU second."""
    return b["rays"] / b["cpu_time"] / 1e3 if b else float("nan")


def wall_rate(b):
    return b["rays"] / b["real_time"] / 1e3 if b else float("nan")


def rays_table(rows):
    body = []
    for s in SCENE:
        for res in ("512", "1024"):
            for v in VALIDITY:
                for th in ("1", "2"):
                    b = rows.get(("BM_Bake", s, res, th, v))
                    if not b:
                        continue
                    cells = [SCENE[s], f"{res}²", VALIDITY[v], th, f"{b['real_time']:.0f}", f"{b['cpu_time']:.0f}",
                             f"{b['rays']:.3g}", f"{b.get('validity_rays', float('nan')):.3g}",
                             f"{wall_rate(b):.2f}", f"{cpu_rate(b):.2f}"]
                    if th == "2":
                        bare = [rows.get(("BM_Bare", s, res, "2", m, v)) for m in ("0", "1")]
                        bare_cpu = [cpu_rate(x) for x in bare]
                        cells += [f"{bare_cpu[0]:.2f}", f"{bare_cpu[1]:.2f}", f"{cpu_rate(b) / max(bare_cpu):.0%}",
                                  f"{wall_rate(b) / max(wall_rate(x) for x in bare):.0%}"]
                    else:
                        cells += [""] * 4
                    body.append(cells)
    return markdown_table(["scene", "texels", "validity test", "threads", "wall ms", "CPU ms", "rays",
                           "of which validity", "Mrays/s wall", "Mrays/CPU-s", "bare 1-ray Mrays/CPU-s",
                           "bare stream Mrays/CPU-s", "baker / best bare (CPU)", "(wall)"], body)


def threads_table(rows):
    body = []
    for s in SCENE:
        for res in ("512", "1024"):
            for v in VALIDITY:
                t1, t2 = rows.get(("BM_Bake", s, res, "1", v)), rows.get(("BM_Bake", s, res, "2", v))
                b1, b2 = rows.get(("BM_Bare", s, res, "1", "1", v)), rows.get(("BM_Bare", s, res, "2", "1", v))
                if not (t1 and t2):
                    continue
                bare = [f"{b1['real_time'] / b2['real_time']:.2f}×", f"{b1['cpu_time'] / b2['cpu_time']:.2f}"] \
                    if b1 and b2 else ["", ""]
                body.append([SCENE[s], f"{res}²", VALIDITY[v], f"{t1['real_time'] / t2['real_time']:.2f}×",
                             f"{t1['cpu_time'] / t2['cpu_time']:.2f}"] + bare)
    return markdown_table(["scene", "texels", "validity test", "1 → 2 threads, wall",
                           "CPU(1) / CPU(2) (1: no threading overhead)", "bare stream loop 1 → 2 threads, wall",
                           "bare CPU(1) / CPU(2)"], body)


def early_exit_table(rows):
    body = []
    for arg, label in (("1", "on (the first kEarlyExitSamples samples decide)"), ("0", "off")):
        b = rows.get(("BM_EarlyExit", arg))
        if b:
            body.append([label, f"{b['real_time']:.0f}", f"{b['rays']:.3g}", f"{b['penumbra_points']:.0f}",
                         f"{b['rms_error_of_peak']:.2e}"])
    return markdown_table(["early exit (soft shadows, 256²)", "time ms", "rays", "penumbra points",
                           "RMS error / peak, against 1024 samples"], body)


def albedo_table(rows):
    labels = {"0": "the factor alone (the texture's mean in it)",
              "2": "the texture box-filtered to 128² (Textures::Coarse, what bake uses)",
              "1": "the texture at 1024²"}
    body = []
    for arg in ("0", "2", "1"):
        b = rows.get(("BM_AlbedoIndirect", arg))
        if b:
            body.append([labels[arg], f"{b['cpu_time']:.0f}", f"{b['rays'] / 1e6:.3g} M",
                         f"{b['cpu_time'] * 1e6 / b['rays']:.0f}"])
    lookups = [rows.get(("BM_AlbedoLookup", arg)) for arg in ("0", "1")]
    lookup = ("One lookup (`BM_AlbedoLookup`, hot caches): the factor " + f"{lookups[0]['cpu_time']:.1f} ns, "
              f"a 1024² texture {lookups[1]['cpu_time']:.1f} ns.") if all(lookups) else ""
    return markdown_table(["albedo at a hit", "CPU ms", "rays", "CPU per ray ns"], body) + "\n\n" + lookup


def summary(rows):
    """The soft and hard bakes at 2 threads: share of the bare loop with every validity ray traced, speed-up with
    the default validity test. The default skips the validity rays geometry decides (hard_shadow: all of them),
    so its rays per second measure the work around fewer rays, not how fast rays go."""
    shares, speedups = {}, []
    for s in SCENE:
        for res in ("512", "1024"):
            every = rows.get(("BM_Bake", s, res, "2", "0"))
            b, one = rows.get(("BM_Bake", s, res, "2", "1")), rows.get(("BM_Bake", s, res, "1", "1"))
            bare = [rows.get(("BM_Bare", s, res, "2", m, "0")) for m in ("0", "1")]
            if every and all(bare):
                shares.setdefault(s, []).append(cpu_rate(every) / max(cpu_rate(x) for x in bare))
            if b and one:
                speedups.append(one["real_time"] / b["real_time"])
    out = [[f"{SCENE[s]}: rays per CPU second with every validity ray traced, share of the best bare loop",
            span([100 * x for x in v], 2, " %"), "≥ 70 %", met(min(v) >= 0.7)] for s, v in shares.items()]
    if speedups:
        out.append(["1 → 2 threads, wall", span(speedups), "≥ 1.8×",
                    met(min(speedups) >= 1.8)])
    return out


def timed_bake(program, atlas, out, warp=None):
    """(CPU s, wall s) of one `bake` of `atlas` at 1 thread into `out`, through `warp` when given. argv[0] is
    `bake` whichever build runs, so that equal lightmaps are equal files."""
    command = ["bake", atlas, "-o", out, "--threads", "1", "--quiet"] + (["--warp", warp] if warp else [])
    before, started = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
    done = subprocess.run([str(c) for c in command], executable=str(program), capture_output=True, text=True)
    wall, after = time.perf_counter() - started, resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise benchlib.ToolFailure(benchlib.first_error_line(done.stderr, f"bake exited with {done.returncode}"))
    return after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime, wall


def warped_bake(ctx, builds, repetitions):
    """Per build (label → bin folder): median CPU and wall s of the plain and the warped bake, and whether its
    lightmaps are the first build's bytes."""
    resolution = 256 if ctx.quick else 1024
    pipeline = benchlib.Pipeline(ctx, WARPED_SCENE, ctx.work / f"warped-{resolution}", resolution)
    stop = pipeline.make(pipeline.warp(1).name)
    if stop:
        raise benchlib.ToolFailure(f"living_room at {resolution}²: {stop}")
    atlas, warp = pipeline.mesh(0), pipeline.warp(1)
    times = {(label, mode): [] for label in builds for mode in ("plain", "warped")}
    for _ in range(repetitions):
        for label, folder in builds.items():
            for mode in ("plain", "warped"):
                out = ctx.work / f"warped-{resolution}-{label}-{mode}.exr"
                times[(label, mode)].append(timed_bake(folder / "bake", atlas, out, warp if mode == "warped" else None))
    first = next(iter(builds))
    rows = {}
    for label in builds:
        same = all((ctx.work / f"warped-{resolution}-{label}-{m}.exr").read_bytes() ==
                   (ctx.work / f"warped-{resolution}-{first}-{m}.exr").read_bytes() for m in ("plain", "warped"))
        rows[label] = {mode: [statistics.median(t[k] for t in times[(label, mode)]) for k in (0, 1)]
                       for mode in ("plain", "warped")} | {"same": same}
    return resolution, rows


def warped_table(resolution, rows):
    body = [[label, f"{r['plain'][0]:.3f}", f"{r['warped'][0]:.3f}", f"{r['warped'][0] / r['plain'][0]:.2f}×",
             f"{r['plain'][1]:.3f}", f"{r['warped'][1]:.3f}", "yes" if r["same"] else "no"]
            for label, r in rows.items()]
    return markdown_table([f"bake, living_room {resolution}², 1 thread", "plain CPU s", "warped CPU s",
                           "warped / plain (CPU)", "plain wall s", "warped wall s",
                           "same bytes as the first row"], body)


def warped_summary(resolution, rows):
    def ratio(r):
        return f"{r['warped'][0] / r['plain'][0]:.2f}×"

    this = rows["this build"]
    figure = ratio(this) + (f" (baseline build {ratio(rows['baseline'])})" if "baseline" in rows else "")
    out = [[f"living_room {resolution}², S = {benchlib.DEFAULT_CELL}: bake --warp over the plain bake, CPU, 1 thread",
            figure, "", "–"]]
    if "baseline" in rows:
        out.append(["the same lightmap bytes as the baseline build (plain and warped)", "yes" if this["same"] else "no",
                    "yes", met(this["same"])])
    return out


def run(ctx, options):
    repetitions = options.repetitions or (1 if ctx.quick else 5)
    builds = ({"baseline": options.baseline.resolve()} if options.baseline else {}) | {"this build": ctx.bin}
    resolution, warped = warped_bake(ctx, builds, repetitions)
    warped_section = ["## Warped bake", f"Medians of {repetitions} runs, interleaved.", warped_table(resolution, warped)]
    if options.warped_only:
        return warped_summary(resolution, warped), "\n\n".join(
            [__doc__.split("\n\n")[-1].strip()] + warped_section) + "\n"
    flags = [f"--benchmark_repetitions={repetitions}", "--benchmark_enable_random_interleaving=true"]
    bake = cases(benchlib.google_benchmark(ctx.tool("bench_bake"), "--benchmark_filter=^BM_(Bake|Bare|EarlyExit)",
                                           *flags))
    albedo = cases(benchlib.google_benchmark(ctx.tool("bench_bake"), "--benchmark_filter=^BM_Albedo", *flags))
    return summary(bake) + warped_summary(resolution, warped), "\n\n".join([
        __doc__.split("\n\n", 1)[1].strip(), f"Medians of {repetitions} runs of each case.",
        "## Rays per second against the bare Embree loop", rays_table(bake),
        "## 1 → 2 threads", threads_table(bake),
        "## Early exit", early_exit_table(bake),
        "## Albedo in the indirect bake", albedo_table(albedo)] + warped_section) + "\n"
