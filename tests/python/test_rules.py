# The module keeps the command line's rules (issue 29): no output is ever an input (the file a
# take was read from, or made from, in any spelling); a take is held to the memory and
# coordinate bounds of take/limits.h before any work; every argument is checked with the rule
# and the words of the matching flag, raising ValueError / IndexError / TypeError, never
# RuntimeError; a BVH joint's change that a BVH file cannot hold is refused, not dropped.
import math
import os
import shutil
import subprocess
import sys
import warnings

import numpy as np
import pytest

import mocap
from conftest import SAMPLE, cli_error, run_mocap


def quiet(f, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return f(*args, **kwargs)


@pytest.fixture
def raw(tmp_path):
    """A copy of the sample take: the raw input no call may write over."""
    path = tmp_path / "raw" / "take.csv"
    path.parent.mkdir()
    shutil.copy(SAMPLE, path)
    return path


def spellings(path):
    """Other names of the same file: relative with '..', a symbolic link, bytes."""
    link = path.parent / "link.csv"
    link.symlink_to(path.name)
    (path.parent / "x").mkdir(exist_ok=True)
    return [path, str(path), str(path.parent / "x" / ".." / path.name), link,
            os.fsencode(str(path))]


def test_write_refuses_the_file_it_was_read_from(raw, tmp_path):
    before = raw.read_bytes()
    take = mocap.read(raw)
    cleaned, _ = quiet(mocap.clean, take)
    takes = [take, take.copy(), cleaned, quiet(mocap.resample, take)]
    for t in takes:
        for out in spellings(raw):
            with pytest.raises(OSError) as e:
                t.write(out)
            assert "mocap never writes over its inputs" in str(e.value)
        (raw.parent / "link.csv").unlink()
        assert raw.read_bytes() == before
    # The command line's own message for the same refusal.
    r = run_mocap("convert", raw, raw, check=False)
    assert r.returncode == 2
    with pytest.raises(OSError) as e:
        take.write(str(raw))
    assert str(e.value) == cli_error(r, "convert")
    assert sorted(p.name for p in raw.parent.iterdir()) == ["take.csv", "x"]
    # Anywhere else is written, byte for byte as `mocap convert` writes it.
    take.write(tmp_path / "py.csv")
    run_mocap("convert", raw, tmp_path / "cli.csv")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()


def test_plot_refuses_the_input_as_its_folder(raw):
    before = raw.read_bytes()
    take = mocap.read(raw)
    with pytest.raises(OSError, match="not a folder"):
        mocap.plot(take, raw)
    assert raw.read_bytes() == before


def test_plot_refusal_leaves_no_folder(raw, tmp_path):
    with pytest.raises(ValueError, match="azimuth_deg"):
        mocap.plot(mocap.read(raw), tmp_path / "pictures", azimuth_deg=math.nan)
    assert not (tmp_path / "pictures").exists()


def test_take_memory_bound_before_any_copy():
    # 10^12 frames: 96 TB as float64, nothing as a broadcast view; float32 would be copied.
    for dtype in (np.float64, np.float32):
        huge = np.broadcast_to(np.zeros(3, dtype=dtype), (10**12, 1, 3))
        with pytest.raises(ValueError, match=r"^positions: 1e\+12 frames of 1 markers would "
                                             r"need .* GB, more than the .* GB a take may use"):
            mocap.Take(huge, ["A"], 100.0)
    take = mocap.Take(np.zeros((10, 1, 3)), ["A"], 100.0)
    with pytest.raises(ValueError, match="positions: expected an array of shape"):
        take.positions = np.broadcast_to(np.zeros(3), (10**12, 1, 3))


def run_python(code, timeout=60):
    """Runs code in a fresh interpreter (a hang or a crash there fails the test, not the run)."""
    env = dict(os.environ)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=timeout, env=env)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_coordinate_past_the_bound_is_refused():
    p = np.zeros((50, 2, 3))
    p[:, 0, 0] = np.arange(50)
    p[7, 1, 2] = 1e300
    with pytest.raises(ValueError) as e:
        mocap.Take(p, ["A", "B"], 100.0, first_frame=3)
    assert str(e.value) == ("positions: marker 'B', frame 10: coordinate 1e+300 mm is beyond "
                            "+-1e+15 mm, larger than any capture volume")
    # The readers' message for the same value in a file.
    p[7, 1, 2] = 0.0
    take = mocap.Take(p, ["A", "B"], 100.0)
    take.positions = p  # within the bound
    p[7, 1, 2] = -2e15
    with pytest.raises(ValueError, match="marker 'B', frame 7: coordinate -2e\\+15 mm"):
        take.positions = p
    assert take.positions[7, 1, 2] == 0.0  # refused whole


