# mocap.read, mocap.Take: arrays, views, round trips, info() against `mocap info --json`.
import json
import warnings

import numpy as np
import pytest

import mocap
from conftest import CAPTURE_TAKES, SAMPLE, run_mocap


def test_read_sample_shapes_and_gaps():
    take = mocap.read(SAMPLE)
    assert take.names == ["LASI", "RASI", "RHAND", "TOOL", "FLOOR"]
    assert take.rate_hz == 120.0
    p = take.positions
    assert p.shape == (take.frame_count, 5, 3) and p.dtype == np.float64
    assert np.isnan(p).any(), "the sample take has gaps"
    assert not p.flags.writeable
    assert take.times[1] - take.times[0] == pytest.approx(1 / 120)


def test_marker_view_aliases_the_take(tmp_path):
    take = mocap.read(SAMPLE)
    v = take.marker("RHAND")
    assert v.shape == (take.frame_count, 3)
    assert not v.flags.owndata  # a view of the track's own memory
    v[10] = [1.0, 2.0, 3.0]
    assert np.array_equal(take.positions[10, 2], [1.0, 2.0, 3.0])
    assert np.array_equal(take.marker(2)[10], [1.0, 2.0, 3.0])
    take.write(tmp_path / "t.csv")
    back = mocap.read(tmp_path / "t.csv")
    assert np.array_equal(back.marker("RHAND")[10], [1.0, 2.0, 3.0])
    # The view keeps the take alive.
    del take, back
    assert v[10, 1] == 2.0


def test_positions_setter_and_copy():
    take = mocap.read(SAMPLE)
    other = take.copy()
    p = take.positions.copy()
    p[:, 0, 0] += 5.0
    take.positions = p
    assert np.array_equal(take.positions, p, equal_nan=True)
    assert not np.array_equal(other.positions, p, equal_nan=True)
    with pytest.raises(ValueError, match="shape"):
        take.positions = p[:, :2]


def test_take_from_arrays_round_trip(tmp_path):
    t = np.arange(240) / 120.0
    pos = np.stack([np.stack([t * 100, np.sin(t), np.full_like(t, 5.0 * k)], axis=1)
                    for k in range(3)], axis=1)
    pos[50:60, 1] = np.nan
    take = mocap.Take(pos, ["A", "B", "C"], 120.0)
    for ext in ("csv", "trc", "c3d"):
        take.write(tmp_path / ("a." + ext))
        back = mocap.read(tmp_path / ("a." + ext))
        assert back.names == ["A", "B", "C"]
        assert np.allclose(back.positions, pos, atol=1e-3, equal_nan=True), ext
    with pytest.raises(ValueError, match="names"):
        mocap.Take(pos, ["A"], 120.0)
    with pytest.raises(ValueError):
        mocap.Take(pos, ["A", "B", "C"], -1.0)


def test_info_is_mocap_info_json():
    take = mocap.read(str(SAMPLE))
    cli = json.loads(run_mocap("info", str(SAMPLE), "--json").stdout)
    assert take.info() == cli


def test_info_on_capture_files(capture_dir):
    for name in CAPTURE_TAKES:
        path = str(capture_dir / name)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the readers' warnings are in the info too
            take = mocap.read(path)
        assert take.info() == json.loads(run_mocap("info", path, "--json").stdout), name
