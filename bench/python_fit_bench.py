#!/usr/bin/python3
"""mocap.fit from Python against the library call, and Motion.position's throughput.

1. The 60 s, 50-marker, 120 Hz take of bench/clean_bench (--write-take) is fitted by
   build/bin/fit_take_bench (FitTrack per marker, C++) and by mocap.fit (the same calls
   through the module, with the JSON record and the Python objects); the medians and the
   overhead are printed (target: at most 5 %).
2. Motion.position over 1,000,000 increasing times on one piece of that fit (target:
   at least 20 M evaluations/s), and the exact (Newton) inverse beside it.

Run from the project folder after the build:
    PYTHONPATH=build/python /usr/bin/python3 bench/python_fit_bench.py [--repeats N]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import mocap


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    bin_dir = os.path.join(args.build, "bin")
    with tempfile.TemporaryDirectory() as tmp:
        take_path = os.path.join(tmp, "take60s.c3d")
        subprocess.run([os.path.join(bin_dir, "clean_bench"), "--write-take=" + take_path],
                       check=True)
        take = mocap.read(take_path)
        mocap.fit(take)  # warm up
        # Alternated, so that both see the same load on this shared machine.
        library, module = [], []
        for _ in range(args.repeats):
            out = subprocess.run(
                [os.path.join(bin_dir, "fit_take_bench"), take_path,
                 "--benchmark_min_time=0", "--benchmark_format=json"],
                check=True, capture_output=True, text=True).stdout
            runs = json.loads(out)["benchmarks"]
            library.append(runs[0]["real_time"] / 1000.0)  # ms -> s
            result = None  # the last round's objects freed outside the timing
            start = time.perf_counter()
            result = mocap.fit(take)
            module.append(time.perf_counter() - start)
    library, module = statistics.median(library), statistics.median(module)
    print("load: %s" % open("/proc/loadavg").read().strip())
    print("fit, 60 s x 50 markers at 120 Hz: library %.3f s, mocap.fit %.3f s (medians of %d, "
          "alternated): %+.1f %%" % (library, module, args.repeats,
                                     100.0 * (module / library - 1.0)))

    piece = max((p for m in result.markers for p in m.pieces), key=lambda p: p.end_s - p.start_s)
    t = np.linspace(piece.start_s, piece.end_s, 1_000_000)
    rates = []
    for _ in range(args.repeats):
        start = time.perf_counter()
        piece.position(t)
        rates.append(len(t) / (time.perf_counter() - start))
    start = time.perf_counter()
    piece.position(t[:100_000], exact=True)
    exact = 100_000 / (time.perf_counter() - start)
    print("Motion.position over 1 M times (%.1f s piece, %d segments): %.1f M/s (median); "
          "exact inverse %.2f M/s" % (piece.end_s - piece.start_s, piece.segments,
                                      statistics.median(rates) / 1e6, exact / 1e6))
    return 0


if __name__ == "__main__":
    sys.exit(main())
