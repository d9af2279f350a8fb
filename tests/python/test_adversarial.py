# Hostile calls to the module's public API, made as a careless or unlucky user would make
# them: a fixed seed draws a few hundred calls (read, Take, marker, positions, write, fit,
# clean, edit, resample, plot, render_path, Motion.position) with NaN, infinities, huge and
# negative numbers, wrong types, empty arrays and names, bytes that are not UTF-8, and paths
# that name the inputs (through '..' and symbolic links). They run in a child interpreter
# under a time bound, and the test asserts: the interpreter survives (no crash), it ends in
# time (no hang), every refusal is ValueError, TypeError, IndexError, OSError or (a name not
# in the take, as a dict would) KeyError, and the inputs are byte for byte as before.
import hashlib
import os
import shutil
import subprocess
import sys
import time

import pytest

import mocap
from conftest import CAPTURE_DIR, SAMPLE

SEED = 29
CALLS = 500
BOUND_S = 60  # the whole run; it takes well under half of it

CHILD = r'''
import math, os, random, sys, time, warnings
import numpy as np
warnings.simplefilter("ignore")
import mocap

seed, count, out_dir = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
inputs = sys.argv[4:]
rng = random.Random(seed)
ALLOWED = (ValueError, TypeError, IndexError, OSError, KeyError)

takes = [mocap.read(p) for p in inputs]
sample = takes[0]
# Small takes for the calls that fit or clean (each call then takes milliseconds).
small = [mocap.read(p) for p in inputs[:1]]
p = sample.positions[300:420, 1:3].copy()
p[40:45, 0] = np.nan
small.append(mocap.Take(p, sample.names[1:3], sample.rate_hz, first_frame=300))
fitted = mocap.fit(small[1])

FLOATS = [math.nan, math.inf, -math.inf, -1.0, 0.0, -0.0, 1e-320, 1e-12, 1e300, -1e300,
          1e15, 1e16, 2.0**63, 10**400, -10**400, 1.5, 120.0, 0.001, 1e6, 1e7]
INTS = [0, -1, 1, 2, 2**31, 2**63, -2**63 - 1, 10**30, 5, 320, 4001]
WRONG = [None, "x", b"\xff", [], {}, [1.0, "a"], object(), True, (1, 2), np.zeros(0)]
NAMES = ["", "\x00", "RHAND", "TOOL", "NOPE", "\udcff", "a" * 10000, "LASI"]


def spelled(path):
    """The same file under another name: '..', a symbolic link, bytes."""
    d, name = os.path.split(path)
    link = os.path.join(out_dir, "link-%d%s" % (rng.randrange(10**9), os.path.splitext(name)[1]))
    if not os.path.lexists(link):
        os.symlink(path, link)
    return rng.choice([path, os.path.join(d, "x", "..", name), os.path.join(d, ".", name), link,
                       os.fsencode(path), os.path.relpath(path)])


def a_path(ext=None):
    ext = ext or rng.choice([".csv", ".c3d", ".trc", ".bvh", ".txt", ""])
    return rng.choice([
        lambda: spelled(rng.choice(inputs)),
        lambda: os.path.join(out_dir, "out%d%s" % (rng.randrange(100), ext)),
        lambda: os.fsencode(out_dir) + b"/\xff\xfe%d" % rng.randrange(100) + ext.encode(),
        lambda: os.path.join(out_dir, "missing", "x" + ext),
        lambda: out_dir,
        lambda: "",
        lambda: "/dev/null",
        lambda: rng.choice(WRONG),
    ])()


def a_number():
    return rng.choice([lambda: rng.choice(FLOATS), lambda: rng.choice(INTS),
                       lambda: rng.choice(WRONG), lambda: rng.uniform(-10, 10)])()


def an_array():
    return rng.choice([
        lambda: np.zeros((0, 0, 3)),
        lambda: np.zeros((0,)),
        lambda: np.full((5, 2, 3), rng.choice(FLOATS[:12]), dtype=float),
        lambda: np.broadcast_to(np.zeros(3), (rng.choice([10**9, 10**12, 2**40]), 1, 3)),
        lambda: np.zeros((3, 2, 4)),
        lambda: np.array([[["a", "b", "c"]]]),
        lambda: np.zeros((4, 1, 3), dtype=np.float32),
        lambda: rng.choice(WRONG),
    ])()


def an_edit(take):
    names = take.names
    op = rng.choice(["temporal_translate", "spatial_translate", "velocity", "time_scale",
                     "arc_length_scale", "remove_samples", "reach", "rotate", "nope", 7])
    e = {"op": op, "markers": rng.choice([[rng.choice(names)], "all", [], ["NOPE"], 3]),
         "time_s": rng.choice([a_number(), 1.0, 1.2]),
         "range_s": rng.choice([[0.8, 1.6], [a_number(), a_number()], [1.6, 0.8], []])}
    for key in rng.sample(["delta_mm", "factor", "duration_s", "delta_mm_per_s", "target_mm",
                           "axis", "angle_deg", "frames", "shape"], 3):
        e[key] = rng.choice([a_number(), [a_number()] * 3, [10, 0, 0], 1.2, 5])
    return e


def call_for(i):
    """One call (its description and a function that makes it)."""
    t = rng.choice(takes + small)
    s = rng.choice(small)
    kind = rng.randrange(15)
    if kind == 0:
        path, units, unit = a_path(), rng.choice([None, "m", "", "furlongs", 5]), rng.choice([None, a_number()])
        return "read(%r, units=%r, bvh_unit_mm=%r)" % (path, units, unit), lambda: mocap.read(path, units=units, bvh_unit_mm=unit)
    if kind == 1:
        a, n, r, f = an_array(), rng.choice([["A", "B"], ["A"], [""], "AB", [1, 2], ["\udcff", "B"]]), a_number(), rng.choice(INTS + WRONG[:3])
        return "Take(%r, %r, %r, %r)" % (getattr(a, "shape", a), n, r, f), lambda: mocap.Take(a, n, r, first_frame=f)
    if kind == 2:
        k = rng.choice(INTS + NAMES + WRONG + [-5, -6, 4])
        return "marker(%r)" % (k,), lambda: t.marker(k)
    if kind == 3:
        k = rng.choice(INTS + NAMES + WRONG)
        return "marker_residuals(%r)" % (k,), lambda: t.marker_residuals(k)
    if kind == 4:
        path = a_path()
        return "%r.write(%r)" % (t, path), lambda: t.write(path)
    if kind == 5:
        a = an_array()
        def set_positions():
            c = t.copy()
            c.positions = a
        return "positions = %r" % (getattr(a, "shape", a),), set_positions
    if kind == 6:
        v, which = rng.choice(FLOATS + INTS + WRONG), rng.choice(["rate_hz", "first_frame"])
        return "%s = %r" % (which, v), lambda: setattr(t.copy(), which, v)
    if kind == 7:
        m = rng.choice([None, "RHAND", [], ["NOPE"], [rng.choice(s.names)], 5])
        kw = {rng.choice(["tolerance_mm", "max_gap_s", "graph_tolerance_mm"]): a_number()}
        return "fit(%r, %r, %r)" % (s, m, kw), lambda: mocap.fit(s, m, **kw)
    if kind == 8:
        key = rng.choice(["tolerance_mm", "max_gap_s", "rate_hz", "outlier_sigmas",
                          "noise_floor_mm", "max_spike_rows", "remove_outliers", "nope",
                          "mostly_missing_fraction", "sharp_turn_deg"])
        v = rng.choice([a_number(), "1", True])
        return "clean(%r, %s=%r)" % (s, key, v), lambda: mocap.clean(s, **{key: v})
    if kind == 9:
        edits = rng.choice([[an_edit(s)], [an_edit(s), an_edit(s)], [], {"edits": 5},
                            "not json", a_path(".json")])
        kw = rng.choice([{}, {"first": rng.choice(INTS + WRONG[:3])},
                         {"tolerance_mm": a_number()}, {"max_gap_s": a_number()}])
        return "edit(%r, %r, %r)" % (s, edits, kw), lambda: mocap.edit(s, edits, **kw)
    if kind == 10:
        r = rng.choice([a_number(), None, 60.0])
        m = rng.choice([None, ["NOPE"], [rng.choice(s.names)], 3])
        return "resample(%r, %r, markers=%r)" % (s, r, m), lambda: mocap.resample(s, r, markers=m)
    if kind == 11:
        d = rng.choice([a_path(), os.path.join(out_dir, "pictures")])
        key = rng.choice(["width_px", "tick_frames", "ghost_interval_s", "azimuth_deg",
                          "elevation_deg", "distance_mm", "time_s", "first", "view", "markers"])
        v = rng.choice([a_number(), rng.choice(NAMES), "top"])
        if key == "first":
            return "plot(%r, %r, first=%r)" % (s, d, v), lambda: mocap.plot(s, d, edits=[], first=v)
        return "plot(%r, %r, %s=%r)" % (s, d, key, v), lambda: mocap.plot(s, d, **{key: v})
    if kind == 12:
        key = rng.choice(["width_px", "height_px", "azimuth_deg", "elevation_deg", "distance_mm",
                          "time_s", "tick_interval_s", "tolerance_mm", "edit_range_s", "view"])
        v = rng.choice([a_number(), [a_number(), a_number()], "side"])
        m = rng.choice([None, [rng.choice(s.names)], ["NOPE"]])
        return "render_path(%r, %r, %s=%r)" % (s, m, key, v), lambda: mocap.render_path(s, m, **{key: v})
    if kind == 13:
        piece = rng.choice(fitted.markers).pieces[0]
        tt = rng.choice([a_number(), np.array([math.nan, math.inf, -1e300, 1.0]), np.zeros((2, 0)),
                         "soon"])
        f = rng.choice([piece.position, piece.velocity, piece.distance])
        return "%s(%r)" % (f.__name__, tt), lambda: f(tt)
    name = rng.choice(["info", "copy", "repr", "names", "path", "positions", "residuals"])
    def look():
        v = getattr(t, name)
        return v() if callable(v) else v
    return "take.%s" % name, (lambda: repr(t)) if name == "repr" else look


bad = []
returned = 0
start = time.monotonic()
for i in range(count):
    what, call = call_for(i)
    print("call %d: %s" % (i, what[:300]), flush=True)
    try:
        call()
        returned += 1
    except ALLOWED:
        pass
    except BaseException as e:
        bad.append("call %d: %s -> %s: %s" % (i, what[:300], type(e).__name__, str(e)[:300]))
print("returned %d" % returned)
print("elapsed %.1f s" % (time.monotonic() - start))
for line in bad:
    print("BAD " + line)
'''


