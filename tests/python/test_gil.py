# mocap.fit releases the GIL. CTest runs this file alone (RUN_SERIAL).
# 1. While a thread fits a take, the main thread's Python loop keeps running (with the GIL
#    held through the fit it would stall for the whole fit): a check the machine's load
#    cannot fool.
# 2. Two threads fit two takes in about half the time of one after the other on 2 cores:
#    ratio at most 0.75 (not 0.5: the cores are shared with other builds). Where the machine
#    does not give this process two cores at the moment (a GIL-free baseline, hashlib over
#    large buffers, runs no faster on two threads either), no timing can tell, and the test
#    skips, saying so; the check above still holds.
import hashlib
import os
import statistics
import threading
import time

import numpy as np
import pytest

import mocap
from conftest import SAMPLE


@pytest.fixture(scope="module")
def takes():
    """Two takes of 100 markers (the sample's five, 20 times over, apart): ~0.5 s to fit."""
    s = mocap.read(SAMPLE)
    p = np.concatenate([s.positions + np.array([0.0, 300.0 * k, 0.0]) for k in range(20)], axis=1)
    names = ["%s%d" % (n, k) for k in range(20) for n in s.names]
    return [mocap.Take(p, names, s.rate_hz) for _ in range(2)]


def test_python_runs_while_a_thread_fits(takes):
    stamps = []
    th = threading.Thread(target=mocap.fit, args=(takes[0],))
    start = time.perf_counter()
    th.start()
    while th.is_alive():
        stamps.append(time.perf_counter())
        sum(range(200))
    th.join()
    fit_s = time.perf_counter() - start
    gaps = np.diff([start] + stamps)
    print("fit %.3f s; the main thread ran %d times, its longest stall %.3f s"
          % (fit_s, len(stamps), gaps.max()))
    assert len(stamps) > 20
    assert gaps.max() < 0.5 * fit_s


def ratio(work, inputs, rounds=3):
    """Median over rounds of (two threads) / (one after the other)."""
    out = []
    for _ in range(rounds):
        start = time.perf_counter()
        for x in inputs:
            work(x)
        serial = time.perf_counter() - start
        threads = [threading.Thread(target=work, args=(x,)) for x in inputs]
        start = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        out.append((time.perf_counter() - start) / serial)
    return statistics.median(out)


def hash_work(_):
    h = hashlib.sha256()
    block = b"x" * (1 << 20)
    for _ in range(200):
        h.update(block)  # hashlib releases the GIL for large buffers


def test_two_threads_fit_in_about_half_the_time(takes):
    if (os.cpu_count() or 1) < 2:
        pytest.skip("needs 2 cores")
    mocap.fit(takes[0])  # warm up
    baseline = ratio(hash_work, [0, 1])
    fit_ratio = ratio(mocap.fit, takes)
    print("two threads / one after the other: mocap.fit %.3f, GIL-free baseline %.3f, load %s"
          % (fit_ratio, baseline, open("/proc/loadavg").read().split()[0]))
    if baseline > 0.65:
        # One effective core: two threads cannot beat one after the other, GIL or not, so
        # the timing says nothing; the test above shows the GIL released.
        pytest.skip("the machine gives this process less than two cores now (GIL-free "
                    "baseline %.2f, mocap.fit %.2f); see test_python_runs_while_a_thread_fits"
                    % (baseline, fit_ratio))
    assert fit_ratio <= 0.75
