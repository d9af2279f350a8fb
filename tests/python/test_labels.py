# Repeated labels in Python (docs/formats.md, "Repeated labels"): the reader's warning, the
# unique names and marker("RKNE#2") addressing the second point; written back, the file's
# labels.
import warnings

import numpy as np

import mocap

REPEATED = ["RKNE", "RANK", "LKNE", "LANK", "RFOO", "LFOO"]


def test_repeated_labels_warn_and_each_point_has_its_name(capture_dir, tmp_path):
    path = str(capture_dir / "btk_Gait.c3d")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        take = mocap.read(path)
    for label in REPEATED:
        assert sum(("duplicate_label: '%s' is the label of 2 points" % label) in w
                   for w in take.warnings) == 1, label
        assert label in take.names and label + "#2" in take.names
    assert sum("duplicate_label" in str(w.message) for w in caught) == len(REPEATED)
    info = take.info()
    assert [d["label"] for d in info["duplicate_labels"]] == REPEATED
    first, second = take.names.index("RKNE"), take.names.index("RKNE#2")
    assert first < second
    # The second point by its name is the second point, not the first.
    assert np.array_equal(take.marker("RKNE#2"), take.marker(second), equal_nan=True)
    assert not np.array_equal(take.marker("RKNE#2"), take.marker(first), equal_nan=True)
    # A change through that name moves the second point only; written, the labels are the
    # file's and the change reads back at the second point.
    before_first = take.marker("RKNE").copy()
    take.marker("RKNE#2")[:, 2] += 10.0
    assert np.array_equal(take.marker("RKNE"), before_first, equal_nan=True)
    out = str(tmp_path / "out.trc")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        take.write(out)
        again = mocap.read(out)
    assert "RKNE#2" not in open(out).read()
    assert np.allclose(again.marker("RKNE#2"), take.marker("RKNE#2"), equal_nan=True, atol=1e-9)
    assert np.allclose(again.marker("RKNE"), before_first, equal_nan=True, atol=1e-9)


def test_names_given_twice_get_the_rule_of_repeated_labels(tmp_path):
    p = np.zeros((4, 3, 3))
    p[:, 1, 0] = 5.0
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        take = mocap.Take(p, ["A", "A", "B"], 100.0)
    assert take.names == ["A", "A#2", "B"]
    assert any("duplicate_label: 'A'" in str(w.message) for w in caught)
    assert np.array_equal(take.marker("A#2")[:, 0], np.full(4, 5.0))
    out = tmp_path / "t.csv"
    take.write(str(out))
    header = [line for line in out.read_text().splitlines() if line.startswith("frame")][0]
    assert "A#2" not in header and header.count("A_x") == 2


def test_the_edit_report_carries_the_readers_warnings_as_mocap_edit_does(capture_dir):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        take = mocap.read(str(capture_dir / "btk_Gait.c3d"))
    _, report = mocap.edit(take, [])
    assert report["file_warnings"] == take.warnings
    assert sum("duplicate_label" in w for w in report["file_warnings"]) == len(REPEATED)
