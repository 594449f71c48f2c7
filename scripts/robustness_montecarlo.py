#!/usr/bin/python3
"""Acceptance by Monte Carlo: N seeded draws of a robot's tolerance envelope, each run with measured and, on
the same draw, planned feedback, evaluated against the acceptance targets.

usage: /usr/bin/python3 scripts/robustness_montecarlo.py --robot cogiro|camera --samples N [--first-seed S]
           [--jobs J] [--out DIR] [--sim PATH] [--timeout S] [--calibrate] [--no-plots]

  --robot       cogiro: CoGiRo's main trajectory with a 5 s end hold for dX at rest (feedback-main), N = 200;
                camera: the camera robot on the dynamic platform (camera-robot-dynamic), target N = 100
  --samples N   how many draws: seeds S .. S+N-1, each used as --tolerance-sample s --seed s for both modes
  --first-seed  S (default 1)
  --jobs J      runs in parallel (default: os.cpu_count())
  --out DIR     output root (default out/montecarlo/<robot>): samples.csv, summary.md, the PNG plots and
                runs/seed-<s>/<mode>/ (each run's log.csv, summary.json = cdpr_sim --json, stderr.txt)
  --sim PATH    the cdpr_sim to run (default: build/host/host_sim/sim/cdpr_sim of this checkout)
  --timeout S   wall-clock limit of one run (default 120 s): a hung run is a failure with its command
  --calibrate   each draw first self-calibrates (the robot's calibration scenario, cogiro-tolerance-calibration:
                the same --tolerance-sample, its events left out), and both runs then use the calibrated robot
                file as the coordinator's and the winches' model (cdpr_sim --model-robot): each cable's EA0,
                each drum's encoder zero and the exit points, as the calibration found them. The calibration's
                own run has --timeout x 10. A draw whose calibration fails or is refused fails every target.
  --reuse-calibrations  with --calibrate: a draw whose calibration is already in DIR (runs/seed-<s>/calibration/,
                its summary.json and calibrated_robot.json, as an earlier run of the same command left them) is
                not calibrated again; its calibration is taken from those files (what it does not depend on may
                change: the runs themselves are made again). A draw without them is calibrated.
  --no-plots    no PNGs (matplotlib is then not needed)

Exit codes: 0 every target passes; 1 a target fails (a degraded run, cdpr_sim's exit 3, fails its own target,
so a degraded result is never a 0); 2 bad arguments (the message names the value) or matplotlib missing when
plots are wanted.

Every run leaves a row: a run that crashed, timed out or printed no valid JSON keeps its error text and command
in samples.csv and fails the targets that need it. The pieces are functions so that a sweep engine can call
them per sample: run_sample() runs one draw in both modes and returns its row (a dict), evaluate() takes a list
of rows and returns the targets and the failed samples.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Sequence

CHECKOUT = Path(__file__).resolve().parent.parent
DEFAULT_SIM_RELATIVE = "build/host/host_sim/sim/cdpr_sim"
MODES = ("measured", "planned")
SLACK = "slack_cable"
NOT_DETECTED = "NOT detected"
NOT_REACHED = "not reached"  # the run ended before the event: it cannot be judged, and the sample fails anyway
DEFAULT_TIMEOUT_S = 120.0


@dataclass(frozen=True)
class Robot:
    """A robot's Monte Carlo case and its acceptance targets (the measured-feedback loop under test; planned
    feedback on the same draw is the reference it is compared with)."""

    key: str
    title: str
    scenario: str
    target_samples: int
    # CoGiRo's stricter targets: no slack, no fault beyond the injected ones, each injected event detected,
    # and a share of the samples within a tighter dX bound.
    strict_faults: bool
    dx_all_mm: float  # dX at rest in every sample
    dx_share_mm: float | None  # ... and within this bound in at least dx_share of them
    dx_share: float
    tracking_factor: float  # measured tracking max <= factor x planned's, every sample
    calibration_scenario: str | None = None  # the self-calibration that --calibrate runs first (None: none)


ROBOTS: dict[str, Robot] = {
    "cogiro": Robot("cogiro", "CoGiRo", "feedback-main", 200, True, 1.0, 0.5, 0.95, 1.0,
                    "cogiro-tolerance-calibration"),
    "camera": Robot("camera", "camera robot", "camera-robot-dynamic", 100, False, 1.0, None, 0.0, 1.1),
}


# ---------------------------------------------------------------------------------------------------------
# Running


def sim_command(sim: str, scenario: str, mode: str | None, seed: int, out_dir: str | None = None,
                model_robot: str | None = None) -> list[str]:
    """The cdpr_sim command of one run (mode None: the scenario's feedback, as a calibration runs). Without
    out_dir it is the command a person reruns the sample with (in-process bus, the default, and the progress
    line and text summary to read)."""
    cmd = [sim, "--scenario", scenario] + (["--feedback", mode] if mode else [])
    cmd += ["--tolerance-sample", str(seed), "--seed", str(seed)]
    if model_robot is not None:
        cmd += ["--model-robot", model_robot]
    if out_dir is not None:
        cmd += ["--bus", "inproc:", "--quiet", "--json", "--out", out_dir]
    return cmd


@dataclass
class RunResult:
    """One cdpr_sim run: its exit code (None when it never ended by itself), its JSON summary (None when
    there was none) and the error text, empty only for a run that ended and printed a valid summary."""

    command: list[str]
    exit_code: int | None = None
    summary: dict[str, Any] | None = None
    error: str = ""
    wall_s: float = 0.0


def run_mode(sim: str, scenario: str, mode: str | None, seed: int, out_dir: str, timeout_s: float,
             model_robot: str | None = None) -> RunResult:
    """Runs one mode of one draw and never raises: what went wrong goes into the result's error text, since a
    lost run would make the Monte Carlo's counts lie."""
    os.makedirs(out_dir, exist_ok=True)
    cmd = sim_command(sim, scenario, mode, seed, out_dir, model_robot)
    result = RunResult(command=cmd)
    start = time.monotonic()
    try:
        # A session of its own, so that a hung run is ended with anything it started, by its own group id.
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                start_new_session=True)
    except OSError as e:
        result.error = f"could not start: {e}"
        return result
    try:
        stdout, stderr = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        stdout, stderr = proc.communicate()
        result.wall_s = time.monotonic() - start
        result.error = f"timed out after {timeout_s:g} s (killed)"
        _save_outputs(out_dir, stdout, stderr)
        return result
    result.wall_s = time.monotonic() - start
    result.exit_code = proc.returncode
    _save_outputs(out_dir, stdout, stderr)
    problems = []
    if proc.returncode < 0:
        problems.append(f"killed by signal {signal.Signals(-proc.returncode).name}")
    try:
        parsed = json.loads(stdout)
        if isinstance(parsed, dict):
            result.summary = parsed
        else:
            problems.append("the JSON summary is not an object")
    except json.JSONDecodeError as e:
        problems.append(f"no valid JSON summary ({e.msg} at char {e.pos} of {len(stdout)})")
    judge_run(result, problems, stderr)
    return result