def test_jobs_refuse_a_coordinate_set_through_a_view():
    # Each call in a fresh interpreter with a time bound: before the fix resample never returned.
    out = run_python("""
import math, os, tempfile, warnings
warnings.simplefilter("ignore")
import mocap
take = mocap.read(%r)
take.marker("RHAND")[100, 1] = 1e300
calls = {
    "resample": lambda: mocap.resample(take),
    "fit": lambda: mocap.fit(take, ["RHAND"]),
    "clean": lambda: mocap.clean(take),
    "edit": lambda: mocap.edit(take, [{"op": "spatial_translate", "markers": ["RHAND"],
                                       "time_s": 1.0, "delta_mm": [10, 0, 0],
                                       "range_s": [0.5, 1.5]}]),
    "render_path": lambda: mocap.render_path(take, ["RHAND"]),
    "write": lambda: take.write(os.path.join(tempfile.mkdtemp(), "x.csv")),
}
for name, call in calls.items():
    try:
        call()
        print(name, "returned")
    except ValueError as e:
        print(name, "ValueError", e)
""" % str(SAMPLE), timeout=60)
    lines = out.splitlines()
    for name in ("resample", "fit", "clean", "edit", "render_path", "write"):
        line = next(l for l in lines if l.startswith(name + " "))
        assert line == (name + " ValueError " + str(SAMPLE) + ": marker 'RHAND', frame 100: "
                        "coordinate 1e+300 mm is beyond +-1e+15 mm, larger than any capture "
                        "volume"), line


@pytest.mark.parametrize("value", [1e15, 1e14, -1e15])
def test_values_up_to_the_bound_do_not_hang(value):
    out = run_python("""
import warnings
warnings.simplefilter("ignore")
import mocap
take = mocap.read(%r)
take.marker("RHAND")[100, 1] = %r
for name, call in [("resample", lambda: mocap.resample(take)),
                   ("fit", lambda: mocap.fit(take, ["RHAND"]))]:
    try:
        call()
        print(name, "ok")
    except ValueError as e:
        print(name, "ValueError", e)
""" % (str(SAMPLE), value), timeout=60)
    assert "resample" in out and "fit" in out


def test_marker_index_errors():
    take = mocap.read(SAMPLE)
    for key in (2**63, -2**63 - 1, 10**30, 5, -6):
        with pytest.raises(IndexError, match="is out of range: the take has 5 tracks"):
            take.marker(key)
    assert take.marker(np.int64(-1)).shape == (take.frame_count, 3)
    for key in (1.5, None, [1], True):
        with pytest.raises(TypeError):
            take.marker(key)
    with pytest.raises(KeyError, match="no track named"):
        take.marker("")


def flag_message(command, flag, value, *args):
    """The command line's message for a flag's value, named as the Python argument."""
    r = run_mocap(command, SAMPLE, *args, flag, value, check=False)
    assert r.returncode == 2, r.stderr
    return r.stderr


@pytest.mark.parametrize("value", [math.nan, math.inf, -1.0, -math.inf])
def test_gap_and_tolerance_have_the_flags_rules(value, tmp_path):
    take = mocap.read(SAMPLE)
    edits = [{"op": "spatial_translate", "markers": ["RHAND"], "time_s": 1.0,
              "delta_mm": [10, 0, 0], "range_s": [0.5, 1.5]}]
    calls = [
        ("clean", "--max-gap-s", lambda: mocap.clean(take, max_gap_s=value)),
        ("clean", "--tolerance-mm", lambda: mocap.clean(take, tolerance_mm=value)),
        ("fit", "--max-gap-s", lambda: mocap.fit(take, max_gap_s=value)),
        ("fit", "--tolerance-mm", lambda: mocap.fit(take, tolerance_mm=value)),
        ("edit", "--max-gap-s", lambda: mocap.edit(take, edits, max_gap_s=value)),
        ("edit", "--tolerance-mm", lambda: mocap.edit(take, edits, tolerance_mm=value)),
    ]
    text = repr(value)
    for command, flag, call in calls:
        with pytest.raises(ValueError) as e:
            call()
        name = flag[2:].replace("-", "_")
        assert str(e.value) == "%s: '%s' is not a finite number >= 0" % (name, text)
        cli = flag_message(command, flag, text, "-o", tmp_path / "o.csv",
                           *(["--edits", tmp_path / "e.json"] if command == "edit" else []))
        assert "'%s' is not a finite number >= 0" % text in cli


