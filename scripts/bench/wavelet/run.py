#!/usr/bin/python3
"""Benchmark of lm::wavelet against PyWavelets on one 4096² float32 image.

Writes the image (R of the synthetic lightmap of test_images.h is not
available from Python, so: a smooth HDR field with hard shadow edges and
noise, seeded), times pywt.dwt2 per filter and mode (single-threaded, as
PyWavelets is), runs bench_wavelet (Google Benchmark) on the same file at 1
and 2 threads, measures the peak memory of D4 with wavelet_memory, and prints
a Markdown table. Usage: run.py BUILD_DIR [--side N] [--repeats N]
"""
import argparse, json, os, subprocess, sys, tempfile, time

import numpy as np
import pywt

FILTERS = [("haar", "haar"), ("d4", "db2"), ("d12", "db6"), ("d16", "db8"), ("d20", "db10"),
           ("cdf53", "bior2.2"), ("cdf97", "bior4.4")]
MODES = ["periodization", "symmetric"]


def make_image(side):
    rng = np.random.default_rng(4096)
    y, x = np.mgrid[0:side, 0:side].astype(np.float32) / side
    e = 2000.0 / (1.0 + 20.0 * ((x - 0.4) ** 2 + (y - 0.5) ** 2))
    e = np.where((x > 0.6) & (y > 0.3), 0.05 * e, e)  # hard shadow
    e *= 1.0 + 0.02 * rng.standard_normal((side, side))
    return e.astype(np.float32)


def time_pywt(image, wavelet, mode, repeats):
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        pywt.dwt2(image, wavelet, mode=mode)
        best = min(best, time.perf_counter() - start)
    return best


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("build_dir")
    parser.add_argument("--side", type=int, default=4096)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    bin_dir = os.path.join(args.build_dir, "bin")
    image = make_image(args.side)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "image.f32")
        image.tofile(path)
        env = dict(os.environ, LM_BENCH_IMAGE=path, LM_BENCH_SIDE=str(args.side))
        ours = {}
        out = subprocess.run([os.path.join(bin_dir, "bench_wavelet"), "--benchmark_format=json",
                              "--benchmark_repetitions=%d" % args.repeats,
                              "--benchmark_report_aggregates_only=true"],
                             env=env, check=True, capture_output=True, text=True).stdout
        for b in json.loads(out)["benchmarks"]:
            if b.get("aggregate_name") != "median":
                continue
            ours[(b["name"].split("/")[0].split("_", 1)[1], b["label"])] = b["real_time"] / 1000.0  # s
        memory = []
        for what in ["bands-periodization", "bands-symmetric", "gradient"]:
            lines = subprocess.run([os.path.join(bin_dir, "wavelet_memory"), what], env=env, check=True,
                                   capture_output=True, text=True).stdout.splitlines()
            memory.append(json.loads(lines[-1]))
    print("## dwt2, %d² float32, one level (median of %d; PyWavelets: best of %d)\n" % (args.side, args.repeats, args.repeats))
    print("| filter | mode | pywt.dwt2 (s) | ours 1 thread (s) | pywt / ours | ours 2 threads (s) | 2-thread speed-up |")
    print("|---|---|---|---|---|---|---|")
    for name, pyname in FILTERS:
        for mode in MODES:
            p = time_pywt(image, pyname, mode, args.repeats)
            one = ours[("Dwt2", "%s/%s/threads:1" % (name, mode))]
            two = ours[("Dwt2", "%s/%s/threads:2" % (name, mode))]
            print("| %s (%s) | %s | %.3f | %.3f | %.1f× | %.3f | %.2f× |" % (name, pyname, mode, p, one, p / one, two, one / two))
    print("\n## gradient (--relative, symmetric), %d² lightmap\n" % args.side)
    print("| filter | 1 thread (s) | 2 threads (s) | speed-up |")
    print("|---|---|---|---|")
    for name, _ in FILTERS:
        one = ours[("Gradient", "%s/threads:1" % name)]
        two = ours[("Gradient", "%s/threads:2" % name)]
        print("| %s | %.3f | %.3f | %.2f× |" % (name, one, two, one / two))
    print("\n## peak memory of D4 (MiB)\n")
    print("| job | input | output | input + output | added by the transform | peak RSS |")
    print("|---|---|---|---|---|---|")
    for m in memory:
        print("| %s | %.0f | %.0f | %.0f | %.0f | %.0f |" % (m["what"], m["input_mib"], m["output_mib"],
                                                             m["input_mib"] + m["output_mib"], m["added_mib"], m["peak_mib"]))


if __name__ == "__main__":
    sys.exit(main())
