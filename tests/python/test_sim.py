"""cdpr.sim.run against cdpr_sim --json: the same fields with the same values (the timing fields, which
measure the machine, aside), the log against cdpr_sim's log.csv, and the overrides refused before a run."""
import json
import os

import numpy as np
import pytest

import cdpr
from conftest import SHORT_RUN, run_cli


def cdpr_sim_json(args, out_dir):
    # Exit 0, 1 (faults) and 3 (degraded) all print a summary; the comparison is of the summaries.
    return json.loads(run_cli("cdpr_sim", list(args) + ["--json", "--quiet", "--out", str(out_dir)], expect_rc=None))


def without_timing(summary):
    return {k: v for k, v in summary.items() if k not in cdpr.sim.TIMING_FIELDS and k != "log"}


@pytest.mark.parametrize("scenario", ["cogiro-trajectory", "camera-robot"])
def test_run_equals_cdpr_sim_json_field_for_field(scenario, tmp_path):
    expected = cdpr_sim_json(["--scenario", scenario], tmp_path)
    got = cdpr.sim.run(scenario, log=True)
    assert list(got.keys())[:-1] == list(expected.keys())  # the same fields in the same order, then "log"
    assert without_timing(got) == without_timing(expected)
    for field in cdpr.sim.TIMING_FIELDS:
        assert field in got
    # The log: cdpr_sim's log.csv, column for column (the same writer; %.6f text read back the same way).
    with open(os.path.join(tmp_path, "log.csv"), encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    table = np.loadtxt(os.path.join(tmp_path, "log.csv"), delimiter=",", skiprows=1)
    assert list(got["log"]) == header
    for k, name in enumerate(header):
        np.testing.assert_array_equal(got["log"][name], table[:, k], err_msg=name)


def test_overrides_equal_the_command_line_options(tmp_path):
    """seed, feedback, platform, mass_kg and the tolerance sample, against the cdpr_sim options that set them
    (mass_kg through a scenario file, which is how cdpr_sim takes it)."""
    scenario, _path = cdpr.sim.scenario_source("cogiro-trajectory")
    scenario.update(SHORT_RUN, mass_kg=450)
    path = tmp_path / "short.json"
    path.write_text(json.dumps(scenario))
    expected = cdpr_sim_json(["--scenario", str(path), "--seed", "7", "--feedback", "planned", "--platform",
                              "quasi-static", "--tolerance-sample", "3"], tmp_path)
    got = cdpr.sim.run("cogiro-trajectory", seed=7, feedback="planned", platform="quasi-static",
                       tolerance_sample=3, mass_kg=450, **SHORT_RUN)
    expected["scenario"] = got["scenario"]  # the file's name is the scenario's name: the rest must agree
    assert without_timing(got) == without_timing(expected)
    assert got["tolerance_sample"]["seed"] == 3 and got["mass_kg"] == 450 and got["feedback"] == "planned"


@pytest.fixture
def no_run(monkeypatch):
    """Fails the test if a simulation starts."""
    calls = []
    monkeypatch.setattr(cdpr.sim._core, "run", lambda *a: calls.append(a) or pytest.fail("a run started"))
    return calls


def test_unknown_override_is_refused_naming_the_key_before_anything_runs(no_run):
    with pytest.raises(cdpr.CdprError, match=r"unknown override 'mass_kgg'.*did you mean 'mass_kg'"):
        cdpr.sim.check_overrides("cogiro-trajectory", {"mass_kgg": 400})
    assert no_run == []


@pytest.mark.parametrize("key, value, message", [
    ("seed", -1, r"seed=-1: want a whole number 0\.\.18446744073709551615"),
    ("seed", 2**64, r"seed=18446744073709551616"),
    ("tolerance_sample", 1.5, r"tolerance_sample=1\.5"),
    ("control_rate_hz", 99.9, r"control_rate_hz=99\.9: want a number of Hz in \[100, 10000\]"),
    ("exchange_rate_hz", float("nan"), r"exchange_rate_hz=nan"),
    ("feedback", "sideways", r"feedback.*sideways"),
    ("mass_kg", -5, r"mass_kg"),
])
def test_bad_override_values_are_refused_naming_them(key, value, message, no_run):
    with pytest.raises(cdpr.CdprError, match=message):
        cdpr.sim.run("cogiro-trajectory", **{key: value})


def test_edges_of_the_run_overrides_are_accepted(no_run):
    cdpr.sim.check_overrides("cogiro-trajectory", {"seed": 0, "tolerance_sample": 2**64 - 1,
                                                   "control_rate_hz": 100, "exchange_rate_hz": 1000})


def test_a_run_that_cannot_start_raises_its_reason():
    with pytest.raises(cdpr.sim.SimError, match="max_duration_s") as e:
        cdpr.sim.run("cogiro-trajectory", max_duration_s=1)
    assert e.value.status == "run_failed"


def test_scenario_that_is_not_there_names_it():
    with pytest.raises(cdpr.CdprError, match="no-such-scenario"):
        cdpr.sim.run("no-such-scenario")
