"""One simulation run in this process: the lockstep simulation of host_sim/sim (cdpr_sim's), on the in-process
bus with the winch controllers in this process, its summary as a dict with exactly the fields and values of
`cdpr_sim --json` (docs/simulation.md). The run holds no GIL, so threads can run other work meanwhile.

  cdpr.sim.run("cogiro-trajectory", feedback="planned", seed=3)
  cdpr.sim.run("feedback-main", tolerance_sample=7, seed=7, log=True)["log"]["tension_1_n"]

`scenario`: a built-in name (`cdpr_sim --help` lists them), a scenario JSON file, or a dict of the same form.
Overrides: RUN_OVERRIDES (cdpr_sim's --seed, --tolerance-sample, --rate, --control-rate,
--no-stiffness-calibration) or any top-level key of a scenario file (mass_kg, feedback, platform, model,
tolerances, end_hold_s, ...: docs/simulation.md), which the scenario loader checks as it checks a file's.
A key that is neither, or a value the loader refuses, raises CdprError naming it before anything runs.
"""
import json
import math
import os
import tempfile

import numpy as np

from . import _arrays
from ._core import sim as _core

# The overrides that are not scenario-file keys: how cdpr_sim's command line changes a run (with its ranges).
RUN_OVERRIDES = ("seed", "tolerance_sample", "exchange_rate_hz", "control_rate_hz", "no_stiffness_calibration")
_SEED_MAX = 2**64 - 1
# The summary fields that measure this machine's speed, not the run: they differ between two runs of the same
# sample (everything else is the same, bytes included, for the same scenario, overrides and seed).
TIMING_FIELDS = ("wall_s", "realtime_factor", "time_split_s")


class SimError(_arrays.CdprError):
    """A scenario or override that does not load (status "bad_input"), or a run that could not start
    ("run_failed": its summary's error)."""


def scenario_source(scenario):
    """(the scenario as a dict, the name its messages and relative paths go by) for a built-in name, a file
    path or a dict."""
    if isinstance(scenario, dict):
        return dict(scenario), scenario.get("name", "scenario")
    if not isinstance(scenario, (str, os.PathLike)):
        raise SimError(f"cdpr.sim: scenario={scenario!r}: want a built-in name, a JSON file or a dict",
                       "bad_input")
    path = _core.builtin_scenario_path(str(scenario)) or os.fspath(scenario)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise SimError(f"cdpr.sim: scenario '{scenario}': not a built-in scenario, and as a file: {e}",
                       "bad_input") from None
    try:
        loaded = json.loads(text)
    except json.JSONDecodeError as e:
        raise SimError(f"cdpr.sim: scenario '{path}': not JSON ({e})", "bad_input") from None
    if not isinstance(loaded, dict):
        raise SimError(f"cdpr.sim: scenario '{path}': not a JSON object", "bad_input")
    return loaded, path


def _whole(key, value, low, high):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not low <= int(value) <= high:
        raise SimError(f"cdpr.sim: {key}={value!r}: want a whole number {low}..{high}", "bad_input")
    return int(value)


def _rate(key, value, low, high):
    ok = (not isinstance(value, bool) and isinstance(value, (int, float, np.integer, np.floating))
          and math.isfinite(value) and low <= value <= high)
    if not ok:
        raise SimError(f"cdpr.sim: {key}={value!r}: want a number of Hz in [{low:g}, {high:g}]", "bad_input")
    return float(value)


