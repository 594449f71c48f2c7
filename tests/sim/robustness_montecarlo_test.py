#!/usr/bin/python3
"""scripts/robustness_montecarlo.py: its target evaluation on synthetic cdpr_sim summaries at the edges of each
bound (inclusive: 0.5 mm and 95 % exactly pass, a hair more or less fails), the injected faults it excuses,
the runs that crash, hang or print no JSON (each keeps its row, error text and command), its refusals of bad
arguments, and one real 1-sample run through cdpr_sim that must record what cdpr_sim itself reports.

  robustness_montecarlo_test.py [TestCase ...]   (CDPR_SIM=path/to/cdpr_sim for RealRunTest)
"""
import csv
import io
import json
import os
import stat
import subprocess
import sys
import tempfile
import unittest
from contextlib import redirect_stderr, redirect_stdout

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import robustness_montecarlo as mc  # noqa: E402

COGIRO, CAMERA = mc.ROBOTS["cogiro"], mc.ROBOTS["camera"]


def draw(restart=None, gauge=None):
    return {"mass_factor": 1.0, "carried_mass_kg": 500.0, "restart": restart, "gauge_failure": gauge,
            "cables": [{"axial_stiffness_factor": 1.0, "tension_noise_n": 2.0, "tension_offset_n": -3.0,
                        "tension_gain_error": 0.0, "slope_noise_rad": 0.0, "slope_offset_rad": 0.0,
                        "encoder_zero_m": 0.0, "sensor_delay_s": 0.0} for _ in range(8)]}


def summary(tracking=10.0, dx=0.1, completed=True, faults=(), ts=None, simulated_s=40.0, injected_at_s=None,
            gauge_fallbacks=(), failures=None):
    if failures is None:  # as cdpr_sim lists them: every fallback degrades the run
        failures = [{"kind": "gauge_fallback", "detail": f"winch {f['node']}: {f['code']}"} for f in gauge_fallbacks]
    return {"completed": completed, "tracking_error_max_mm": tracking, "dX_end_mm": dx, "dX_at_hold_mm": dx,
            "tensions": [{"cable": k, "min_n": 400.0 + k, "max_n": 3000.0} for k in range(1, 9)],
            "faults": list(faults), "gauge_fallbacks": list(gauge_fallbacks), "failures": failures,
            "warnings": [], "error": "", "simulated_s": simulated_s, "injected_at_s": injected_at_s,
            "tolerance_sample": ts or draw()}


def row(seed, robot=COGIRO, measured=None, planned=None, measured_exit=0, planned_exit=0, measured_error=""):
    results = {}
    for mode, s, code, err in (("measured", measured or summary(), measured_exit, measured_error),
                               ("planned", planned or summary(tracking=20.0), planned_exit, "")):
        results[mode] = mc.RunResult(command=mc.sim_command("sim", robot.scenario, mode, seed, "out"),
                                     exit_code=code, summary=s, error=err)
    return mc.make_row(seed, robot, results, "build/host/host_sim/sim/cdpr_sim")


def target(ev, prefix):
    found = [t for t in ev.targets if t.name.startswith(prefix)]
    assert len(found) == 1, (prefix, [t.name for t in ev.targets])
    return found[0]


