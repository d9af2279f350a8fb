# Bad input raises ValueError, a file that cannot be read or written OSError, each with the
# message `mocap` prints (after its "mocap <command>: " prefix).
import json

import numpy as np
import pytest

import mocap
from conftest import SAMPLE, cli_error, run_mocap


def test_missing_file_is_oserror(tmp_path):
    missing = str(tmp_path / "none.csv")
    with pytest.raises(OSError) as e:
        mocap.read(missing)
    assert str(e.value) == cli_error(run_mocap("fit", missing, "-o", tmp_path / "f.json",
                                               check=False), "fit")


def test_bad_file_is_valueerror(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("frame,time,A_x,A_y,A_z\n0,0,1,2,x\n")
    with pytest.raises(ValueError) as e:
        mocap.read(str(bad))
    assert str(e.value) == cli_error(run_mocap("fit", str(bad), "-o", tmp_path / "f.json",
                                               check=False), "fit")


def test_bad_units():
    with pytest.raises(ValueError, match="not a unit"):
        mocap.read(SAMPLE, units="furlongs")
    with pytest.raises(ValueError, match="bvh_unit_mm"):
        mocap.read(SAMPLE, bvh_unit_mm=-1.0)


def test_bad_clean_option_has_the_config_message(tmp_path):
    take = mocap.read(SAMPLE)
    with pytest.raises(ValueError) as e:
        mocap.clean(take, tolerance=1.0)
    config = tmp_path / "c.json"
    config.write_text(json.dumps({"tolerance": 1.0}))
    cli = cli_error(run_mocap("clean", str(SAMPLE), "-o", tmp_path / "o.csv", "--config", config,
                              check=False), "clean")
    assert str(e.value) == cli.replace(str(config), "options")
    # A key that is a flag of `mocap clean` has the flag's rule and words.
    with pytest.raises(ValueError, match="^max_gap_s: '-1.0' is not a finite number >= 0$"):
        mocap.clean(take, max_gap_s=-1.0)
    with pytest.raises(ValueError, match="'outlier_sigmas' must be a non-negative number"):
        mocap.clean(take, outlier_sigmas=-1.0)


def test_bad_edit_names_the_edit(tmp_path):
    take = mocap.read(str(SAMPLE))
    edits = [{"op": "temporal_translate", "markers": ["LASI"], "time_s": 2.0,
              "delta_mm": 90000, "range_s": [1.5, 2.5]}]
    with pytest.raises(ValueError) as e:
        mocap.edit(take, edits)
    path = tmp_path / "e.json"
    path.write_text(json.dumps({"edits": edits}))
    cli = cli_error(run_mocap("edit", str(SAMPLE), "--edits", path, "-o", tmp_path / "o.csv",
                              check=False), "edit")
    assert str(e.value) == cli.replace(str(path), "edits")
    assert "run backwards" in str(e.value)
    with pytest.raises(ValueError, match="delta_mm_per_s"):
        mocap.edit(take, [{"op": "velocity", "time_s": 1.0, "range_s": [0.5, 1.5]}])
    with pytest.raises(ValueError, match="no marker named|not a marker|NOPE"):
        mocap.edit(take, [{"op": "time_scale", "markers": ["NOPE"], "factor": 2,
                           "range_s": [1, 2]}])


def test_fit_marker_errors():
    take = mocap.read(str(SAMPLE))
    with pytest.raises(ValueError, match="no marker named 'NOPE'"):
        mocap.fit(take, ["NOPE"])
    with pytest.raises(ValueError, match="tolerance_mm"):
        mocap.fit(take, tolerance_mm=float("nan"))


def test_write_errors(tmp_path):
    take = mocap.read(SAMPLE)
    with pytest.raises(OSError):
        take.write(tmp_path / "missing" / "t.csv")
    with pytest.raises(ValueError):
        take.write(tmp_path / "t.xyz")
    with pytest.raises(ValueError):  # a BVH only from a BVH take
        take.write(tmp_path / "t.bvh")


def test_batch_usage_errors(tmp_path):
    with pytest.raises(ValueError, match="is a take"):
        mocap.batch(str(SAMPLE), tmp_path / "o")
    with pytest.raises(ValueError, match="not a unit"):
        mocap.batch(str(SAMPLE.parent), tmp_path / "o", units="furlongs")
    assert not (tmp_path / "o").exists()
    with pytest.raises(ValueError, match="--shard 4/4"):
        mocap.batch(str(SAMPLE.parent), tmp_path / "o", shard="4/4")


def test_times_must_be_numbers():
    f = mocap.fit(mocap.read(SAMPLE), ["FLOOR"])["FLOOR"]
    with pytest.raises((TypeError, ValueError)):
        f.position("soon")
    assert f.position(np.zeros((2, 2))).shape == (2, 2, 3)
