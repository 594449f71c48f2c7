"""`cmake --install` of the python component gives a package that works outside the build tree, with its own
copy of the robot data."""
import os
import subprocess
import sys

import pytest

SCRIPT = """
import cdpr, numpy as np
print(cdpr.__file__)
print(cdpr.robot.data_path("cogiro"))
r = cdpr.robot.load("cogiro")
print(r.cable_count, float(cdpr.cable.evaluate(100.0, 10.0, 0.0, 1.0, 1e9, 1).unstrained_length))
"""


def test_installed_package_imports_and_finds_its_robots(tmp_path):
    build = os.environ.get("CDPR_BUILD_DIR")
    if not build:
        pytest.skip("CDPR_BUILD_DIR not set: no build tree to install from")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--component", "python", "--prefix", str(prefix)], check=True,
                   capture_output=True, timeout=120)
    site = prefix / "lib" / "python3" / "dist-packages"
    env = dict(os.environ, PYTHONPATH=str(site), PYTHONDONTWRITEBYTECODE="1")
    out = subprocess.run([sys.executable, "-c", SCRIPT], env=env, cwd=tmp_path, capture_output=True, text=True,
                         timeout=60, check=True).stdout.splitlines()
    assert out[0] == str(site / "cdpr" / "__init__.py")
    assert out[1] == str(site / "cdpr" / "data" / "cogiro.json")
    # 10.0041672 m: the symmetric catenary of cable_eval_cli (host_sim/tools/cable_eval/CMakeLists.txt).
    assert out[2].split()[0] == "8" and out[2].split()[1].startswith("10.004167")