class TargetEdgeTest(unittest.TestCase):
    def test_all_good_passes(self):
        ev = mc.evaluate([row(s) for s in range(1, 21)], COGIRO)
        self.assertTrue(ev.passed, mc.target_table(ev))
        self.assertEqual(ev.failed, {})

    def test_dx_half_mm_exactly_passes_a_hair_more_fails(self):
        ev = mc.evaluate([row(1, measured=summary(dx=0.5))], COGIRO)
        self.assertTrue(target(ev, "dX at rest <= 0.5 mm").passed)
        ev = mc.evaluate([row(1, measured=summary(dx=0.5000001))], COGIRO)
        self.assertFalse(target(ev, "dX at rest <= 0.5 mm").passed)
        self.assertTrue(target(ev, "dX at rest <= 1 mm in all").passed)
        self.assertFalse(ev.passed)
        self.assertIn(1, ev.failed)

    def test_ninety_five_percent_exactly_passes_less_fails(self):
        rows = [row(s, measured=summary(dx=0.5000001 if s == 20 else 0.5)) for s in range(1, 21)]
        ev = mc.evaluate(rows, COGIRO)
        share = target(ev, "dX at rest <= 0.5 mm")
        self.assertEqual((share.passed, share.count), (True, "19/20"))
        self.assertTrue(ev.passed)  # the one sample above 0.5 mm is within what the share allows
        rows[18] = row(19, measured=summary(dx=0.51))
        share = target(mc.evaluate(rows, COGIRO), "dX at rest <= 0.5 mm")
        self.assertEqual((share.passed, share.count), (False, "18/20"))

    def test_dx_one_mm_in_all(self):
        ev = mc.evaluate([row(s, measured=summary(dx=0.1)) for s in range(1, 40)] + [row(40, measured=summary(dx=1.0))],
                         COGIRO)
        self.assertTrue(ev.passed)
        ev = mc.evaluate([row(s, measured=summary(dx=0.1)) for s in range(1, 40)] +
                         [row(40, measured=summary(dx=1.0000001))], COGIRO)
        self.assertFalse(target(ev, "dX at rest <= 1 mm in all").passed)
        self.assertEqual(list(ev.failed), [40])
        ev = mc.evaluate([row(1, measured=summary(dx=None))], COGIRO)
        self.assertFalse(target(ev, "dX at rest <= 1 mm in all").passed)

    def test_tracking_against_planned_on_the_same_draw(self):
        equal = row(1, measured=summary(tracking=20.0), planned=summary(tracking=20.0))
        self.assertTrue(mc.evaluate([equal], COGIRO).passed)
        above = row(1, measured=summary(tracking=20.000001), planned=summary(tracking=20.0))
        ev = mc.evaluate([above], COGIRO)
        self.assertFalse(target(ev, "max tracking").passed)
        self.assertIn("--feedback planned --tolerance-sample 1 --seed 1", "\n".join(ev.reruns[1]))
        stopped = row(1, measured=summary(tracking=5.0, completed=False), planned=summary(tracking=20.0),
                      measured_exit=1)
        ev = mc.evaluate([stopped], COGIRO)
        self.assertFalse(target(ev, "max tracking").passed)  # 5 mm over a run stopped early says nothing
        self.assertIn("the measured run did not complete", "; ".join(ev.failed[1]))
        no_reference = row(1, measured=summary(tracking=5.0), planned=summary(tracking=20.0, completed=False),
                           planned_exit=1)
        ev = mc.evaluate([no_reference], COGIRO)
        self.assertFalse(target(ev, "max tracking").passed)
        self.assertIn("the planned run did not complete", "; ".join(ev.failed[1]))
        camera = row(1, CAMERA, measured=summary(tracking=110.0), planned=summary(tracking=100.0))
        self.assertTrue(mc.evaluate([camera], CAMERA).passed)
        camera = row(1, CAMERA, measured=summary(tracking=110.001), planned=summary(tracking=100.0))
        self.assertFalse(target(mc.evaluate([camera], CAMERA), "max tracking").passed)

    def test_camera_dx_bound_is_one_mm_with_no_share(self):
        ev = mc.evaluate([row(1, CAMERA, measured=summary(dx=0.9))], CAMERA)
        self.assertTrue(ev.passed)
        self.assertFalse(any(t.name.startswith("dX at rest <= 0.5") for t in ev.targets))
        ev = mc.evaluate([row(1, CAMERA, measured=summary(dx=1.01))], CAMERA)
        self.assertFalse(ev.passed)

    def test_not_completed_and_degraded_fail(self):
        ev = mc.evaluate([row(1, measured=summary(completed=False), measured_exit=1)], COGIRO)
        self.assertFalse(target(ev, "all complete").passed)
        ev = mc.evaluate([row(1, measured_exit=3)], COGIRO)
        self.assertFalse(target(ev, "no degraded run").passed)
        self.assertFalse(ev.passed)
        self.assertIn("degraded", "; ".join(ev.failed[1]))

    def test_samples_below_the_acceptance_count_are_said(self):
        self.assertIn("not the acceptance's 200", mc.target_table(mc.evaluate([row(1)], COGIRO)))


