"""Shared fixtures of the cdpr Python tests: the CLIs whose outputs the bindings must reproduce.

CTest (tests/python/CMakeLists.txt) passes each CLI's path in an environment variable and the package's build
folder in PYTHONPATH. Run by hand: PYTHONPATH=build/host/host_sim/python CDPR_BUILD_DIR=build/host
/usr/bin/python3 -m pytest tests/python
"""
import json
import os
import subprocess

import pytest

_CLIS = {
    "cable_eval": ("CDPR_CABLE_EVAL", "host_sim/tools/cable_eval/cable_eval"),
    "catenary": ("CDPR_CATENARY_CLI", "host_sim/tools/catenary_cli/catenary"),
    "tension_compare": ("CDPR_TENSION_COMPARE", "host_sim/tension/tension_compare"),
    "model_compare": ("CDPR_MODEL_COMPARE", "host_sim/model_compare/model_compare"),
    "cdpr_sim": ("CDPR_SIM", "host_sim/sim/cdpr_sim"),
}


def cli_path(name):
    variable, relative = _CLIS[name]
    path = os.environ.get(variable) or os.path.join(os.environ.get("CDPR_BUILD_DIR", "build/host"), relative)
    if not os.access(path, os.X_OK):
        # Under CTest the variable is always set: a missing tool there is a failure, not a skip.
        if variable in os.environ:
            pytest.fail(f"{variable}={path} is not an executable")
        pytest.skip(f"{name} not built at {path} (set {variable} or CDPR_BUILD_DIR)")
    return path


def run_cli(name, args, stdin=None, expect_rc=0):
    """The CLI's stdout; expect_rc=None accepts any exit code."""
    p = subprocess.run([cli_path(name)] + [str(a) for a in args], input=stdin, capture_output=True, text=True,
                       timeout=120, check=False)
    assert expect_rc is None or p.returncode == expect_rc, f"{name} {args}: exit {p.returncode}\n{p.stdout}\n{p.stderr}"
    return p.stdout


# A short CoGiRo run for the sweep and override tests: one 0.3 m move, short holds (about 2.5 s simulated).
SHORT_RUN = {"waypoints_com_m": [[0.0, 0.0, 1.0], [0.3, 0.0, 1.1]], "end_hold_s": 0.2, "start_hold_s": 0.3}


@pytest.fixture(scope="session")
def cogiro():
    import cdpr
    return cdpr.robot.load("cogiro")


@pytest.fixture(scope="session")
def camera_robot():
    import cdpr
    return cdpr.robot.load("camera_robot")


def robot_json(name):
    """The shipped robot file's raw JSON, for checks against the loader."""
    import cdpr
    with open(cdpr.robot.data_path(name), encoding="utf-8") as f:
        return json.load(f)
