# `cmake --install` puts the package where Debian's python3 finds it below the prefix
# (MOCAP_PYTHON_INSTALL_DIR, lib/python3.X/dist-packages), and it imports from there.
import os
import subprocess
import sys

import pytest


def test_installed_package_imports(tmp_path):
    build = os.environ.get("MOCAP_BUILD_DIR")
    rel = os.environ.get("MOCAP_PYTHON_INSTALL_DIR")
    if not build or not rel:
        pytest.skip("run by CTest (MOCAP_BUILD_DIR, MOCAP_PYTHON_INSTALL_DIR)")
    subprocess.run(["cmake", "--install", build, "--prefix", str(tmp_path), "--component",
                    "python"], check=True, capture_output=True)
    site = tmp_path / rel
    assert (site / "mocap" / "__init__.pyi").is_file() and (site / "mocap" / "py.typed").is_file()
    env = dict(os.environ, PYTHONPATH=str(site))
    r = subprocess.run([sys.executable, "-c", "import mocap; help(mocap); print(mocap.__file__)"],
                       env=env, cwd=tmp_path, capture_output=True, text=True, check=True)
    assert r.stdout.strip().splitlines()[-1].startswith(str(site))