class InjectedFaultTest(unittest.TestCase):
    restart = {"node": 3, "at_s": 10.0, "down_s": 2.0}
    gauge = {"node": 5, "kind": "stuck", "at_s": 12.0, "noisy_n": 30.0, "drift_n_per_s": 1.0}

    def run_faults(self, faults, ts, measured_exit=0, **kw):
        r = row(1, measured=summary(faults=faults, ts=ts, injected_at_s=10.0, **kw), planned=summary(ts=ts),
                measured_exit=measured_exit)
        return mc.evaluate([r], COGIRO)

    def fallback(self, node=5, time_s=12.055):
        return {"time_s": time_s, "node": node, "code": "tension_noisy", "detail": 40.0, "in_force_s": time_s + 0.004}

    def test_the_failing_gauges_fallback_is_its_designed_handling(self):
        ev = self.run_faults([], draw(gauge=self.gauge), measured_exit=3, gauge_fallbacks=[self.fallback()])
        self.assertTrue(ev.passed, mc.target_table(ev))
        self.assertEqual(target(ev, "each injected event detected").count, "1/1")
        self.assertEqual(target(ev, "no degraded run").count, "1/1")
        self.assertIn("detected (tension_noisy; the cable fell back to planned tension) after 55 ms",
                      "\n".join(ev.injected))

    def test_a_fallback_of_another_gauge_or_before_the_failure_fails(self):
        for wrong in (self.fallback(node=4), self.fallback(time_s=11.9)):
            ev = self.run_faults([], draw(gauge=self.gauge), measured_exit=3, gauge_fallbacks=[wrong])
            self.assertFalse(target(ev, "no fault except").passed, wrong)
            self.assertFalse(target(ev, "no degraded run").passed, wrong)
            self.assertFalse(target(ev, "each injected event detected").passed, wrong)
            self.assertFalse(ev.passed)

    def test_a_run_degraded_by_anything_else_as_well_fails(self):
        refused = [{"kind": "calibration_refused", "detail": "no estimate"},
                   {"kind": "gauge_fallback", "detail": "winch 5: tension_noisy"}]
        ev = self.run_faults([], draw(gauge=self.gauge), measured_exit=3, gauge_fallbacks=[self.fallback()],
                             failures=refused)
        self.assertEqual(target(ev, "each injected event detected").count, "1/1")
        self.assertFalse(target(ev, "no degraded run").passed)
        self.assertFalse(ev.passed)

    def test_restart_timeout_of_the_restarted_node_is_injected_and_detected(self):
        ev = self.run_faults([{"time_s": 10.028, "node": 3, "code": "feedback_timeout", "winch_code": ""}],
                             draw(restart=self.restart))
        self.assertTrue(ev.passed, mc.target_table(ev))
        self.assertEqual(target(ev, "each injected event detected").count, "1/1")
        self.assertIn("detected (feedback_timeout) after 28 ms", "\n".join(ev.injected))

    def test_a_timeout_of_another_node_is_not_injected(self):
        ev = self.run_faults([{"time_s": 10.028, "node": 4, "code": "feedback_timeout", "winch_code": ""}],
                             draw(restart=self.restart))
        self.assertFalse(target(ev, "no fault except").passed)
        self.assertFalse(target(ev, "each injected event detected").passed)

    def test_an_undetected_restart_fails(self):
        ev = self.run_faults([], draw(restart=self.restart))
        self.assertEqual(target(ev, "each injected event detected").count, "0/1")
        self.assertFalse(ev.passed)

    def test_gauge_fault_on_its_node_from_its_time_on_is_injected(self):
        stale = {"time_s": 12.05, "node": 5, "code": "winch_fault", "winch_code": "tension_sensor_stale"}
        ev = self.run_faults([stale], draw(gauge=self.gauge))
        self.assertTrue(ev.passed, mc.target_table(ev))
        early = dict(stale, time_s=11.9)
        self.assertFalse(target(self.run_faults([early], draw(gauge=self.gauge)), "no fault except").passed)

    def test_slack_is_never_injected(self):
        slack = {"time_s": 12.05, "node": 5, "code": "winch_fault", "winch_code": "slack_cable"}
        ev = self.run_faults([slack], draw(gauge=self.gauge))
        self.assertFalse(target(ev, "no slack").passed)
        self.assertFalse(target(ev, "each injected event detected").passed)

    def test_a_cable_below_its_bound_is_slack_without_a_fault_at_the_edge(self):
        def run(low_n):
            s = summary(faults=[])
            s["tension_bounds_n"] = [100.0, 5000.0]
            s["tensions"][1]["min_n"] = low_n
            return mc.evaluate([row(1, measured=s)], COGIRO)
        self.assertTrue(target(run(100.0), "no slack").passed)
        ev = run(99.9)
        self.assertFalse(target(ev, "no slack").passed)
        self.assertIn("slack: cable 2 at 99.9 N, below its 100 N bound", "\n".join(ev.failed[1]))

    def test_an_event_after_the_run_ended_is_not_counted(self):
        ev = self.run_faults([], draw(gauge=self.gauge), simulated_s=5.0)
        self.assertEqual(target(ev, "each injected event detected").count, "0/0")
        self.assertIn("not reached (the run ended at 5.000 s)", "\n".join(ev.injected))


