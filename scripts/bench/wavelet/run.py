#!/usr/bin/python3
"""Benchmark of lm::wavelet against PyWavelets on one 4096² float32 image.

Writes the image (R of the synthetic lightmap of test_images.h is not
available from Python, so: a smooth HDR field with hard shadow edges and
noise, seeded), times pywt.dwt2 per filter and mode (single-threaded, as
PyWavelets is), runs bench_wavelet (Google Benchmark) on the same file at 1
and 2 threads, measures the peak memory of D4 with wavelet_memory, and prints
a Markdown table. Usage: run.py BUILD_DIR [--side N] [--repeats N]

Each of our cases runs --repeats times, the repetitions of all cases in a
random interleaving (so the 1- and 2-thread runs of a case see the same load
on a shared machine), and the median is reported, with the CPU time of the
whole process (user and system: page faults are system time).
"""
import argparse, json, os, subprocess, sys, tempfile, time

import numpy as np
import pywt

FILTERS = [("haar", "haar"), ("d4", "db2"), ("d12", "db6"), ("d16", "db8"), ("d20", "db10"),
           ("cdf53", "bior2.2"), ("cdf97", "bior4.4")]
MODES = ["periodization", "symmetric"]


class Times:
    """Median wall time, process CPU time (every thread) and the calling thread's
    CPU time of one case, in seconds."""

    def __init__(self, wall, user, system, caller):
        self.wall, self.user, self.system, self.caller = wall, user, system, caller

    def cpu(self):
        return self.user + self.system

    def cpu_text(self):
        return "%.3f + %.3f" % (self.user, self.system)

    def caller_share(self):
        """The calling thread's share of the CPU: 50 % on 2 threads when nothing
        is serial; a serial part s of the CPU time C raises it to (s + (C - s)/2)/C."""
        return 100.0 * self.caller / self.cpu()


def make_image(side):
    rng = np.random.default_rng(4096)
    y, x = np.mgrid[0:side, 0:side].astype(np.float32) / side
    e = 2000.0 / (1.0 + 20.0 * ((x - 0.4) ** 2 + (y - 0.5) ** 2))
    e = np.where((x > 0.6) & (y > 0.3), 0.05 * e, e)  # hard shadow
    e *= 1.0 + 0.02 * rng.standard_normal((side, side))
    return e.astype(np.float32)


def time_pywt(image, wavelet, mode, repeats):
    """Best wall and CPU time (PyWavelets runs on one thread) of pywt.dwt2."""
    wall, cpu = float("inf"), float("inf")
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        pywt.dwt2(image, wavelet, mode=mode)
        wall, cpu = min(wall, time.perf_counter() - w), min(cpu, time.process_time() - c)
    return wall, cpu


