#!/usr/bin/env python3
"""Whole-process timings: build/bin/mocap run as a user runs it, beside the floor and scipy.

Usage: whole_process.py MOCAP WORK_DIR [--runs N] [--scipy-full]

WORK_DIR holds the inputs bench/whole_process.sh writes: sample_take.csv (the README's
sample), walk7200.csv (the first 7,200 samples of the walk), walk60k.csv (the first 60,000),
walk.csv (the issue's 600,000-sample walk, 1000 Hz) and take50.c3d (50 markers, 60 s at
120 Hz, seeded, with gaps and spikes: clean_bench's take). Each case is timed as a whole process (start to exit, the program's own loading
included) beside two plain passes over the same file, `cat FILE > /dev/null` and `wc -l
FILE`, the floor any program reading the file pays, and for the fits beside scipy's
splprep run as a process of its own (python3, NumPy's loadtxt and splprep with s = 3 m
sigma^2; on the 600,000 samples only with --scipy-full, as it takes about 40 s). The runs of
one case are interleaved (ours, cat, wc, scipy, ours, ...) and the medians printed, so that
the machine's load falls on all of them alike.
"""
import os
import statistics
import subprocess
import sys
import time

SCIPY = r"""
import sys, numpy as np
from scipy import interpolate
p = np.loadtxt(sys.argv[1], delimiter=",", comments="#", skiprows=2)[:, 2:5]
interpolate.splprep(p.T, s=3.0 * len(p) * 0.25, k=3)
"""


def run_once(cmd, env):
    start = time.perf_counter()
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)}: exit {done.returncode}: {done.stderr.decode()[-400:]}")
    return seconds


def time_side_by_side(named_cmds, runs, env):
    times = {name: [] for name, _ in named_cmds}
    for _ in range(runs):
        for name, cmd in named_cmds:
            times[name].append(run_once(cmd, env))
    return {name: statistics.median(t) for name, t in times.items()}


def rows_of(path):
    with open(path, "rb") as f:
        return sum(1 for line in f if line[:1].isdigit())


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    mocap, work = args
    runs = 5
    for a in sys.argv[1:]:
        if a.startswith("--runs="):
            runs = int(a.split("=", 1)[1])
    scipy_full = "--scipy-full" in sys.argv
    env = dict(os.environ)
    out = os.path.join(work, "out")
    os.makedirs(out, exist_ok=True)
    f = lambda name: os.path.join(work, name)
    cases = [
        ("mocap info, the README's sample take", "sample_take.csv",
         [mocap, "info", f("sample_take.csv")], False, 0),
        ("mocap fit, 7,200 samples, one marker", "walk7200.csv",
         [mocap, "fit", f("walk7200.csv"), "-o", os.path.join(out, "w7200.json")], True, None),
        ("mocap fit, 60,000 samples, one marker", "walk60k.csv",
         [mocap, "fit", f("walk60k.csv"), "-o", os.path.join(out, "w60k.json")], True, None),
        ("mocap fit, 600,000 samples, one marker", "walk.csv",
         [mocap, "fit", f("walk.csv"), "-o", os.path.join(out, "w600k.json")], scipy_full, None),
        ("mocap clean, 50 markers, 60 s at 120 Hz", "take50.c3d",
         [mocap, "clean", f("take50.c3d"), "-o", os.path.join(out, "take50.clean.c3d")], False,
         50 * 7200),
    ]
    print(f"medians of {runs} interleaved runs; load average {os.getloadavg()[0]:.2f}")
    print(f"{'case':42} {'mocap':>9} {'cat':>8} {'wc -l':>8} {'splprep':>9}  mocap rate")
    for title, name, cmd, with_scipy, samples in cases:
        path = f(name)
        named = [("mocap", cmd), ("cat", ["sh", "-c", f"cat '{path}' > /dev/null"]),
                 ("wc", ["wc", "-l", path])]
        if with_scipy:
            named.append(("scipy", ["/usr/bin/python3", "-c", SCIPY, path]))
        m = time_side_by_side(named, runs, env)
        samples = rows_of(path) if samples is None else samples
        scipy = f"{m['scipy'] * 1e3:7.1f}ms" if "scipy" in m else "        -"
        print(f"{title:42} {m['mocap'] * 1e3:7.1f}ms {m['cat'] * 1e3:6.1f}ms {m['wc'] * 1e3:6.1f}ms "
              f"{scipy}  " + (f"{samples / m['mocap'] / 1e6:.2f} M samples/s" if samples else "-"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
