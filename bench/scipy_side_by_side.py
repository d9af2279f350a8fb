#!/usr/bin/env python3
"""scipy's splprep (FITPACK smoothing spline) beside mocap's fit, on the same track, in one run.

Usage: scipy_side_by_side.py WALK.csv FIT_BENCH [PREFIXES...]

WALK.csv is the 600,000-sample walk that `fit_bench --write-walk=` writes (1000 Hz, noise
sigma 0.5 mm per axis). For each prefix length (default: 60,000 and 600,000 samples) splprep
runs on the same samples with the usual smoothing target s = 3 m sigma^2 (the expected sum
of squared noise), and mocap's whole fit (FitTrack with the Ceres refinement) runs through
fit_bench on the full track. Prints samples per second of both and the ratio, and splprep's
knots and largest residual at its own parameters (it has no max-error guarantee).
"""
import json
import subprocess
import sys
import time

import numpy as np
from scipy import interpolate

SIGMA_MM = 0.5


def load(path):
    rows = np.loadtxt(path, delimiter=",", comments="#", skiprows=2)
    return rows[:, 2:5]


def splprep_run(points):
    m = len(points)
    start = time.perf_counter()
    tck, u = interpolate.splprep(points.T, s=3.0 * m * SIGMA_MM**2, k=3)
    seconds = time.perf_counter() - start
    fitted = np.array(interpolate.splev(u, tck)).T
    worst = float(np.max(np.linalg.norm(fitted - points, axis=1)))
    return seconds, len(tck[0]), worst


def mocap_run(fit_bench):
    out = subprocess.run([fit_bench, "--benchmark_filter=BM_FitTrack|BM_SegmentationAndS", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    rates = {}
    for b in json.loads(out)["benchmarks"]:
        rates[b["name"].split("/")[0]] = (b["items_per_second"], b.get("segments"))
    return rates


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    points = load(sys.argv[1])
    prefixes = [int(x) for x in sys.argv[3:]] or [60000, len(points)]
    rates = mocap_run(sys.argv[2])
    fit_rate, segments = rates["BM_FitTrack"]
    seg_rate, _ = rates["BM_SegmentationAndS"]
    print(f"mocap FitTrack (with Ceres): {fit_rate / 1e6:.3f} M samples/s, {segments:.0f} segments on {len(points)} samples")
    print(f"mocap segmentation + S:      {seg_rate / 1e6:.3f} M samples/s")
    for m in prefixes:
        seconds, knots, worst = splprep_run(points[:m])
        rate = m / seconds
        print(f"scipy splprep, {m} samples: {rate / 1e6:.3f} M samples/s ({seconds:.2f} s), {knots} knots, "
              f"largest residual {worst:.2f} mm; mocap's whole fit is {fit_rate / rate:.1f} times as fast")
    return 0


if __name__ == "__main__":
    sys.exit(main())