def test_other_arguments_raise_value_or_type_errors(tmp_path):
    take = mocap.read(SAMPLE)
    with pytest.raises(ValueError, match=r"^rate_hz: '0.0' is not a frame rate from 0.001 to 1000000 Hz"):
        mocap.resample(take, 0.0)
    with pytest.raises(ValueError, match=r"^rate_hz: 'nan' is not a frame rate"):
        mocap.resample(take, math.nan)
    with pytest.raises(ValueError, match=r"^rate_hz: 'inf' is not a frame rate"):
        mocap.resample(take, 10**400)
    with pytest.raises(TypeError):
        mocap.resample(take, "fast")
    with pytest.raises(ValueError, match="^first: '-1' is not a finite number >= 0"):
        mocap.edit(take, [], first=-1)
    with pytest.raises(ValueError, match="'outlier_sigmas' must be a non-negative number"):
        mocap.clean(take, outlier_sigmas=math.inf)
    with pytest.raises(ValueError, match="'outlier_sigmas' must be a non-negative number"):
        mocap.clean(take, outlier_sigmas=10**400)
    with pytest.raises(ValueError, match="^width_px: Value 10 not in range 320 to 4000"):
        mocap.render_path(take, ["RHAND"], width_px=10)
    with pytest.raises(ValueError, match="^height_px: Value 100000 not in range"):
        mocap.render_path(take, ["RHAND"], height_px=100000)
    with pytest.raises(ValueError, match="^time_s: 'nan' is not a finite number"):
        mocap.render_path(take, ["RHAND"], time_s=math.nan)
    with pytest.raises(ValueError, match="^width_px: 10000000000 is beyond the range"):
        mocap.plot(take, tmp_path / "p", width_px=10**10)
    with pytest.raises(TypeError):
        mocap.plot(take, tmp_path / "p", width_px=math.inf)
    assert not (tmp_path / "p").exists()
    with pytest.raises(ValueError, match=r"^rate_hz: the frame rate nan Hz is outside"):
        take.rate_hz = math.nan
    assert take.rate_hz == 120.0
    with pytest.raises(ValueError, match=r"^first_frame: 4611686018427387904 is beyond"):
        take.first_frame = 2**62
    with pytest.raises(ValueError, match=r"^first_frame: 9223372036854775808 is beyond"):
        mocap.Take(np.zeros((2, 1, 3)), ["A"], 100.0, first_frame=2**63)
    with pytest.raises(ValueError, match=r"^names: name 0 is empty"):
        mocap.Take(np.zeros((2, 1, 3)), [""], 100.0)
    with pytest.raises(TypeError):
        mocap.Take(np.zeros((2, 1, 3)), "A", 100.0)
    with pytest.raises(TypeError):
        mocap.Take(np.array([[["a", "b", "c"]]]), ["A"], 100.0)


def test_paths_that_are_not_utf8(tmp_path):
    raw = os.fsencode(str(tmp_path)) + b"/take\xff.csv"
    shutil.copy(SAMPLE, raw)
    take = mocap.read(raw)
    assert os.fsencode(take.path) == raw
    assert "take\\xff.csv" in repr(take)
    with pytest.raises(OSError, match=r"take\\xff\.csv; mocap never writes over its inputs"):
        take.write(raw)
    take.write(os.fsencode(str(tmp_path)) + b"/out\xfe.csv")
    assert (tmp_path / os.fsdecode(b"out\xfe.csv")).read_bytes() == (
        tmp_path / os.fsdecode(b"take\xff.csv")).read_bytes()
    with pytest.raises(OSError, match=r"nope\\xfe\.csv: cannot open"):
        mocap.read(os.fsencode(str(tmp_path)) + b"/nope\xfe.csv")
    small = mocap.Take(take.positions[:60, :2], ["\udcffA", "B"], 120.0)
    assert small.names == ["\udcffA", "B"] and small.marker("\udcffA").shape == (60, 3)
    pictures = quiet(mocap.plot, small, os.fsencode(str(tmp_path)) + b"/pictures\xfe")
    assert all(os.path.exists(p) for p in pictures) and pictures[-1].endswith(".html")


def test_bvh_joint_change_is_refused_not_dropped(capture_dir, tmp_path):
    raw = tmp_path / "take.bvh"
    shutil.copy(capture_dir / "cmu_131_01.bvh", raw)
    take = quiet(mocap.read, raw)
    root = take.names[0]
    joint = "LeftKnee"
    assert joint in take.names
    # Unchanged: written as `mocap convert` writes it.
    take.write(tmp_path / "same.bvh")
    run_mocap("convert", raw, tmp_path / "cli.bvh")
    assert (tmp_path / "same.bvh").read_bytes() == (tmp_path / "cli.bvh").read_bytes()
    # The root's track is the skeleton's translation: written.
    take.marker(root)[3, 0] += 10.0
    take.write(tmp_path / "moved.bvh")
    assert quiet(mocap.read, tmp_path / "moved.bvh").marker(root)[3, 0] == take.marker(root)[3, 0]
    # Another joint's track follows from the rotations: a change is refused, naming it.
    take.marker(joint)[3, 0] += 10.0
    with pytest.raises(ValueError) as e:
        take.write(tmp_path / "lost.bvh")
    assert ("the track of joint '%s' was changed" % joint) in str(e.value)
    assert "follow from its rotations" in str(e.value) and "mocap edit" in str(e.value)
    assert not (tmp_path / "lost.bvh").exists()
    # The same through the positions setter; a marker format carries it.
    take.write(tmp_path / "kept.csv")
    assert quiet(mocap.read, tmp_path / "kept.csv").marker(joint)[3, 0] == take.marker(joint)[3, 0]
    # A cleaned take (its joints as the cleanup made them) writes as the CLI's clean does.
    cleaned, _ = quiet(mocap.clean, quiet(mocap.read, raw))
    cleaned.write(tmp_path / "clean.bvh")
