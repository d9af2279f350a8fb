# The session of docs/python.md runs as it stands, from a folder holding the project's data/.
import os
import re
import subprocess
import sys

import mocap
from conftest import SOURCE_DIR


def test_python_md_session(tmp_path):
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    code = re.search(r"## A session.*?```python\n(.*?)```", text, re.S).group(1)
    os.symlink(SOURCE_DIR / "data", tmp_path / "data")
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(mocap.__file__)))
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    assert "['LASI', 'RASI', 'RHAND', 'TOOL', 'FLOOR']" in r.stdout
    assert (tmp_path / "clean.c3d").is_file() and (tmp_path / "reached.trc").is_file()
    assert "'cleaned'" in r.stdout