def fake_sim(folder, body):
    path = os.path.join(folder, "fake_sim")
    with open(path, "w") as f:
        f.write("#!/bin/sh\n" + body + "\n")
    os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR)
    return path


class BrokenRunTest(unittest.TestCase):
    """A run that hangs, crashes or prints no JSON keeps its row with the error and the command."""

    def run_one(self, body, timeout_s=30.0):
        with tempfile.TemporaryDirectory() as d:
            sim = fake_sim(d, body)
            r = mc.run_sample(7, COGIRO, sim, d, timeout_s)
            mc.write_csv([r], os.path.join(d, "samples.csv"))
            with open(os.path.join(d, "samples.csv"), newline="") as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(len(rows), 1)
            self.assertEqual(rows[0]["seed"], "7")
            self.assertIn("--tolerance-sample 7 --seed 7", rows[0]["measured_command"])
            return r, rows[0], mc.evaluate([r], COGIRO)

    def test_hung_run(self):
        r, csv_row, ev = self.run_one("sleep 30", timeout_s=0.5)
        self.assertEqual(csv_row["measured_error"], "timed out after 0.5 s (killed)")
        self.assertEqual(csv_row["measured_exit_code"], "")
        self.assertFalse(ev.passed)
        self.assertIn("timed out", "; ".join(ev.failed[7]))

    def test_invalid_json(self):
        r, csv_row, ev = self.run_one("echo '{\"completed\": tru'; echo 'boom' >&2; exit 0")
        self.assertIn("no valid JSON summary", csv_row["measured_error"])
        self.assertIn("stderr: boom", csv_row["planned_error"])
        self.assertFalse(target(ev, "all complete").passed)

    def test_crash(self):
        r, csv_row, ev = self.run_one("kill -SEGV $$")
        self.assertIn("killed by signal SIGSEGV", csv_row["measured_error"])
        self.assertFalse(ev.passed)

    def test_refusal_exit_2_with_a_summary(self):
        s = json.dumps(summary(completed=False) | {"error": "trajectory refused: outside the frame"})
        r, csv_row, ev = self.run_one(f"cat <<'EOF'\n{s}\nEOF\nexit 2")
        self.assertIn("trajectory refused: outside the frame", csv_row["measured_error"])
        self.assertFalse(target(ev, "all complete").passed)