def digest(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def test_hostile_calls(tmp_path):
    inputs = tmp_path / "inputs"
    inputs.mkdir()
    sources = [SAMPLE]
    if CAPTURE_DIR.is_dir():  # a real capture (TRC) and a BVH, as read from the shoot
        sources += [CAPTURE_DIR / "opensim_std_walking5_markers.trc",
                    CAPTURE_DIR / "cmu_131_01.bvh"]
    elif os.environ.get("MOCAP_REQUIRE_CAPTURE_DATA"):
        pytest.fail("the real capture files are missing: %s" % CAPTURE_DIR)
    copies = []
    for s in sources:
        shutil.copy(s, inputs / s.name)
        copies.append(str(inputs / s.name))
    before = {p: digest(p) for p in copies + [str(s) for s in sources]}
    out = tmp_path / "out"
    out.mkdir()
    env = dict(os.environ)  # the child runs in tmp_path: the module's folder, absolute
    env["PYTHONPATH"] = os.path.dirname(os.path.dirname(os.path.abspath(mocap.__file__)))
    start = time.monotonic()
    try:
        r = subprocess.run([sys.executable, "-c", CHILD, str(SEED), str(CALLS), str(out)] + copies,
                           capture_output=True, text=True, timeout=BOUND_S, cwd=str(tmp_path),
                           env=env)
    except subprocess.TimeoutExpired as e:
        lines = (e.stdout or b"").decode(errors="replace").splitlines()
        pytest.fail("no answer in %d s; the last call: %s" % (BOUND_S, lines[-1] if lines else "-"))
    lines = r.stdout.splitlines()
    last = [l for l in lines if l.startswith("call ")]
    assert r.returncode == 0, "the interpreter died (%d) in %s\n%s" % (
        r.returncode, last[-1] if last else "-", r.stderr[-3000:])
    assert len(last) == CALLS
    # Not only refusals: a good share of the calls do their work.
    assert int(next(l for l in lines if l.startswith("returned ")).split()[1]) > CALLS // 10
    assert [l for l in lines if l.startswith("BAD ")] == []
    for p, d in before.items():
        assert digest(p) == d, p + " was changed"
    assert sorted(os.listdir(inputs)) == sorted(os.path.basename(p) for p in copies)
    assert time.monotonic() - start < BOUND_S
