# The module and `mocap` agree bit for bit: the files each writes for the same take and
# options are the same bytes (fit's JSON, clean, edit and resample's takes, the batch's
# outputs and summary rows).
import json
import shutil
import warnings

import pytest

import mocap
from conftest import CAPTURE_TAKES, SAMPLE, SAMPLE_EDITS, run_mocap


def quiet_read(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return mocap.read(str(path))


def same_bytes(a, b):
    return a.read_bytes() == b.read_bytes()


def without_times(report):
    r = dict(report)
    r.pop("seconds", None)
    r.pop("input_file", None)  # the CLI records the file it read; Python cleans a Take in memory
    return r


def outputs(tmp_path, name):
    """The same file name in two folders: a TRC's header names its own file."""
    (tmp_path / "cli").mkdir(exist_ok=True)
    (tmp_path / "py").mkdir(exist_ok=True)
    return tmp_path / "cli" / name, tmp_path / "py" / name


def check_clean(path, tmp_path, ext, **options):
    out_cli, out_py = outputs(tmp_path, "out." + ext)
    report_cli = tmp_path / "cli.report.json"
    flags = []
    if options:
        (tmp_path / "clean.json").write_text(json.dumps(options))
        flags = ["--config", tmp_path / "clean.json"]
    run_mocap("clean", str(path), "-o", out_cli, "--report", report_cli, "-q", *flags)
    take = quiet_read(path)
    cleaned, report = mocap.clean(take, output=str(out_cli), **options)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cleaned.write(out_py)
    assert same_bytes(out_cli, out_py), path
    cli = json.loads(report_cli.read_text())
    cli["file_warnings"] = [w for w in cli["file_warnings"] if not w.startswith(str(out_cli))]
    assert without_times(report) == without_times(cli)


def test_clean_sample(tmp_path):
    check_clean(SAMPLE, tmp_path, "csv")
    check_clean(SAMPLE, tmp_path, "c3d", tolerance_mm=1.5, max_gap_s=0.3)


@pytest.mark.parametrize("name", CAPTURE_TAKES)
def test_clean_capture(name, capture_dir, tmp_path):
    ext = name.rsplit(".", 1)[1]
    check_clean(capture_dir / name, tmp_path, ext)


def check_fit(path, tmp_path, **kw):
    flags = []
    if kw.get("tolerance_mm"):
        flags += ["--tolerance-mm", kw["tolerance_mm"]]
    out = tmp_path / "fit.json"
    run_mocap("fit", str(path), "-o", out, *flags)
    r = mocap.fit(quiet_read(path), **kw)
    assert r.to_json() == out.read_text()
    return r, json.loads(out.read_text())


def test_fit_sample_json_and_arrays(tmp_path):
    r, cli = check_fit(SAMPLE, tmp_path)
    assert list(r) == [m["name"] for m in cli["markers"]]
    for m in cli["markers"]:
        f = r[m["name"]]
        assert f.segments == m["segments"] and f.tolerance_mm == m["tolerance_mm"]
        assert f.max_error_mm == m["max_error_mm"] and f.outlier_frames == m["outlier_frames"]
        assert len(f.pieces) == len(m["pieces"])
        for piece, p in zip(f.pieces, m["pieces"]):
            assert piece.first_frame == p["first_frame"]
            assert piece.path["knots"].tolist() == p["path"]["knots"]
            assert piece.path["control_points_mm"].tolist() == p["path"]["control_points_mm"]
            assert piece.graph["knots_s"].tolist() == p["graph"]["knots_s"]
            assert piece.graph["control_points_mm"].tolist() == p["graph"]["control_points_mm"]


def test_fit_positions_are_the_resampled_take(tmp_path):
    # mocap fit --resampled writes P(t) at the input's frames; MarkerFit.position gives it.
    out = tmp_path / "resampled.csv"
    run_mocap("fit", str(SAMPLE), "-o", tmp_path / "f.json", "--resampled", out)
    take = mocap.read(str(SAMPLE))
    r = mocap.fit(take)
    cli = mocap.read(out)
    import numpy as np
    for k, name in enumerate(take.names):
        p = r[name].position(take.times)
        assert np.array_equal(p, cli.marker(name), equal_nan=True), name


def test_fit_tolerance_on_capture(capture_dir, tmp_path):
    check_fit(capture_dir / "opensim_walk_free_01.trc", tmp_path, tolerance_mm=2.0)


def test_edit_sample(tmp_path):
    out_cli = tmp_path / "cli.csv"
    report = tmp_path / "r.json"
    run_mocap("edit", str(SAMPLE), "--edits", str(SAMPLE_EDITS), "-o", out_cli, "--report", report)
    take = mocap.read(str(SAMPLE))
    edits = json.loads(SAMPLE_EDITS.read_text())["edits"]
    for given in (edits, str(SAMPLE_EDITS)):
        edited, rep = mocap.edit(take, given)
        edited.write(tmp_path / "py.csv")
        assert same_bytes(out_cli, tmp_path / "py.csv")
        cli = json.loads(report.read_text())
        assert rep["edits"] == cli["edits"] and rep["frame_count"] == cli["frame_count"]
    # --first 2: only the first two edits.
    run_mocap("edit", str(SAMPLE), "--edits", str(SAMPLE_EDITS), "-o", out_cli, "--first", 2)
    edited, _ = mocap.edit(take, edits, first=2)
    edited.write(tmp_path / "py.csv")
    assert same_bytes(out_cli, tmp_path / "py.csv")


# A BVH take's skeleton edits (a rotate, an IK move, a timing edit of every joint): the
# module runs the function `mocap edit` runs, so both write the same bytes for a marker
# format and for BVH, and the same report but for the output's name. (A copy of the edit
# loop in the module once wrote the rotate and the IK move as if they were not there.)
BVH_EDITS = {"edits": [
    {"op": "rotate", "markers": ["LeftKnee"], "time_s": 1.0, "range_s": [0.5, 1.5],
     "angle_deg": 30, "axis": [1, 0, 0]},
    {"op": "spatial_translate", "markers": ["RightAnkle"], "time_s": 2.0,
     "range_s": [1.5, 2.5], "delta_mm": [0, 60, 0]},
    {"op": "time_scale", "range_s": [3, 4], "factor": 1.5}]}


def test_edit_of_a_skeleton_matches_mocap_edit(tmp_path, capture_dir):
    bvh = capture_dir / "cmu_131_01.bvh"
    take = quiet_read(bvh)
    edits = tmp_path / "edits.json"
    edits.write_text(json.dumps(BVH_EDITS))
    for ext, fmt in (("trc", None), ("bvh", "bvh")):
        out_cli, out_py = tmp_path / ("cli." + ext), tmp_path / ("py." + ext)
        report = tmp_path / ("cli_%s.json" % ext)
        run_mocap("edit", str(bvh), "--edits", edits, "-o", out_cli, "--report", report)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            edited, rep = mocap.edit(take, str(edits), output_format=fmt)
            edited.write(out_py)
        cli_bytes, py_bytes = out_cli.read_bytes(), out_py.read_bytes()
        if ext == "trc":  # the first line names the file
            cli_bytes, py_bytes = cli_bytes.split(b"\n", 1)[1], py_bytes.split(b"\n", 1)[1]
        assert cli_bytes == py_bytes, ext
        cli = json.loads(report.read_text())
        cli["output"] = rep["output"]
        assert rep == cli, ext
        assert rep["edits"][0]["rotate"]["frames_solved"] > 0
        assert rep["edits"][1]["ik"]["frames_solved"] > 0
    # The turn reached the output: the knee's child moved, by more than any refit would.
    import numpy as np
    moved = np.nanmax(np.abs(edited.marker("LeftAnkle")[:100] - take.marker("LeftAnkle")[:100]))
    assert moved > 10.0, moved


def test_edit_keeps_every_untouched_sample(tmp_path, capture_dir):
    """One move of one marker: every other marker and every frame outside the range is the
    input's sample exactly, in the module's take and in the file it writes; from_fit=True
    gives the fit (the old output) instead."""
    import numpy as np
    take = quiet_read(capture_dir / "opensim_walk_free_01.trc")
    name = take.names[0]
    t = take.times
    lo, hi = t[0] + 0.5 * (t[-1] - t[0]) - 0.25, t[0] + 0.5 * (t[-1] - t[0]) + 0.25
    edits = [{"op": "spatial_translate", "markers": [name], "time_s": 0.5 * (lo + hi),
              "range_s": [lo, hi], "delta_mm": [0, 0, 25]}]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        edited, _ = mocap.edit(take, edits)
        smooth, _ = mocap.edit(take, edits, from_fit=True)
    edited.write(tmp_path / "out.trc")
    back = quiet_read(tmp_path / "out.trc")
    inside = (t > lo) & (t < hi)
    for got in (edited, back):
        for n in take.names:
            a, b = np.asarray(take.marker(n)), np.asarray(got.marker(n))
            keep = ~inside if n == name else np.ones(len(t), bool)
            assert np.array_equal(a[keep], b[keep], equal_nan=True), n
        moved = np.asarray(got.marker(name))[inside] - np.asarray(take.marker(name))[inside]
        assert np.nanmax(moved[:, 2]) > 20.0
    others = [n for n in take.names if n != name]
    assert any(not np.array_equal(np.asarray(take.marker(n)), np.asarray(smooth.marker(n)),
                                  equal_nan=True) for n in others)


def test_resample(tmp_path, capture_dir):
    for path, rate in ((SAMPLE, 50.0), (capture_dir / "btk_Gait.c3d", 200.0),
                       (capture_dir / "opensim_walk_free_01.trc", 100.0)):
        out_cli, out_py = outputs(tmp_path, "out" + path.suffix)
        run_mocap("resample", str(path), "-o", out_cli, "--rate", rate)
        out = mocap.resample(quiet_read(path), rate)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            out.write(out_py)
        assert same_bytes(out_cli, out_py), path


def test_plot_files_match(tmp_path):
    run_mocap("plot", str(SAMPLE), "--out", tmp_path / "cli", "--marker", "RHAND")
    files = mocap.plot(mocap.read(str(SAMPLE)), tmp_path / "py", markers=["RHAND"])
    assert files[-1].endswith(".html")
    for f in files:
        name = f.rsplit("/", 1)[1]
        assert same_bytes(tmp_path / "cli" / name, tmp_path / "py" / name), name


def test_plot_with_edits_matches(tmp_path, capture_dir):
    run_mocap("plot", str(SAMPLE), "--out", tmp_path / "cli", "--edits", str(SAMPLE_EDITS),
              "--first", 3)
    edits = json.loads(SAMPLE_EDITS.read_text())
    files = mocap.plot(mocap.read(str(SAMPLE)), tmp_path / "py", edits=edits, first=3)
    for f in files:
        name = f.rsplit("/", 1)[1]
        assert same_bytes(tmp_path / "cli" / name, tmp_path / "py" / name), name
    # A BVH take: the skeleton after a time scale, as `mocap edit -o OUT.bvh` writes it.
    bvh = str(capture_dir / "cmu_131_01.bvh")
    scale = tmp_path / "scale.json"
    scale.write_text(json.dumps({"edits": [{"op": "time_scale", "factor": 1.5,
                                            "range_s": [2.0, 3.0]}]}))
    run_mocap("plot", bvh, "--out", tmp_path / "cli_bvh", "--edits", scale, "--marker", "Head")
    files = mocap.plot(quiet_read(bvh), tmp_path / "py_bvh", edits=str(scale), markers=["Head"])
    for f in files:
        name = f.rsplit("/", 1)[1]
        assert same_bytes(tmp_path / "cli_bvh" / name, tmp_path / "py_bvh" / name), name


def test_render_path_image():
    take = mocap.read(str(SAMPLE))
    img = mocap.render_path(take, ["RHAND"], width_px=480, height_px=320, time_s=4.0)
    assert img.shape == (320, 480, 3) and img.dtype.name == "uint8"
    assert (img < 250).any() and (img == 255).any()  # ink on a white background


def test_batch_matches_cli(tmp_path):
    shoot = tmp_path / "shoot"
    (shoot / "day").mkdir(parents=True)
    shutil.copy(SAMPLE, shoot / "a.csv")
    shutil.copy(SAMPLE, shoot / "day" / "b.csv")
    run_mocap("batch", shoot, "-o", tmp_path / "cli", "-j", 2, "-q")
    rows = mocap.batch(shoot, tmp_path / "py", jobs=2)
    assert [r["status"] for r in rows] == ["cleaned", "cleaned"]
    for rel in ("a.csv", "day/b.csv"):
        assert same_bytes(tmp_path / "cli" / rel, tmp_path / "py" / rel)
    cli_rows = json.loads((tmp_path / "cli" / "batch_summary.json").read_text())["takes"]
    strip = lambda r: {k: v for k, v in r.items() if k not in ("seconds", "output")}
    assert [strip(r) for r in rows] == [strip(r) for r in cli_rows]
    # Up to date: a second run skips both.
    assert [r["status"] for r in mocap.batch(shoot, tmp_path / "py")] == ["skipped"] * 2


def test_fit_warnings_are_the_tools(tmp_path):
    r = run_mocap("fit", str(SAMPLE), "-o", tmp_path / "f.json", "--tolerance-mm", 0.3)
    prefix = "mocap fit: warning: "
    cli = [l[len(prefix):] for l in r.stderr.splitlines() if l.startswith(prefix)]
    assert cli, r.stderr
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mocap.fit(mocap.read(str(SAMPLE)), tolerance_mm=0.3)
    assert [str(w.message) for w in caught] == cli