def load_text():
    return "%.1f / %.1f / %.1f" % os.getloadavg()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("build_dir")
    parser.add_argument("--side", type=int, default=4096)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    bin_dir = os.path.join(args.build_dir, "bin")
    image = make_image(args.side)
    load_before = load_text()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "image.f32")
        image.tofile(path)
        env = dict(os.environ, LM_BENCH_IMAGE=path, LM_BENCH_SIDE=str(args.side))
        ours = {}
        out = subprocess.run([os.path.join(bin_dir, "bench_wavelet"), "--benchmark_format=json",
                              "--benchmark_repetitions=%d" % args.repeats,
                              "--benchmark_enable_random_interleaving=true",
                              "--benchmark_report_aggregates_only=true"],
                             env=env, check=True, capture_output=True, text=True).stdout
        for b in json.loads(out)["benchmarks"]:
            if b.get("aggregate_name") != "median":
                continue
            key = (b["name"].split("/")[0].split("_", 1)[1], b["label"])
            ours[key] = Times(b["real_time"] / 1000.0, b["user_s"], b["system_s"], b["cpu_time"] / 1000.0)
        memory = []
        for what in ["bands-periodization", "bands-symmetric", "gradient"]:
            lines = subprocess.run([os.path.join(bin_dir, "wavelet_memory"), what], env=env, check=True,
                                   capture_output=True, text=True).stdout.splitlines()
            memory.append(json.loads(lines[-1]))
        # The whole tool: EXR read, gradient, EXR write (peak RSS by GNU time).
        exr = os.path.join(tmp, "lightmap.exr")
        subprocess.run([os.path.join(bin_dir, "wavelet_memory"), "write-exr", exr], env=env, check=True)
        tool = {}
        for label, extra in [("gradient (-o)", ["-o", os.path.join(tmp, "grad.exr")]),
                             ("bands (--bands)", ["--bands", os.path.join(tmp, "bands.exr")])]:
            err = subprocess.run(["/usr/bin/time", "-v", os.path.join(bin_dir, "wavelet"), exr, "-q"] + extra,
                                 check=True, capture_output=True, text=True).stderr
            for line in err.splitlines():
                if "Maximum resident set size" in line:
                    tool[label] = int(line.split(":")[1]) / 1024.0
    rows = []
    for name, pyname in FILTERS:
        for mode in MODES:
            rows.append((name, pyname, mode) + time_pywt(image, pyname, mode, args.repeats))
    print("Load average (1, 5, 15 min) %s before, %s after, on %d cores.\n" % (load_before, load_text(), os.cpu_count()))
    print("## dwt2, %d² float32, one level (ours: median of %d, interleaved; PyWavelets: best of %d)\n"
          % (args.side, args.repeats, args.repeats))
    print("Wall time; in brackets PyWavelets' CPU time and our process CPU time as user + system"
          " (the ratio in brackets is of CPU times).\n")
    print("The calling thread's share is of the 2-thread run's CPU time: 50 % when nothing is serial.\n")
    print("| filter | mode | pywt.dwt2 (s) | ours 1 thread (s) | pywt / ours | ours 2 threads (s) | calling thread's share"
          " | 2-thread speed-up |")
    print("|---|---|---|---|---|---|---|---|")
    for name, pyname, mode, p, pc in rows:
        one = ours[("Dwt2", "%s/%s/threads:1" % (name, mode))]
        two = ours[("Dwt2", "%s/%s/threads:2" % (name, mode))]
        print("| %s (%s) | %s | %.3f (%.3f) | %.3f (%s) | %.1f× (%.1f×) | %.3f (%s) | %.0f %% | %.2f× |" %
              (name, pyname, mode, p, pc, one.wall, one.cpu_text(), p / one.wall, pc / one.cpu(), two.wall,
               two.cpu_text(), two.caller_share(), one.wall / two.wall))
    print("\n## gradient (--relative, symmetric), %d² lightmap\n" % args.side)
    print("| filter | 1 thread (s) | 2 threads (s) | calling thread's share | speed-up |")
    print("|---|---|---|---|---|")
    for name, _ in FILTERS:
        one, two = ours[("Gradient", "%s/threads:1" % name)], ours[("Gradient", "%s/threads:2" % name)]
        print("| %s | %.3f (%s) | %.3f (%s) | %.0f %% | %.2f× |" % (name, one.wall, one.cpu_text(), two.wall,
                                                               two.cpu_text(), two.caller_share(), one.wall / two.wall))
    print("\n## peak memory of D4 (MiB)\n")
    print("| job | input | output | input + output | added by the transform | peak RSS |")
    print("|---|---|---|---|---|---|")
    for m in memory:
        print("| %s | %.0f | %.0f | %.0f | %.0f | %.0f |" % (m["what"], m["input_mib"], m["output_mib"],
                                                             m["input_mib"] + m["output_mib"], m["added_mib"], m["peak_mib"]))
    side_mib = args.side * args.side * 4 / 2 ** 20
    print("\nThe tool (`wavelet LM.exr`, RGBA float input of %.0f MiB; gradient output %.0f MiB, bands %.0f MiB):\n"
          % (4 * side_mib, 5 * side_mib, 3 * side_mib))
    print("| run | peak RSS (MiB) |")
    print("|---|---|")
    for label, mib in tool.items():
        print("| %s | %.0f |" % (label, mib))


if __name__ == "__main__":
    sys.exit(main())