def _run_overrides(overrides):
    o = _core.RunOverrides()
    if "seed" in overrides:
        o.seed = _whole("seed", overrides["seed"], 0, _SEED_MAX)
    if "tolerance_sample" in overrides:
        o.tolerance_sample = _whole("tolerance_sample", overrides["tolerance_sample"], 0, _SEED_MAX)
    # cdpr_sim's --rate and --control-rate ranges
    if "exchange_rate_hz" in overrides:
        o.exchange_rate_hz = _rate("exchange_rate_hz", overrides["exchange_rate_hz"], 1, 1000)
    if "control_rate_hz" in overrides:
        o.control_rate_hz = _rate("control_rate_hz", overrides["control_rate_hz"], 100, 10000)
    if "no_stiffness_calibration" in overrides:
        value = overrides["no_stiffness_calibration"]
        if not isinstance(value, (bool, np.bool_)):
            raise SimError(f"cdpr.sim: no_stiffness_calibration={value!r}: want True or False", "bad_input")
        o.no_stiffness_calibration = bool(value)
    return o


def _json_value(key, value):
    """A scenario key's value as JSON (numpy scalars and arrays as numbers and lists)."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    try:
        json.dumps(value, allow_nan=False)
    except (TypeError, ValueError):
        raise SimError(f"cdpr.sim: {key}={value!r}: not a value a scenario file can hold", "bad_input") from None
    return value


def _read_log(path):
    """log.csv (host_sim/sim/csv_log.h) as {column: float64 array}."""
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size == 0:
        data = np.zeros((0, len(header)))
    return {name: data[:, k].copy() for k, name in enumerate(header)}


def _prepare(scenario, overrides):
    """(scenario JSON text, source name, run overrides, the keys patched into the scenario); raises SimError
    for a bad run override's value."""
    text, source = scenario_source(scenario)
    run = _run_overrides(overrides)
    patched = [k for k in overrides if k not in RUN_OVERRIDES]
    for key in patched:
        text[key] = _json_value(key, overrides[key])
    return json.dumps(text), source, run, patched


def _refuse(error, patched, what):
    unknown = [k for k in patched if f"unknown key '{k}'" in error]
    if unknown:
        raise SimError(f"cdpr.sim: {what}unknown override '{unknown[0]}': neither a run override "
                       f"({', '.join(RUN_OVERRIDES)}) nor a scenario key: {error}", "bad_input")
    raise SimError(f"cdpr.sim: {what}{error}", "bad_input")


def check_overrides(scenario, overrides, what=""):
    """Raises SimError, as run() would, when the overrides do not fit the scenario; runs nothing. `what`
    prefixes the message (a sweep names the sample)."""
    text, source, _run, patched = _prepare(scenario, overrides)
    error = _core.check_scenario(text, source)
    if error:
        _refuse(error, patched, f"{what}: " if what else "")


def run_with_exit_code(scenario="cogiro-trajectory", log=False, **overrides):
    """(cdpr_sim's exit code, the summary dict): 0 completed without faults, 1 faults, 2 the run could not go
    on (its "error"), 3 completed but degraded (its "failures"). Raises SimError when nothing ran."""
    text, source, run_overrides, patched = _prepare(scenario, overrides)
    error = _core.check_scenario(text, source)  # the loader's refusal before a run is even set up
    if error:
        _refuse(error, patched, "")
    log_dir = tempfile.TemporaryDirectory(prefix="cdpr-sim-") if log else None
    try:
        rc, summary_json, error = _core.run(text, source, run_overrides, log_dir.name if log_dir else "")
        if rc < 0:
            _refuse(error, patched, "")
        summary = json.loads(summary_json)
        if rc == 2 and summary.get("simulated_s", 0) == 0:  # nothing ran: cdpr_sim prints the reason alone
            raise SimError(f"cdpr.sim: {summary.get('error')}", "run_failed")
        if log_dir is not None:
            path = os.path.join(log_dir.name, "log.csv")
            summary["log"] = _read_log(path) if os.path.exists(path) else {}
        return rc, summary
    finally:
        if log_dir is not None:
            log_dir.cleanup()


def run(scenario="cogiro-trajectory", log=False, **overrides):
    """The run's summary: the fields of `cdpr_sim --json` with its values; log=True adds "log", the rows of
    the run's log.csv (docs/simulation.md: one every log_period_s) as {column: numpy array}."""
    return run_with_exit_code(scenario, log=log, **overrides)[1]