class CalibrateTest(unittest.TestCase):
    """--calibrate: the draw's calibration runs first; a refused one (or one without its corrected robot file)
    fails the draw without running it, a good one's robot file is the model of both runs."""

    def run_one(self, calibration_json, writes_file, reuse=False, earlier=None):
        good = json.dumps(summary())
        write = 'printf "{}" > "$out/calibrated_robot.json"' if writes_file else ":"
        body = ('out=""; scenario=""; prev=""\n'
                'for a in "$@"; do [ "$prev" = --out ] && out=$a; [ "$prev" = --scenario ] && scenario=$a; '
                'prev=$a; done\n'
                'echo "$@" >> "$out/../../args.txt"\n'
                f'if [ "$scenario" = cogiro-tolerance-calibration ]; then {write}; cat <<\'EOF\'\n'
                f'{json.dumps(summary() | {"calibration": calibration_json})}\nEOF\nexit 0; fi\n'
                f"cat <<'EOF'\n{good}\nEOF\nexit 0")
        with tempfile.TemporaryDirectory() as d:
            sim = fake_sim(d, body)
            if earlier is not None:  # what an earlier run left: its summary and its robot file
                folder = os.path.join(d, "runs", "seed-5", "calibration")
                os.makedirs(folder)
                with open(os.path.join(folder, "summary.json"), "w") as f:
                    f.write(earlier)
                with open(os.path.join(folder, "calibrated_robot.json"), "w") as f:
                    f.write("{}")
            row = mc.run_sample(5, COGIRO, sim, d, 30.0, calibrate=True, reuse_calibrations=reuse)
            calls = open(os.path.join(d, "runs", "args.txt")).read().splitlines() \
                if os.path.exists(os.path.join(d, "runs", "args.txt")) else []
            return row, calls, mc.evaluate([row], COGIRO), d

    def test_a_refused_calibration_fails_the_draw_and_runs_nothing_after_it(self):
        row, calls, ev, _ = self.run_one({"status": "refused", "message": "32 measurements for 64 unknowns"}, False)
        self.assertEqual(len(calls), 1)
        self.assertIn("--scenario cogiro-tolerance-calibration --tolerance-sample 5 --seed 5", calls[0])
        self.assertEqual(row["calibration_error"], "calibration refused: 32 measurements for 64 unknowns")
        self.assertIn("not run: calibration refused", row["measured_error"])
        self.assertFalse(target(ev, "all complete").passed)

    def test_a_calibration_without_its_robot_file_fails_the_draw(self):
        row, calls, ev, _ = self.run_one({"status": "ok"}, False)
        self.assertEqual(len(calls), 1)
        self.assertIn("no calibrated robot file", row["calibration_error"])
        self.assertFalse(ev.passed)

    def test_a_good_calibration_is_the_model_of_both_runs(self):
        row, calls, ev, d = self.run_one({"status": "ok", "encoder_zero_error_max_mm": 0.1}, True)
        self.assertEqual(row["calibration_error"], "")
        self.assertEqual(row["calibration_encoder_zero_error_max_mm"], 0.1)
        model = os.path.join(d, "runs", "seed-5", "calibration", "calibrated_robot.json")
        self.assertEqual(len(calls), 3)
        for mode, call in zip(("measured", "planned"), calls[1:]):
            self.assertIn(f"--scenario feedback-main --feedback {mode} --tolerance-sample 5 --seed 5 "
                          f"--model-robot {model}", call)
        self.assertTrue(ev.passed)
        self.assertIn("cogiro-tolerance-calibration --tolerance-sample 5 --seed 5 && ", row["measured_rerun"])
        self.assertIn("--model-robot out/sim/cogiro-tolerance-calibration/calibrated_robot.json",
                      row["measured_rerun"])


    def test_reused_an_earlier_calibration_is_not_run_again_and_is_the_model(self):
        earlier = json.dumps(summary() | {"calibration": {"status": "ok", "encoder_zero_error_max_mm": 0.2}})
        row, calls, ev, _ = self.run_one({"status": "ok", "encoder_zero_error_max_mm": 0.1}, True, reuse=True,
                                         earlier=earlier)
        self.assertEqual(len(calls), 2, calls)
        self.assertTrue(all("cogiro-tolerance-calibration" not in c for c in calls))
        self.assertEqual(row["calibration_encoder_zero_error_max_mm"], 0.2)
        self.assertTrue(ev.passed)

    def test_reuse_without_an_earlier_calibration_or_with_a_broken_one_calibrates(self):
        for earlier in (None, "not json", "[1, 2]"):
            row, calls, _, _ = self.run_one({"status": "ok", "encoder_zero_error_max_mm": 0.1}, True, reuse=True,
                                            earlier=earlier)
            self.assertEqual(len(calls), 3, earlier)
            self.assertEqual(row["calibration_encoder_zero_error_max_mm"], 0.1, earlier)


