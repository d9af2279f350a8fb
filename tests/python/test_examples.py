# The scripts in examples/ run on the bundled take and do what they say.
import shutil
import subprocess
import sys

import mocap
from conftest import SAMPLE, SOURCE_DIR


def run_example(name, *args):
    r = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / name), *map(str, args)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_clean_folder(tmp_path):
    (tmp_path / "shoot").mkdir()
    shutil.copy(SAMPLE, tmp_path / "shoot" / "a.csv")
    out = run_example("clean_folder.py", tmp_path / "shoot", "-o", tmp_path / "clean", "-j", 1)
    assert "1 of 1 takes clean" in out
    assert (tmp_path / "clean" / "a.csv").is_file()


def test_foot_reach(tmp_path):
    out = run_example("foot_reach.py", SAMPLE, "RHAND", 6.0, 7000, 500, 0, "-o",
                      tmp_path / "reach.csv")
    after = float(out.split(" mm from the target before, ")[1].split(" mm after")[0])
    assert after < 2.0, out  # the written frames, refitted, land on the target
    assert mocap.read(tmp_path / "reach.csv").names == mocap.read(SAMPLE).names


def test_compare_speeds(tmp_path):
    slow = tmp_path / "slow.csv"
    mocap.resample(mocap.read(SAMPLE), 60.0).write(slow)
    out = run_example("compare_speeds.py", SAMPLE, slow, "TOOL", "-o", tmp_path / "c.png")
    assert out.count("median") == 2
    assert (tmp_path / "c.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