def judge_run(result: RunResult, problems: list[str] | None = None, stderr: str = "") -> None:
    """Sets the result's error text from its summary and exit code (and the earlier `problems`): a summary
    that names an error, or cdpr_sim's exit 2 or one it never gives. The sweep engine (cdpr.sweep montecarlo)
    judges its in-process runs with it too."""
    problems = list(problems or [])
    if result.summary is not None and result.summary.get("error"):
        problems.append(str(result.summary["error"]))
    if result.exit_code is not None and (result.exit_code == 2 or result.exit_code not in (0, 1, 2, 3)):
        problems.append(f"exit {result.exit_code}")
    if problems:
        tail = _last_line(stderr)
        result.error = "; ".join(problems) + (f"; stderr: {tail}" if tail else "")


def _save_outputs(out_dir: str, stdout: str, stderr: str) -> None:
    with open(os.path.join(out_dir, "summary.json"), "w") as f:
        f.write(stdout)
    with open(os.path.join(out_dir, "stderr.txt"), "w") as f:
        f.write(stderr)


def _last_line(text: str) -> str:
    lines = [line.strip() for line in text.strip().splitlines() if line.strip()]
    return lines[-1] if lines else ""


CALIBRATION_TIMEOUT_FACTOR = 10.0  # a calibration holds at 60 poses: 800 s simulated, about 30 x a main run


def calibration_error(result: RunResult, robot_file: str) -> str:
    """Why a draw's calibration cannot be the model of its runs ("" when it can): the run's own error, a
    status other than ok, or no calibrated robot file where the run says it wrote it."""
    if result.error:
        return f"calibration: {result.error}"
    c = (result.summary or {}).get("calibration") or {}
    if c.get("status") != "ok":
        return f"calibration {c.get('status', 'missing from the summary')}: {c.get('message', '')}".rstrip(": ")
    if not os.path.isfile(robot_file):
        return f"calibration: no calibrated robot file at {robot_file}"
    return ""


def earlier_calibration(sim: str, robot: Robot, seed: int, out_dir: str) -> RunResult | None:
    """The calibration an earlier run left in out_dir (its summary.json and stderr.txt), or None when there is
    none to take: no summary, or one that is not a JSON object."""
    path = os.path.join(out_dir, "summary.json")
    if not os.path.isfile(path):
        return None
    try:
        with open(path) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        return None
    if not isinstance(summary, dict):
        return None
    return RunResult(command=sim_command(sim, str(robot.calibration_scenario), None, seed, out_dir), exit_code=0,
                     summary=summary)


def run_sample(seed: int, robot: Robot, sim: str, out_root: str, timeout_s: float = DEFAULT_TIMEOUT_S,
               rerun_sim: str | None = None, calibrate: bool = False,
               reuse_calibrations: bool = False) -> dict[str, Any]:
    """Runs one draw with both feedback modes and returns its row (make_row); with `calibrate`, after the
    draw's self-calibration, on its calibrated robot file. rerun_sim is how the rerun command names the
    simulator (the checkout-relative path when it is the default one)."""
    results = {}
    model_robot = None
    if calibrate:
        out_dir = os.path.join(out_root, "runs", f"seed-{seed}", "calibration")
        model_robot = os.path.join(out_dir, "calibrated_robot.json")
        earlier = earlier_calibration(sim, robot, seed, out_dir) if reuse_calibrations else None
        results["calibration"] = earlier or run_mode(sim, str(robot.calibration_scenario), None, seed, out_dir,
                                                     timeout_s * CALIBRATION_TIMEOUT_FACTOR)
        # Its error is then why it cannot be the model (make_row reports it), "" when it can.
        why = results["calibration"].error = calibration_error(results["calibration"], model_robot)
        if why:
            for mode in MODES:
                results[mode] = RunResult(command=sim_command(sim, robot.scenario, mode, seed, None, model_robot),
                                          error=f"not run: {why}")
            return make_row(seed, robot, results, rerun_sim or sim, model_robot)
    for mode in MODES:
        out_dir = os.path.join(out_root, "runs", f"seed-{seed}", mode)
        results[mode] = run_mode(sim, robot.scenario, mode, seed, out_dir, timeout_s, model_robot)
    return make_row(seed, robot, results, rerun_sim or sim, model_robot)