class ArgumentTest(unittest.TestCase):
    def main(self, *argv):
        err = io.StringIO()
        with redirect_stderr(err), redirect_stdout(io.StringIO()):
            code = mc.main(list(argv))
        return code, err.getvalue()

    def test_bad_values_are_named(self):
        sim = sys.executable  # any executable: the arguments are refused before it would run
        for argv, named in (((["--robot", "delta", "--samples", "1"]), "'delta'"),
                            ((["--robot", "cogiro", "--samples", "0"]), "--samples '0'"),
                            ((["--robot", "cogiro", "--samples", "x"]), "--samples 'x'"),
                            ((["--robot", "cogiro", "--samples", "1", "--jobs", "0"]), "--jobs '0'"),
                            ((["--robot", "cogiro", "--samples", "1", "--first-seed", "-1"]), "--first-seed '-1'"),
                            ((["--robot", "cogiro", "--samples", "1", "--timeout", "0"]), "--timeout"),
                            ((["--robot", "cogiro", "--samples", "1", "--sim", "/nonexistent/cdpr_sim"]),
                             "/nonexistent/cdpr_sim"),
                            ((["--samples", "1"]), "--robot"),
                            ((["--robot", "cogiro", "--samples", "1", "--reuse-calibrations"]),
                             "--reuse-calibrations without --calibrate"),
                            ((["--robot", "camera", "--samples", "1", "--calibrate"]),
                             "--calibrate with --robot camera: the camera robot has no calibration scenario")):
            extra = [] if "--sim" in argv else ["--sim", sim]
            code, err = self.main(*argv, *extra, "--no-plots")
            self.assertEqual(code, 2, argv)
            self.assertIn(named, err, argv)


@unittest.skipUnless(os.environ.get("CDPR_SIM"), "CDPR_SIM (the cdpr_sim to run) is not set")
class RealRunTest(unittest.TestCase):
    """One draw through cdpr_sim: the row holds what cdpr_sim itself prints for the same command, and the
    script's exit code is the evaluation's verdict."""

    def test_one_sample(self):
        sim = os.environ["CDPR_SIM"]
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "mc")
            run = subprocess.run([sys.executable, os.path.join(SCRIPTS, "robustness_montecarlo.py"), "--robot",
                                  "cogiro", "--samples", "1", "--first-seed", "3", "--jobs", "2", "--sim", sim,
                                  "--out", out], capture_output=True, text=True, timeout=300)
            self.assertIn(run.returncode, (0, 1), run.stderr)
            with open(os.path.join(out, "samples.csv"), newline="") as f:
                rows = list(csv.DictReader(f))
            self.assertEqual([r["seed"] for r in rows], ["3"])
            with open(os.path.join(out, "summary.md")) as f:
                text = f.read()
            self.assertEqual(run.returncode == 0, "Overall: **PASS**" in text)
            self.assertEqual(run.returncode == 1, "| FAIL |" in run.stdout)
            for png in ("montecarlo_cdf.png", "montecarlo_scatter.png"):
                self.assertGreater(os.path.getsize(os.path.join(out, png)), 1000)
            for mode in mc.MODES:
                direct = subprocess.run(mc.sim_command(sim, COGIRO.scenario, mode, 3, os.path.join(d, mode)),
                                        capture_output=True, text=True, timeout=120)
                s = json.loads(direct.stdout)
                r = rows[0]
                self.assertEqual(r[f"{mode}_exit_code"], str(direct.returncode))
                self.assertEqual(r[f"{mode}_completed"], str(s["completed"]))
                self.assertEqual(float(r[f"{mode}_tracking_max_mm"]), s["tracking_error_max_mm"])
                self.assertEqual(float(r[f"{mode}_dX_end_mm"]), s["dX_end_mm"])
                self.assertEqual(float(r[f"{mode}_tension_min_n"]), min(t["min_n"] for t in s["tensions"]))
                self.assertEqual(int(r[f"{mode}_fault_count"]), len(s["faults"]))
                self.assertEqual(r[f"{mode}_error"], "")
            self.assertEqual(float(rows[0]["cable1_ea0_factor"]),
                             s["tolerance_sample"]["cables"][0]["axial_stiffness_factor"])


if __name__ == "__main__":
    unittest.main()
