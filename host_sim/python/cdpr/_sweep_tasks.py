"""What a cdpr.sweep worker runs for one item: a module of its own (not cdpr.sweep, which `python3 -m cdpr.sweep`
runs as __main__) so that Dask pickles the functions by reference and every worker imports the same code.
Each function returns its row and never raises: an error becomes the row's "error" text."""
import json
import sys
import time
import traceback

from . import sim


def _flatten(prefix, value, out):
    """Nested summary fields as columns "a.b"; lists (tensions, faults, ...) as their JSON text."""
    if isinstance(value, dict):
        for k, v in value.items():
            _flatten(f"{prefix}.{k}" if prefix else k, v, out)
    elif isinstance(value, list):
        out[prefix] = json.dumps(value)
    else:
        out[prefix] = value


def error_text(e):
    """An exception as one line: its type, its message and where it was raised."""
    where = traceback.extract_tb(e.__traceback__)[-1] if e.__traceback__ else None
    at = f" (at {where.filename.rsplit('/', 1)[-1]}:{where.lineno})" if where else ""
    return f"{type(e).__name__}: {e}{at}"


def summary_columns(summary, parameters):
    """The summary's fields as columns; a field named like a parameter gets the prefix "result." so that
    neither is lost."""
    flat = {}
    _flatten("", summary, flat)
    return {(f"result.{k}" if k in parameters else k): v for k, v in flat.items()}


def simulation_row(scenario, parameters):
    """One simulation sample: its parameters, exit_code, the summary's fields and error ("" when it ran and
    its summary names no error)."""
    row = dict(parameters)
    try:
        rc, summary = sim.run_with_exit_code(scenario, **parameters)
    except Exception as e:  # noqa: BLE001 - the sample's row keeps the reason
        row.update(exit_code=None, error=error_text(e))
        return row
    row["exit_code"] = rc
    row.update(summary_columns(summary, parameters))
    row["error"] = summary.get("error") or ""
    return row


def _montecarlo_module(scripts_dir):
    if scripts_dir not in sys.path:
        sys.path.insert(0, scripts_dir)
    import robustness_montecarlo  # noqa: PLC0415 - from the checkout, found at run time
    return robustness_montecarlo


def _calibration_module(scripts_dir):
    if scripts_dir not in sys.path:
        sys.path.insert(0, scripts_dir)
    import calibration_montecarlo  # noqa: PLC0415 - from the checkout, found at run time
    return calibration_montecarlo


def calibration_row(seed, tool, extra, scripts_dir):
    """One self-calibration draw as scripts/calibration_montecarlo.py makes it (the tool's "calibration"
    object), with its seed and error ("" when it ran)."""
    try:
        row = _calibration_module(scripts_dir).draw(tool, seed, extra)
    except Exception as e:  # noqa: BLE001 - the draw's row keeps the reason
        return {"seed": seed, "status": "error", "error": error_text(e)}
    flat = {}
    _flatten("", row, flat)
    return {"seed": seed, **flat, "error": ""}


def montecarlo_row(seed, robot_key, scripts_dir):
    """One tolerance draw in both feedback modes, in this process, as robustness_montecarlo.make_row makes it
    from cdpr_sim runs (same columns, same targets)."""
    mc = _montecarlo_module(scripts_dir)
    robot = mc.ROBOTS[robot_key]
    results = {}
    for mode in mc.MODES:
        result = mc.RunResult(command=mc.sim_command(mc.DEFAULT_SIM_RELATIVE, robot.scenario, mode, seed))
        start = time.monotonic()
        try:
            result.exit_code, result.summary = sim.run_with_exit_code(robot.scenario, feedback=mode,
                                                                      tolerance_sample=seed, seed=seed)
            mc.judge_run(result)
        except Exception as e:  # noqa: BLE001 - the sample's row keeps the reason
            result.error = error_text(e)
        result.wall_s = time.monotonic() - start
        results[mode] = result
    return mc.make_row(seed, robot, results, mc.DEFAULT_SIM_RELATIVE)


def workspace_rows(robot_name, points, rotation_deg, mass):
    """The rows of the workspace map's poses at one orientation (cdpr.workspace); error "" or why the pose
    raised."""
    from . import robot, workspace  # noqa: PLC0415 - only the workspace study needs them
    r = robot.load(robot_name)
    rows = []
    for p in points:
        try:
            row = workspace.evaluate_pose(r, p, rotation_deg, mass)
            row["error"] = ""
        except Exception as e:  # noqa: BLE001 - the pose's row keeps the reason
            row = {"x_m": p[0], "y_m": p[1], "z_m": p[2], "roll_deg": rotation_deg[0], "pitch_deg": rotation_deg[1],
                   "yaw_deg": rotation_deg[2], "status": "error", "error": error_text(e)}
        rows.append(row)
    return rows