def run_samples(seeds: Sequence[int], robot: Robot, sim: str, out_root: str, jobs: int,
                timeout_s: float = DEFAULT_TIMEOUT_S, rerun_sim: str | None = None,
                progress: bool = True, calibrate: bool = False,
                reuse_calibrations: bool = False) -> list[dict[str, Any]]:
    """The draws in parallel (each run is its own cdpr_sim process; the threads only wait for them), rows in
    seed order. A Python error in one sample becomes that sample's error row, not a lost sample."""
    rows: dict[int, dict[str, Any]] = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(run_sample, s, robot, sim, out_root, timeout_s, rerun_sim, calibrate,
                               reuse_calibrations): s
                   for s in seeds}
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            seed = futures[future]
            try:
                rows[seed] = future.result()
            except Exception as e:  # noqa: BLE001 - recorded in the row, never dropped
                error = f"the script failed on this sample: {type(e).__name__}: {e}"
                rows[seed] = make_row(seed, robot, {m: RunResult(command=sim_command(rerun_sim or sim, robot.scenario,
                                                                                   m, seed), error=error)
                                                    for m in MODES}, rerun_sim or sim)
            if progress:
                r = rows[seed]
                print(f"[{done}/{len(seeds)}] seed {seed}: " +
                      ", ".join(f"{m} exit {_text(r[f'{m}_exit_code'])}" for m in MODES), file=sys.stderr)
    return [rows[s] for s in sorted(rows)]


# ---------------------------------------------------------------------------------------------------------
# Rows

CABLE_KEYS = (  # the tolerance sample's per-cable keys and their column names
    ("axial_stiffness_factor", "ea0_factor"),
    ("tension_noise_n", "tension_noise_n"),
    ("tension_offset_n", "tension_offset_n"),
    ("tension_gain_error", "tension_gain_error"),
    ("slope_noise_rad", "slope_noise_rad"),
    ("slope_offset_rad", "slope_offset_rad"),
    ("encoder_zero_m", "encoder_zero_m"),
    ("sensor_delay_s", "sensor_delay_s"),
)


def flatten_sample(ts: dict[str, Any] | None) -> dict[str, Any]:
    """The drawn truth as flat columns, with the statistics a failure is most likely to follow (the stiffness
    spread, the noisiest gauge, the largest offset)."""
    row: dict[str, Any] = {}
    ts = ts or {}
    row["mass_factor"] = ts.get("mass_factor")
    row["carried_mass_kg"] = ts.get("carried_mass_kg")
    restart = ts.get("restart") or {}
    row["restart_node"] = restart.get("node")
    row["restart_at_s"] = restart.get("at_s")
    row["restart_down_s"] = restart.get("down_s")
    gauge = ts.get("gauge_failure") or {}
    row["gauge_failure_node"] = gauge.get("node")
    row["gauge_failure_kind"] = gauge.get("kind")
    row["gauge_failure_at_s"] = gauge.get("at_s")
    row["gauge_failure_noisy_n"] = gauge.get("noisy_n") if gauge.get("kind") == "noisy" else None
    row["gauge_failure_drift_n_per_s"] = gauge.get("drift_n_per_s") if gauge.get("kind") == "drift" else None
    cables = ts.get("cables") or []
    for k, cable in enumerate(cables, 1):
        for key, name in CABLE_KEYS:
            row[f"cable{k}_{name}"] = cable.get(key)
    ea0 = [c["axial_stiffness_factor"] for c in cables if c.get("axial_stiffness_factor") is not None]
    noise = [c["tension_noise_n"] for c in cables if c.get("tension_noise_n") is not None]
    offset = [abs(c["tension_offset_n"]) for c in cables if c.get("tension_offset_n") is not None]
    row["ea0_factor_min"] = min(ea0) if ea0 else None
    row["ea0_factor_max"] = max(ea0) if ea0 else None
    row["tension_noise_max_n"] = max(noise) if noise else None
    row["tension_offset_max_abs_n"] = max(offset) if offset else None
    return row


def _lowest_tension(summary: dict[str, Any]) -> tuple[float | None, int | None]:
    tensions = [t for t in summary.get("tensions") or [] if t.get("min_n") is not None]
    if not tensions:
        return None, None
    low = min(tensions, key=lambda t: t["min_n"])
    return low["min_n"], low.get("cable")


def format_faults(faults: Iterable[dict[str, Any]]) -> str:
    """One line of a fault list: 't=11.385 s node 7 winch_fault/slack_cable; ...'."""
    parts = []
    for f in faults:
        code = f.get("code", "?") + (f"/{f['winch_code']}" if f.get("winch_code") else "")
        parts.append(f"t={f.get('time_s', float('nan')):.3f} s node {f.get('node')} {code}")
    return "; ".join(parts)


def brief_faults(faults: Sequence[dict[str, Any]]) -> str:
    """A fault list short enough for a reason line: the first fault and the count by code (the full list is
    in samples.csv)."""
    if len(faults) <= 2:
        return format_faults(faults)
    by_code: dict[str, int] = {}
    for f in faults:
        code = f.get("code", "?") + (f"/{f['winch_code']}" if f.get("winch_code") else "")
        by_code[code] = by_code.get(code, 0) + 1
    counts = ", ".join(f"{c} x{k}" for c, k in by_code.items())
    return f"{len(faults)} faults ({counts}), the first {format_faults(faults[:1])}"


CALIBRATION_FIELDS = ("status", "exit_point_error_max_mm", "encoder_zero_error_max_mm", "axial_stiffness_error_max",
                      "tension_offset_error_max_n", "tension_gain_error_max", "verification_dX_max_mm_after")


