# What the Python tests share: where the tool and the data are, and how to run the tool.
# Run by CTest (python.pytest, python.gil) with PYTHONPATH at build/python, or by hand:
#   PYTHONPATH=build/python MOCAP_BIN_DIR=build/bin /usr/bin/python3 -m pytest tests/python
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("MOCAP_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BIN_DIR = Path(os.environ.get("MOCAP_BIN_DIR", SOURCE_DIR / "build" / "bin"))
SAMPLE = SOURCE_DIR / "data" / "sample_take.csv"
SAMPLE_EDITS = SOURCE_DIR / "data" / "sample_edits.json"
CAPTURE_DIR = Path(os.environ.get("MOCAP_CAPTURE_DIR", SOURCE_DIR.parent / "shared" / "data" / "capture"))

# A few real takes of different formats and systems (see ../shared/data/capture/PROVENANCE.md).
CAPTURE_TAKES = ["btk_Gait.c3d", "opensim_walk_free_01.trc", "pyomeca_markers.csv",
                 "cmu_131_01.bvh"]


def run_mocap(*args, check=True):
    """Runs build/bin/mocap; returns the CompletedProcess (text)."""
    r = subprocess.run([str(BIN_DIR / "mocap"), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError("mocap %s failed (%d): %s" % (" ".join(map(str, args)), r.returncode,
                                                          r.stderr))
    return r


def cli_error(r, command):
    """The message the tool printed for a failure, without its 'mocap <command>: ' prefix."""
    prefix = "mocap %s: " % command
    lines = [l for l in r.stderr.splitlines() if l.startswith(prefix) and "warning:" not in l]
    assert lines, r.stderr
    return lines[-1][len(prefix):]


@pytest.fixture
def capture_dir():
    if not CAPTURE_DIR.is_dir():
        if os.environ.get("MOCAP_REQUIRE_CAPTURE_DATA"):
            pytest.fail("the real capture files are missing: %s" % CAPTURE_DIR)
        pytest.skip("no real capture files at %s (they live in ../shared/data/capture beside "
                    "the project)" % CAPTURE_DIR)
    return CAPTURE_DIR