def rerun_command(rerun_sim: str, robot: Robot, mode: str, seed: int, calibrated: bool) -> str:
    """The shell command that reruns one mode of a sample: after its calibration when it had one (whose
    corrected robot file lands in cdpr_sim's default output folder, out/sim/<scenario>)."""
    if not calibrated:
        return " ".join(sim_command(rerun_sim, robot.scenario, mode, seed))
    scenario = str(robot.calibration_scenario)
    model = f"out/sim/{scenario}/calibrated_robot.json"
    return (" ".join(sim_command(rerun_sim, scenario, None, seed)) + " && " +
            " ".join(sim_command(rerun_sim, robot.scenario, mode, seed, None, model)))


def make_row(seed: int, robot: Robot, results: dict[str, RunResult], rerun_sim: str,
             model_robot: str | None = None) -> dict[str, Any]:
    """One sample's row from its two runs (and its calibration's, when there was one; `model_robot` is then
    the robot file the runs used): the draw (from the measured run, else the planned one; the two must agree
    since they are the same draw), then per mode the outcome. The faults stay a list in memory (the
    evaluation reads them) and become text in the CSV."""
    calibration = results.get("calibration")
    results = {m: r for m, r in results.items() if m in MODES}
    draws = {m: r.summary.get("tolerance_sample") for m, r in results.items() if r.summary}
    draw = draws.get("measured") or draws.get("planned")
    row: dict[str, Any] = {"seed": seed, "robot": robot.key, "scenario": robot.scenario}
    row.update(flatten_sample(draw))
    if calibration is not None:
        c = (calibration.summary or {}).get("calibration") or {}
        for key in CALIBRATION_FIELDS:
            row[f"calibration_{key}"] = c.get(key)
        row["calibration_error"] = calibration.error
        row["calibration_wall_s"] = round(calibration.wall_s, 3)
        row["calibration_command"] = " ".join(calibration.command)
        row["model_robot"] = model_robot
    mismatch = ""
    if draws.get("measured") and draws.get("planned") and draws["measured"] != draws["planned"]:
        mismatch = "the measured and planned runs drew different samples"
    for mode in MODES:
        r = results.get(mode) or RunResult(command=[], error="not run")
        s = r.summary or {}
        low, low_cable = _lowest_tension(s)
        error = "; ".join(e for e in (r.error, mismatch) if e)
        faults = list(s.get("faults") or [])
        row[f"{mode}_exit_code"] = r.exit_code
        row[f"{mode}_completed"] = s.get("completed")
        row[f"{mode}_tracking_max_mm"] = s.get("tracking_error_max_mm")
        row[f"{mode}_dX_end_mm"] = s.get("dX_end_mm")
        row[f"{mode}_dX_at_hold_mm"] = s.get("dX_at_hold_mm")
        row[f"{mode}_tension_min_n"] = low
        row[f"{mode}_tension_min_cable"] = low_cable
        bounds = s.get("tension_bounds_n") or [None]
        row[f"{mode}_tension_bound_min_n"] = bounds[0]
        row[f"{mode}_simulated_s"] = s.get("simulated_s")
        row[f"{mode}_injected_at_s"] = s.get("injected_at_s")
        row[f"{mode}_fault_count"] = len(faults)
        row[f"{mode}_faults"] = faults
        row[f"{mode}_gauge_fallbacks"] = list(s.get("gauge_fallbacks") or [])
        row[f"{mode}_failures"] = "; ".join(str(x) for x in s.get("failures") or [])
        row[f"{mode}_degraded_only_by_fallbacks"] = bool(s.get("failures")) and all(
            x.get("kind") == "gauge_fallback" for x in s.get("failures") or [])
        row[f"{mode}_warnings"] = "; ".join(str(x) for x in s.get("warnings") or [])
        row[f"{mode}_error"] = error
        row[f"{mode}_wall_s"] = round(r.wall_s, 3)
        row[f"{mode}_command"] = " ".join(r.command)
        row[f"{mode}_rerun"] = rerun_command(rerun_sim, robot, mode, seed, calibration is not None)
    return row


def _text(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, list):
        return format_faults(value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def write_csv(rows: Sequence[dict[str, Any]], path: str) -> None:
    """samples.csv: every column any row has (a sample whose runs printed nothing still has its row, with
    empty draw columns and its error text)."""
    columns: list[str] = []
    for row in rows:
        columns += [c for c in row if c not in columns]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for row in rows:
            w.writerow([_text(row.get(c)) for c in columns])


# ---------------------------------------------------------------------------------------------------------
# Targets


@dataclass
class Target:
    name: str
    passed: bool
    count: str  # how many samples meet it, of how many
    note: str = ""


@dataclass
class Evaluation:
    """The targets, and per failed sample its reasons and the commands that rerun it."""

    robot: Robot
    targets: list[Target]
    failed: dict[int, list[str]] = field(default_factory=dict)
    reruns: dict[int, list[str]] = field(default_factory=dict)
    injected: list[str] = field(default_factory=list)  # one line per injected event: detected or not
    note: str = ""  # said under the table (fewer samples than the acceptance asks for)

    @property
    def passed(self) -> bool:
        return all(t.passed for t in self.targets)


def _is_slack(f: dict[str, Any]) -> bool:
    return f.get("code") == SLACK or f.get("winch_code") == SLACK


def injected_faults(row: dict[str, Any], mode: str = "measured") -> tuple[list[dict], list[dict], dict[str, str]]:
    """Splits a run's faults into the injected ones and the others, and says whether each injected event was
    detected. Injected: the coordinator's feedback_timeout of a restarted winch, and any fault the failing
    gauge's winch raises or the coordinator's fallback of that gauge to planned tension, all from the event's
    time on. A slack cable is never counted as injected: a failing gauge is to be handled (planned tension for
    that cable, or hold) without the cable going slack. A fallback of any other gauge is among the others."""
    restart_node, restart_at = row.get("restart_node"), row.get("restart_at_s")
    gauge_node, gauge_at = row.get("gauge_failure_node"), row.get("gauge_failure_at_s")
    injected, others = [], []
    first: dict[str, float] = {}
    how: dict[str, str] = {}
    for f in row.get(f"{mode}_faults") or []:
        t = f.get("time_s")
        node = f.get("node")
        if t is None or _is_slack(f):
            others.append(f)
        elif restart_node and node == restart_node and f.get("code") == "feedback_timeout" and t >= restart_at:
            injected.append(f)
            first.setdefault("restart", t)
        elif gauge_node and node == gauge_node and t >= gauge_at:
            injected.append(f)
            first.setdefault("gauge", t)
        else:
            others.append(f)
    for f in row.get(f"{mode}_gauge_fallbacks") or []:
        t, node = f.get("time_s"), f.get("node")
        if gauge_node and node == gauge_node and t is not None and t >= gauge_at:
            injected.append(f)
            if t < first.get("gauge", float("inf")):
                first["gauge"] = t
                how["gauge"] = f" ({f.get('code')}; the cable fell back to planned tension)"
        else:
            others.append({**f, "code": f"gauge_fallback/{f.get('code')}"})
    end = row.get(f"{mode}_simulated_s")
    detection: dict[str, str] = {}

    def verdict(key: str, what: str, at: float, default_how: str, unapplied: bool) -> str:
        if key in first:
            return f"{what}: detected{how.get(key, default_how)} after {1e3 * (first[key] - at):.0f} ms"
        if end is not None and at > end:
            return f"{what}: {NOT_REACHED} (the run ended at {end:.3f} s)"
        return f"{what}: {NOT_DETECTED}" + (" (the simulator recorded no injection)" if unapplied else "")

    if restart_node:
        what = f"restart of winch {restart_node} at {restart_at:.3f} s (down {row.get('restart_down_s') or 0:.2f} s)"
        detection["restart"] = verdict("restart", what, restart_at, " (feedback_timeout)",
                                       row.get(f"{mode}_injected_at_s") is None)
    if gauge_node:
        what = f"{row.get('gauge_failure_kind')} gauge on winch {gauge_node} from {gauge_at:.3f} s"
        detection["gauge"] = verdict("gauge", what, gauge_at, "", False)
    return injected, others, detection


def _fmt(value: float | None, unit: str = "mm") -> str:
    return "none" if value is None else f"{value:.3f} {unit}"


def evaluate(rows: Sequence[dict[str, Any]], robot: Robot) -> Evaluation:
    """The acceptance targets over the rows (measured feedback is under test; planned feedback on the same
    draw is the reference). A missing value (a run that crashed, timed out, printed no summary) fails every
    target that needs it. Bounds are inclusive: dX = 0.5 mm meets '<= 0.5 mm', and 95 % exactly meets
    '>= 95 %' (counted in whole samples, so no rounding decides)."""
    n = len(rows)
    failed: dict[int, list[str]] = {}
    reruns: dict[int, list[str]] = {}
    injected_lines: list[str] = []

    def fail(row: dict[str, Any], reason: str, *modes: str) -> None:
        failed.setdefault(row["seed"], []).append(reason)
        cmds = reruns.setdefault(row["seed"], [])
        for m in modes or ("measured",):
            if row[f"{m}_rerun"] not in cmds:
                cmds.append(row[f"{m}_rerun"])

    completed = slack_free = fault_free = degraded_free = dx_all = dx_share = tracking = 0
    events = detected = 0
    for row in rows:
        err = row.get("measured_error")
        if err:
            fail(row, f"measured run: {err}")
        if row.get("measured_completed") is True and not err:
            completed += 1
        else:
            faults = row.get("measured_faults") or []
            fail(row, f"measured run did not complete (exit {_text(row.get('measured_exit_code')) or 'none'}"
                      f"{'; ' + brief_faults(faults) if faults and not robot.strict_faults else ''})")
        # Degraded as designed: a failing gauge that was injected, named and fallen back to planned tension
        # (its fallback counted with the injected events below); any other degradation fails.
        designed = bool(row.get("measured_degraded_only_by_fallbacks")) and not any(
            str(f.get("code", "")).startswith("gauge_fallback/") for f in injected_faults(row)[1])
        if row.get("measured_exit_code") == 3 and not designed:
            fail(row, f"measured run degraded (exit 3): {row.get('measured_failures') or 'calibration refused'}")
        else:
            degraded_free += 1
        dx = row.get("measured_dX_end_mm")
        if dx is not None and not err and dx <= robot.dx_all_mm:
            dx_all += 1
        else:
            fail(row, f"dX at rest {_fmt(dx)} > {robot.dx_all_mm} mm")
        if robot.dx_share_mm is not None:
            if dx is not None and not err and dx <= robot.dx_share_mm:
                dx_share += 1
            elif dx is not None and dx <= robot.dx_all_mm:
                fail(row, f"dX at rest {_fmt(dx)} > {robot.dx_share_mm} mm "
                          f"(allowed in {100 * (1 - robot.dx_share):.0f} % of the samples)")
        # Both maxima must cover the whole trajectory: a run stopped by a fault has a smaller one that says
        # nothing, so a comparison with a run that did not complete fails (conservatively) with the reason.
        m, p = row.get("measured_tracking_max_mm"), row.get("planned_tracking_max_mm")
        incomplete = [mode for mode in MODES
                      if row.get(f"{mode}_completed") is not True or row.get(f"{mode}_error")]
        if m is not None and p is not None and not incomplete and m <= robot.tracking_factor * p:
            tracking += 1
        else:
            bound = "planned's" if robot.tracking_factor == 1.0 else f"{robot.tracking_factor:g} x planned's"
            why = "".join(f"; the {mode} run did not complete" for mode in incomplete)
            fail(row, f"max tracking {_fmt(m)} measured against {_fmt(p)} planned (bound: {bound}){why}",
                 "measured", "planned")
        for line in injected_faults(row, "planned")[2].values():
            injected_lines.append(f"seed {row['seed']}, planned: {line}")
        injected, others, detection = injected_faults(row)
        for line in detection.values():
            injected_lines.append(f"seed {row['seed']}, measured: {line}")
            if robot.strict_faults and NOT_REACHED not in line:
                events += 1
                if NOT_DETECTED in line:
                    fail(row, f"injected {line}")
                else:
                    detected += 1
        if robot.strict_faults:
            # Slack is a slack fault, or the plant's cable below the robot's lower bound without one (where no
            # winch could check it: a dead winch's own cable, a lost gauge's).
            low, bound = row.get("measured_tension_min_n"), row.get("measured_tension_bound_min_n")
            if any(_is_slack(f) for f in row.get("measured_faults") or []):
                fail(row, "slack: " + brief_faults([f for f in row["measured_faults"] if _is_slack(f)]))
            elif low is not None and bound is not None and low < bound:
                fail(row, f"slack: cable {row.get('measured_tension_min_cable')} at {low:.1f} N, below its "
                          f"{bound:g} N bound, without a slack fault")
            elif not err:
                slack_free += 1
            non_slack = [f for f in others if not _is_slack(f)]
            if non_slack:
                fail(row, "fault not injected: " + brief_faults(non_slack))
            elif not err and not any(_is_slack(f) for f in others):
                fault_free += 1

    def target(name: str, ok_count: int, of: int, passed: bool | None = None, note: str = "") -> Target:
        return Target(name, ok_count == of if passed is None else passed, f"{ok_count}/{of}", note)

    targets = [target("all complete (measured)", completed, n)]
    if robot.strict_faults:
        targets.append(target("no slack (measured)", slack_free, n))
        targets.append(target("no fault except those injected (measured)", fault_free, n))
        targets.append(target("each injected event detected (measured; of those the run reached)",
                              detected, events))
    targets.append(target("no degraded run (measured, cdpr_sim exit 3) but an injected gauge's fallback",
                          degraded_free, n))
    if robot.dx_share_mm is not None:
        targets.append(target(f"dX at rest <= {robot.dx_share_mm:g} mm in >= {100 * robot.dx_share:g} %",
                              dx_share, n, passed=dx_share * 100 >= round(robot.dx_share * 100) * n))
    targets.append(target(f"dX at rest <= {robot.dx_all_mm:g} mm in all", dx_all, n))
    bound = "planned's" if robot.tracking_factor == 1.0 else f"{robot.tracking_factor:g} x planned's"
    targets.append(target(f"max tracking measured <= {bound}, same draw", tracking, n))
    note = ""
    if n < robot.target_samples:
        note = (f"{n} samples, not the acceptance's {robot.target_samples}: "
                "the results speak for these draws only")
    return Evaluation(robot, targets, failed, reruns, injected_lines, note)


# ---------------------------------------------------------------------------------------------------------
# Reports


def percentile(values: Sequence[float], q: float) -> float:
    """Linear interpolation between the closest ranks (numpy's default), without numpy."""
    v = sorted(values)
    pos = (len(v) - 1) * q / 100.0
    lo = math.floor(pos)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def target_table(ev: Evaluation) -> str:
    lines = [f"| target ({ev.robot.title}, {ev.robot.scenario}) | result | samples |", "|---|---|---|"]
    for t in ev.targets:
        lines.append(f"| {t.name} | {'PASS' if t.passed else 'FAIL'} | {t.count}{' - ' + t.note if t.note else ''} |")
    if ev.note:
        lines += ["", f"Note: {ev.note}."]
    return "\n".join(lines)


def failed_list(ev: Evaluation) -> str:
    if not ev.failed:
        return "No failed sample."
    lines = [f"{len(ev.failed)} failed sample(s):"]
    for seed in sorted(ev.failed):
        lines.append(f"- seed {seed}: " + "; ".join(ev.failed[seed]))
        lines += [f"    rerun: {cmd}" for cmd in ev.reruns.get(seed, [])]
    return "\n".join(lines)


def distributions(rows: Sequence[dict[str, Any]]) -> str:
    """Percentiles per mode of the quantities the targets read, and what ended each run."""
    qs = (0, 5, 50, 95, 100)
    lines = ["| quantity | mode | n | min | p5 | p50 | p95 | max |", "|---|---|---|---|---|---|---|---|"]
    for key, label in (("tracking_max_mm", "max tracking (mm)"), ("dX_end_mm", "dX at rest (mm)"),
                       ("dX_at_hold_mm", "dX at hold (mm)"), ("tension_min_n", "lowest tension (N)")):
        for mode in MODES:
            vals = [r[f"{mode}_{key}"] for r in rows if r.get(f"{mode}_{key}") is not None]
            cells = [f"{percentile(vals, q):.3f}" for q in qs] if vals else ["-"] * len(qs)
            lines.append(f"| {label} | {mode} | {len(vals)} | " + " | ".join(cells) + " |")
    lines += ["", "| mode | completed | exit 0 / 1 / 2 / 3 / other | run errors | faults by code |",
              "|---|---|---|---|---|"]
    for mode in MODES:
        done = sum(1 for r in rows if r.get(f"{mode}_completed") is True)
        codes = [r.get(f"{mode}_exit_code") for r in rows]
        exits = " / ".join(str(codes.count(c)) for c in (0, 1, 2, 3))
        exits += f" / {sum(1 for c in codes if c not in (0, 1, 2, 3))}"
        errors = sum(1 for r in rows if r.get(f"{mode}_error"))
        by_code: dict[str, int] = {}
        for r in rows:
            for f in r.get(f"{mode}_faults") or []:
                code = f.get("code", "?") + (f"/{f['winch_code']}" if f.get("winch_code") else "")
                by_code[code] = by_code.get(code, 0) + 1
        codes_text = ", ".join(f"{c}: {k}" for c, k in sorted(by_code.items(), key=lambda x: -x[1])) or "none"
        lines.append(f"| {mode} | {done}/{len(rows)} | {exits} | {errors} | {codes_text} |")
    calibrated = [r for r in rows if "calibration_error" in r]
    if calibrated:
        ok = sum(1 for r in calibrated if not r["calibration_error"])
        lines += ["", f"Self-calibration before the runs (--calibrate): {ok}/{len(calibrated)} usable "
                      "(status ok, a calibrated robot file), against the draw's truth:", "",
                  "| calibration | n | min | p50 | p95 | max |", "|---|---|---|---|---|---|"]
        for key in CALIBRATION_FIELDS[1:]:
            vals = [r[f"calibration_{key}"] for r in calibrated if r.get(f"calibration_{key}") is not None]
            cells = [f"{percentile(vals, q):.4g}" for q in (0, 50, 95, 100)] if vals else ["-"] * 4
            lines.append(f"| {key} | {len(vals)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write_summary(path: str, rows: Sequence[dict[str, Any]], ev: Evaluation, command: str, wall_s: float,
                  plots: Sequence[str]) -> None:
    seeds = [r["seed"] for r in rows]
    parts = [f"# Monte Carlo acceptance: {ev.robot.title} ({ev.robot.scenario})", "",
             f"{len(rows)} draws of the tolerance envelope, seeds {min(seeds)}..{max(seeds)}, each with measured "
             f"and planned feedback (`--tolerance-sample s --seed s`). Command: `{command}`; wall time "
             f"{wall_s:.0f} s. Overall: **{'PASS' if ev.passed else 'FAIL'}**. Each run's folder: "
             "runs/seed-<s>/<mode>/ (its log.csv for scripts/plot_simulation.py, summary.json, stderr.txt); "
             "every value per sample: samples.csv.", "",
             "## Targets", "", target_table(ev), "", "## Distributions", "", distributions(rows), ""]
    if ev.injected:
        parts += ["## Injected events (the targets count measured feedback's)", ""]
        parts += [f"- {line}" for line in ev.injected] + [""]
    parts += ["## Failed samples", "", failed_list(ev), ""]
    if plots:
        parts += ["## Plots", ""] + [f"![{os.path.basename(p)}]({os.path.basename(p)})" for p in plots] + [""]
    with open(path, "w") as f:
        f.write("\n".join(parts))


def _pairs(rows: Sequence[dict[str, Any]], x: str, y: str) -> tuple[list[float], list[float]]:
    pts = [(r[x], r[y]) for r in rows if r.get(x) is not None and r.get(y) is not None]
    return [p[0] for p in pts], [p[1] for p in pts]


def _plot_common():
    """scripts/plot_common.py, also when this file is imported from elsewhere (a sweep engine, a test);
    imported only when plots are wanted, so that the rest runs without matplotlib."""
    folder = str(Path(__file__).resolve().parent)
    if folder not in sys.path:
        sys.path.insert(0, folder)
    import plot_common

    return plot_common


def plot(rows: Sequence[dict[str, Any]], robot: Robot, out: str) -> list[str]:
    """The distributions as PNGs: CDFs of max tracking and dX at rest per mode, measured against planned
    tracking per draw, dX at rest against the noisiest gauge and the stiffness spread."""
    common = _plot_common()
    plt, save_figure = common.pyplot(), common.save_figure
    paths = []
    colors = {"measured": "tab:blue", "planned": "tab:orange"}
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    for ax, (key, label, log) in zip(axes, (("tracking_max_mm", "max tracking error (mm)", False),
                                            ("dX_end_mm", "dX at rest (mm)", True),
                                            ("tension_min_n", "lowest cable tension (N)", False))):
        for mode in MODES:
            vals = sorted(r[f"{mode}_{key}"] for r in rows if r.get(f"{mode}_{key}") is not None)
            if log:
                vals = [max(v, 1e-4) for v in vals]
            if vals:
                ax.step(vals, [(i + 1) / len(vals) for i in range(len(vals))], where="post", color=colors[mode],
                        label=f"{mode} ({len(vals)})")
        if key == "dX_end_mm":
            for bound in filter(None, (robot.dx_share_mm, robot.dx_all_mm)):
                ax.axvline(bound, color="gray", linestyle="--", linewidth=1)
            ax.set_xscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("fraction of samples")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{robot.title}: {len(rows)} tolerance draws, cumulative distributions")
    paths.append(save_figure(fig, out, "montecarlo_cdf.png"))

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    x, y = _pairs(rows, "planned_tracking_max_mm", "measured_tracking_max_mm")
    both = [r for r in rows if r.get("measured_completed") is True and r.get("planned_completed") is True]
    stopped = [r for r in rows if r not in both]
    for subset, style in ((both, dict(color="tab:blue", label="both completed")),
                          (stopped, dict(color="tab:red", marker="x", label="a run stopped (its max is partial)"))):
        sx, sy = _pairs(subset, "planned_tracking_max_mm", "measured_tracking_max_mm")
        if sx:
            axes[0].scatter(sx, sy, s=14, **style)
    if x:
        top = max(x + y)
        axes[0].plot([0, top], [0, top], color="gray", linestyle="--", linewidth=1, label="measured = planned")
        if robot.tracking_factor != 1.0:
            axes[0].plot([0, top], [0, robot.tracking_factor * top], color="tab:red", linestyle=":", linewidth=1,
                         label=f"{robot.tracking_factor:g} x planned")
        axes[0].legend(fontsize=8)
    axes[0].set_xlabel("planned feedback: max tracking (mm)")
    axes[0].set_ylabel("measured feedback: max tracking (mm)")
    axes[0].set_title("Same draw, both modes")
    axes[0].grid(True, alpha=0.3)
    x, y = _pairs(rows, "tension_noise_max_n", "measured_dX_end_mm")
    axes[1].scatter(x, [max(v, 1e-4) for v in y], s=14, color="tab:blue", label="measured")
    x, y = _pairs(rows, "tension_noise_max_n", "planned_dX_end_mm")
    axes[1].scatter(x, [max(v, 1e-4) for v in y], s=14, color="tab:orange", marker="x", label="planned")
    for bound in filter(None, (robot.dx_share_mm, robot.dx_all_mm)):
        axes[1].axhline(bound, color="gray", linestyle="--", linewidth=1)
    axes[1].set_yscale("log")
    axes[1].set_xlabel("noisiest tension gauge (N RMS)")
    axes[1].set_ylabel("dX at rest (mm)")
    axes[1].set_title("dX at rest against the gauge noise")
    axes[1].legend(fontsize=8)
    axes[1].grid(True, alpha=0.3)
    paths.append(save_figure(fig, out, "montecarlo_scatter.png"))
    return paths


# ---------------------------------------------------------------------------------------------------------
# Command line


class ArgumentError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # exit 2 with the message, as the other bad values
        raise ArgumentError(message)


def parse_args(argv: Sequence[str]) -> argparse.Namespace:
    p = _Parser(prog="robustness_montecarlo.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--robot", required=True)
    p.add_argument("--samples", required=True)
    p.add_argument("--first-seed", default="1")
    p.add_argument("--jobs", default=str(os.cpu_count() or 1))
    p.add_argument("--out")
    p.add_argument("--sim")
    p.add_argument("--timeout", default=str(DEFAULT_TIMEOUT_S))
    p.add_argument("--no-plots", action="store_true")
    p.add_argument("--calibrate", action="store_true")
    p.add_argument("--reuse-calibrations", action="store_true")
    a = p.parse_args(argv)
    if a.reuse_calibrations and not a.calibrate:
        raise ArgumentError("--reuse-calibrations without --calibrate: there is no calibration to reuse")
    if a.robot not in ROBOTS:
        raise ArgumentError(f"--robot '{a.robot}': expected one of {', '.join(ROBOTS)}")
    if a.calibrate and ROBOTS[a.robot].calibration_scenario is None:
        raise ArgumentError(f"--calibrate with --robot {a.robot}: the {ROBOTS[a.robot].title} has no calibration "
                            f"scenario")
    a.samples = _whole(a.samples, "--samples", 1)
    a.first_seed = _whole(a.first_seed, "--first-seed", 0)
    a.jobs = _whole(a.jobs, "--jobs", 1)
    if a.first_seed + a.samples - 1 > 2**64 - 1:
        raise ArgumentError(f"--first-seed {a.first_seed} with --samples {a.samples}: seeds beyond 2^64-1")
    text = a.timeout
    try:
        a.timeout = float(text)
    except ValueError:
        a.timeout = float("nan")
    if not a.timeout > 0 or math.isinf(a.timeout):
        raise ArgumentError(f"--timeout '{text}': expected a number of seconds > 0")
    a.rerun_sim = a.sim or DEFAULT_SIM_RELATIVE
    a.sim = a.sim or str(CHECKOUT / DEFAULT_SIM_RELATIVE)
    if not (os.path.isfile(a.sim) and os.access(a.sim, os.X_OK)):
        raise ArgumentError(f"--sim '{a.sim}': no executable cdpr_sim there (build it: cmake --build --preset "
                            f"host --target cdpr_sim, or pass --sim PATH)")
    a.out = a.out or os.path.join("out", "montecarlo", a.robot)
    if not a.no_plots:
        try:
            _plot_common().pyplot()
        except ImportError as e:
            raise ArgumentError(f"plots need matplotlib, which {sys.executable} cannot import ({e}): run it with "
                                f"Debian's /usr/bin/python3 or pass --no-plots")
    return a


def _whole(text: str, name: str, low: int) -> int:
    try:
        v = int(text, 10)
    except ValueError:
        raise ArgumentError(f"{name} '{text}': expected a whole number >= {low}") from None
    if v < low:
        raise ArgumentError(f"{name} '{text}': expected a whole number >= {low}")
    return v


def main(argv: Sequence[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        a = parse_args(argv)
    except ArgumentError as e:
        print(f"robustness_montecarlo: {e}", file=sys.stderr)
        return 2
    robot = ROBOTS[a.robot]
    os.makedirs(a.out, exist_ok=True)
    start = time.monotonic()
    seeds = list(range(a.first_seed, a.first_seed + a.samples))
    rows = run_samples(seeds, robot, a.sim, a.out, a.jobs, a.timeout, a.rerun_sim, calibrate=a.calibrate,
                       reuse_calibrations=a.reuse_calibrations)
    wall_s = time.monotonic() - start
    ev = evaluate(rows, robot)
    write_csv(rows, os.path.join(a.out, "samples.csv"))
    plots = [] if a.no_plots else plot(rows, robot, a.out)
    command = "scripts/robustness_montecarlo.py " + " ".join(argv)
    write_summary(os.path.join(a.out, "summary.md"), rows, ev, command, wall_s, plots)
    print(target_table(ev))
    print()
    print(failed_list(ev))
    print(f"\n{'PASS' if ev.passed else 'FAIL'}: {len(rows)} samples in {wall_s:.0f} s; "
          f"{a.out}/samples.csv, {a.out}/summary.md" + (f", {len(plots)} plots" if plots else ""))
    return 0 if ev.passed else 1


if __name__ == "__main__":
    sys.exit(main())
