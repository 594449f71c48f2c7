"""cdpr_coordinator and cdpr_robot_emulator as two processes on one bus, against the wall clock.

On the UDP bus (the default) run inside a private lo-only network namespace (scripts/run_in_netns.sh); with
--bus socketcan:vcan0 in the test VM (tests/realtime/vm_pair_test.sh). Cases (default all but preflight):
  main      the scenario completes without faults; the true tracking error of Pc (max and rms, away from
            stalls) is within 20 % of the lockstep run's (cdpr_sim on the same scenario, in-process, or the
            summary given with --reference); the coordinator's own estimate of Pc is within the
            ESTIMATE_*_TOLERANCE_MM of the truth (pair_analysis.py); the timing figures are printed, not
            asserted (wall-clock limits do not belong in a test on a shared machine)
  kill      the coordinator SIGKILLed mid-move: every winch holds on its own (setpoint_timeout or
            coordinator_heartbeat_lost); the time from the kill is printed
  stall     the emulator stopped 50 ms mid-move (SIGSTOP/SIGCONT): the coordinator stops on the fault and every
            winch confirms hold; the summary names the fault
  stop      'stop' typed on the coordinator's stdin mid-move: every winch confirms hold, exit 1
  mismatch  the coordinator given a robot file whose exit point differs: it refuses to move, naming the winch
            and the parameter, and nothing moves
  preflight every winch passes the check before motion (all its parameters match) and turns operational,
            then 'stop' typed at once: the run ends before the end, every winch confirms hold, and the summary
            says why: the stop, or a fault its supervision found first (what the test VM can check: it keeps
            no real time, so there the winches' heartbeats time out first, docs/realtime.md)
With --time-scale K both programs run K times slower than the wall clock (realtime/wall_clock.h), and every
wait here is K times longer: the checks are the same, in the protocol's time.
usage: realtime_pair_test.py COORDINATOR EMULATOR CDPR_SIM MAIN_SCENARIO SHORT_SCENARIO ROBOT_FILE [CASE...]
                             --out DIR [--bus URI] [--reference LOCKSTEP_SUMMARY_JSON] [--time-scale K]
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time

import pair_analysis

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
for name in ("coordinator", "emulator", "cdpr_sim", "main_scenario", "short_scenario", "robot_file"):
    parser.add_argument(name)
parser.add_argument("cases", nargs="*", metavar="CASE",
                    help="main, kill, stall, stop, mismatch, preflight (default all but preflight)")
parser.add_argument("--out", required=True, help="the directory for the runs' logs")
parser.add_argument("--bus", default="udp:239.74.163.2:43113")
parser.add_argument("--reference", help="cdpr_sim --json's summary of the lockstep run of MAIN_SCENARIO "
                                        "(default: run cdpr_sim here)")
parser.add_argument("--time-scale", type=float, default=1.0,
                    help="both programs' --time-scale (1..100, default 1: real time)")
args = parser.parse_args()
if not 1.0 <= args.time_scale <= 100.0:
    parser.error("--time-scale %g: expected 1..100" % args.time_scale)
SCALE = args.time_scale
SCALED = ["--time-scale", "%g" % SCALE] if SCALE != 1.0 else []


def wall_s(protocol_s):
    """The wall time of `protocol_s` seconds of the programs' clock."""
    return protocol_s * SCALE


def programs_ns():
    """The programs' clock (their monotonic_ns): CLOCK_MONOTONIC over the time scale."""
    return int(time.monotonic_ns() / SCALE)
coordinator, emulator, cdpr_sim = args.coordinator, args.emulator, args.cdpr_sim
main_scenario, short_scenario, robot_file, out_dir = args.main_scenario, args.short_scenario, args.robot_file, args.out
cases = args.cases or ["mismatch", "stop", "kill", "stall", "main"]
for unknown in set(cases) - {"main", "kill", "stall", "stop", "mismatch", "preflight"}:
    parser.error("unknown case '%s'" % unknown)
os.makedirs(out_dir, exist_ok=True)
BUS = args.bus
WINCHES = 8
# The protocol's timeouts (the winch's setpoint 20 ms, the coordinator's feedback 30 ms) are shorter than the
# stalls of a loaded shared CI machine (28-30 ms measured with 20 runnable processes on 2 cores), which stop a
# run there as they would stop the robot. The runs that must complete give both sides 250 ms; the stall case
# keeps the coordinator's 30 ms, which its 50 ms stall must trip.
TOLERANT_WINCHES = ["--winch-parameter", "setpoint_timeout_s=0.25"]
TOLERANT_COORDINATOR = TOLERANT_WINCHES + ["--feedback-timeout", "0.25"]
# How far the coordinator's estimate of Pc (at the instants its lengths were sampled) may be from the truth,
# away from stalls. What bounds it: the estimate assumes the platform moves as planned, and after each change
# of acceleration the platform's own transient differs (up to 1.7 mm on cogiro-trajectory's dynamic
# platform); the instant the winches sampled is known to their control period (1 ms, 0.5 mm at 0.5 m/s) plus
# any scheduling delay of the emulator (0.5 mm per ms), which makes single samples of up to 3 mm on a loaded
# machine, hence the p99 and not the max. Measured in the runs that completed at load averages 6 to 10: rms
# 0.35 to 0.45 mm, p99 1.35 to 1.52 mm, max 2.07 to 3.01 mm, where the static equilibrium of the same
# lengths is 12.1 to 12.5 mm rms, 19.1 to 19.3 mm max (docs/realtime.md).
ESTIMATE_RMS_TOLERANCE_MM = 1.0
ESTIMATE_P99_TOLERANCE_MM = 2.0
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what, flush=True)
    if not ok:
        failures.append(what)


class Emulator:
    """The emulator process, its output read as it comes: each winch's newest state and when it changed."""

    def __init__(self, scenario, name, options=()):
        self.log = open(os.path.join(out_dir, name + "_emulator.txt"), "w")
        self.proc = subprocess.Popen([emulator, "--bus", BUS, "--scenario", scenario, *SCALED, *TOLERANT_WINCHES, *options],
                                     stdout=subprocess.PIPE, text=True)
        self.state = {}
        self.changed_ns = {}
        self.lines = []
        self.lock = threading.Lock()
        threading.Thread(target=self._read, daemon=True).start()
        # The robot is powered before the coordinator starts: its first line comes once it ticks (seconds
        # under the test VM's TCG, longer than the coordinator's 3 s wait for heartbeats).
        started = self._wait(lambda: any(" winches on " in line for line in self.lines), 60)
        check(started, name + ": the emulator started")

    def _read(self):
        for line in self.proc.stdout:
            self.log.write(line)
            self.log.flush()
            words = line.split()
            # "emulator: t T s monotonic_ns NS winch N: STATE (FAULT)"
            if len(words) >= 10 and words[1] == "t" and words[6] == "winch":
                with self.lock:
                    node = int(words[7].rstrip(":"))
                    self.state[node] = (words[8], words[9].strip("()"))
                    self.changed_ns[node] = int(words[5])
            with self.lock:
                self.lines.append(line)

    def _wait(self, condition, timeout_s):
        end = time.monotonic() + wall_s(timeout_s)
        while time.monotonic() < end:
            with self.lock:
                if condition():
                    return True
            if self.proc.poll() is not None:
                return False
            time.sleep(0.005)
        return False

    def wait_all(self, state, timeout_s):
        return self._wait(lambda: len(self.state) == WINCHES and all(s[0] == state for s in self.state.values()),
                          timeout_s)

    def states(self):
        with self.lock:
            return dict(self.state), dict(self.changed_ns)

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        time.sleep(0.1)
        self.log.close()


def start_coordinator(scenario, name, extra=()):
    out = os.path.join(out_dir, name)
    return subprocess.Popen([coordinator, "--bus", BUS, "--scenario", scenario, "--quiet", "--out", out,
                             "--json", *SCALED, *extra], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def finish(proc, timeout_s=60):
    try:
        out, err = proc.communicate(timeout=wall_s(timeout_s))
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate()
        check(False, "the coordinator ended within %d s" % timeout_s)
    sys.stdout.write(err)
    return proc.returncode, out, err


def summary_of(out):
    try:
        return json.loads(out)
    except ValueError:
        check(False, "the coordinator printed a JSON summary: %r" % out[:300])
        return {}


def fault_codes(s):
    return [f["code"] for f in s.get("faults", [])]


def lockstep_reference():
    """cdpr_sim's summary of MAIN_SCENARIO in lockstep (the plant's truth against the target), or --reference."""
    if args.reference:
        with open(args.reference) as f:
            return json.load(f)
    lockstep = subprocess.run([cdpr_sim, "--scenario", main_scenario, "--bus", "inproc:", "--in-process", "--quiet",
                               "--json", "--out", os.path.join(out_dir, "lockstep")], capture_output=True, text=True)
    return json.loads(lockstep.stdout)


def case_main():
    reference = lockstep_reference()
    logs = {name: os.path.join(out_dir, "main_%s.csv" % name) for name in ("truth", "target", "estimate")}
    emu = Emulator(main_scenario, "main", ["--truth-log", logs["truth"]])
    failures_before = len(failures)
    rc, out, err = finish(start_coordinator(main_scenario, "main", TOLERANT_COORDINATOR +
                                          ["--target-log", logs["target"], "--estimate-log", logs["estimate"]]),
                        timeout_s=120)
    emu.stop()
    s = summary_of(out)
    check(rc == 0, "main: the coordinator exits 0 (exit %d)" % rc)
    check(s.get("completed") is True and not s.get("faults"), "main: the trajectory completed without faults (%s)" %
          fault_codes(s))
    # The emulator's plant is the truth (what a laser tracker would measure), joined with the coordinator's
    # targets on CLOCK_MONOTONIC. A stall of the coordinator on a loaded machine (up to 100 ms seen here) leaves
    # the winches without setpoints, and they catch up at their acceleration limit: a real tracking error,
    # reported with the whole run's figures; the comparison with lockstep is on the exchanges away from stalls.
    target, truth, estimate = (pair_analysis.read_csv(logs[n]) for n in ("target", "truth", "estimate"))
    stalls = pair_analysis.stall_instants(target)
    (all_max, all_rms), (away_max, away_rms), n_all, n_away, _ = pair_analysis.distance_to_truth(target, truth, stalls)
    want_max, want_rms = reference["tracking_error_max_mm"], reference["tracking_error_rms_mm"]
    print("main: true tracking error of Pc: whole run max %.3f mm, rms %.3f mm; away from stalls (%d of %d "
          "exchanges, %d stalls) max %.3f mm, rms %.3f mm; lockstep max %.3f mm, rms %.3f mm; the coordinator's "
          "own (of its estimate) max %.3f mm, rms %.3f mm" %
          (all_max, all_rms, n_away, n_all, len(stalls), away_max, away_rms, want_max, want_rms,
           s.get("tracking_error_max_mm", float("nan")), s.get("tracking_error_rms_mm", float("nan"))), flush=True)
    check(n_away > 0.5 * n_all, "main: most of the run away from stalls")
    for name, got, want in (("max", away_max, want_max), ("rms", away_rms, want_rms)):
        check(abs(got - want) <= 0.2 * want,
              "main: true tracking %s away from stalls %.3f mm within 20 %% of the lockstep run's %.3f mm" %
              (name, got, want))
    estimate_figures = check_estimate(s, estimate, truth, stalls)
    print(pair_analysis.timing_line(s), flush=True)
    # Everything above in one file, for scripts/realtime_timing.py's table.
    figures = {"scenario": main_scenario, "bus": BUS, "passed": len(failures) == failures_before,
               "completed": s.get("completed") is True, "faults": fault_codes(s),
               "timing": s.get("timing", {}), "stalls": len(stalls), "exchanges": n_all, "exchanges_away": n_away,
               "true_tracking_mm": {"max": all_max, "rms": all_rms, "away_max": away_max, "away_rms": away_rms},
               "lockstep_mm": {"max": want_max, "rms": want_rms}, **estimate_figures,
               "scheduling": [line.split(": ", 1)[1] for line in err.splitlines()
                              if "SCHED_FIFO" in line or "mlockall" in line or "memory locked" in line]}
    with open(os.path.join(out_dir, "main_figures.json"), "w") as f:
        json.dump(figures, f, indent=1)


def check_estimate(s, estimate, truth, stalls):
    """The coordinator's estimate of Pc against the truth at the instants its lengths were sampled."""
    (_, _), (est_max, est_rms), _, n_est, est = pair_analysis.distance_to_truth(estimate, truth, stalls)
    (_, _), (static_max, static_rms), _, _, _ = pair_analysis.distance_to_truth(estimate, truth, stalls, (4, 5, 6))
    est_p99 = pair_analysis.percentile(est, 0.99) if est else float("nan")
    print("main: the coordinator's estimate of Pc (%s) against the truth, away from stalls (%d samples): max "
          "%.3f mm, p99 %.3f mm, rms %.3f mm; the static equilibrium of the same lengths: max %.3f mm, rms %.3f mm" %
          (s.get("platform_estimate"), n_est, est_max, est_p99, est_rms, static_max, static_rms), flush=True)
    check(n_est > 0.5 * len(estimate), "main: the estimate log joins the truth, mostly away from stalls")
    check(est_rms <= ESTIMATE_RMS_TOLERANCE_MM and est_p99 <= ESTIMATE_P99_TOLERANCE_MM,
          "main: the estimate of Pc against the truth: rms %.3f mm within %.1f mm, p99 %.3f mm within %.1f mm" %
          (est_rms, ESTIMATE_RMS_TOLERANCE_MM, est_p99, ESTIMATE_P99_TOLERANCE_MM))
    return {"estimate_mm": {"away_max": est_max, "away_p99": est_p99, "away_rms": est_rms},
            "static_estimate_mm": {"away_max": static_max, "away_rms": static_rms},
            "platform_estimate": s.get("platform_estimate")}


def mid_move(name, act, coordinator_options=TOLERANT_COORDINATOR):
    """Starts the pair on the short scenario, waits for every winch operational, lets it move 1 s, then act()."""
    emu = Emulator(short_scenario, name)
    proc = start_coordinator(short_scenario, name, coordinator_options)
    moving = emu.wait_all("operational", 15)
    check(moving, name + ": every winch operational")
    time.sleep(wall_s(1.0))
    acted_ns = programs_ns()
    act(proc, emu)
    return emu, proc, acted_ns


def case_kill():
    emu, proc, killed_ns = mid_move("kill", lambda p, e: p.kill())
    proc.communicate()
    held = emu.wait_all("hold", 5)
    states, changed = emu.states()
    emu.stop()
    check(held, "kill: every winch in hold after the coordinator was killed (%s)" % states)
    causes = {f for _, f in states.values()}
    check(causes <= {"setpoint_timeout", "coordinator_heartbeat_lost"},
          "kill: each winch held for the lost coordinator (%s)" % sorted(causes))
    if held:
        print("kill: every winch in hold %.1f ms after the kill (setpoint timeout 250 ms, coordinator heartbeat "
              "timeout 300 ms)" % ((max(changed.values()) - killed_ns) * 1e-6))


def case_stall():
    def stall(_, e):
        e.proc.send_signal(signal.SIGSTOP)
        time.sleep(wall_s(0.05))
        e.proc.send_signal(signal.SIGCONT)
    emu, proc, _ = mid_move("stall", stall, TOLERANT_WINCHES)
    rc, out, _ = finish(proc)
    held = emu.wait_all("hold", 5)
    emu.stop()
    s = summary_of(out)
    print("stall: the coordinator's faults: %s" % fault_codes(s))
    check(rc == 1 and fault_codes(s)[:1] == ["feedback_timeout"],
          "stall: the coordinator stopped on feedback_timeout (exit %d)" % rc)
    check(s.get("all_holding") is True and held, "stall: every winch confirmed hold")


def case_stop():
    def type_stop(p, _):
        p.stdin.write("stop\n")
        p.stdin.flush()
    emu, proc, _ = mid_move("stop", type_stop)
    rc, out, _ = finish(proc)
    held = emu.wait_all("hold", 5)
    emu.stop()
    s = summary_of(out)
    check(rc == 1, "stop: the coordinator exits 1, stopped before the end (exit %d)" % rc)
    check(s.get("stopped") == "'stop' typed" and s.get("all_holding") is True,
          "stop: the summary says 'stop' typed and every winch confirmed hold")
    check(not s.get("faults"), "stop: no fault (%s)" % fault_codes(s))
    check(held, "stop: every winch in hold on the emulator's side")


def case_mismatch():
    robot = json.load(open(robot_file))
    robot["exit_points_A"][2][0] += 0.1
    moved = os.path.join(out_dir, "cogiro-moved-exit.json")
    json.dump(robot, open(moved, "w"))
    emu = Emulator(short_scenario, "mismatch")
    rc, _, err = finish(start_coordinator(short_scenario, "mismatch", TOLERANT_COORDINATOR + ["--robot", moved]))
    time.sleep(wall_s(0.2))
    states, _ = emu.states()
    emu.stop()
    check(rc == 2, "mismatch: the coordinator exits 2 (exit %d)" % rc)
    check("winch 3 exit_point_x_m: winch has" in err, "mismatch: winch 3's exit_point_x_m is named")
    check("refusing to move" in err, "mismatch: it refuses to move")
    check(all(s[0] == "pre_operational" for s in states.values()) and len(states) == WINCHES,
          "mismatch: every winch still pre-operational (%s)" % states)


def case_preflight():
    emu = Emulator(short_scenario, "preflight")
    proc = start_coordinator(short_scenario, "preflight", TOLERANT_COORDINATOR)
    check(emu.wait_all("operational", 15), "preflight: every winch operational")
    try:
        proc.stdin.write("stop\n")
        proc.stdin.flush()
    except BrokenPipeError:
        check(False, "preflight: the coordinator still running to be stopped")
    rc, out, err = finish(proc)
    held = emu.wait_all("hold", 5)
    states, _ = emu.states()
    emu.stop()
    s = summary_of(out)
    print("preflight: the coordinator's faults: %s" % fault_codes(s))
    matched = re.search(r"before motion: every winch present, (\d+) parameters match", err)
    check(matched is not None and int(matched.group(1)) > 0,
          "preflight: every winch present and every parameter matches (%s)" % (matched and matched.group(0)))
    why = s.get("stopped") or ("fault " + ", ".join(fault_codes(s)) if fault_codes(s) else None)
    check(rc == 1 and why is not None and s.get("all_holding") is True,
          "preflight: stopped before the end (%s), every winch confirmed hold (exit %d)" % (why, rc))
    check(held, "preflight: every winch in hold on the emulator's side (%s)" % states)


for case in cases:
    print("== " + case, flush=True)
    {"main": case_main, "kill": case_kill, "stall": case_stall, "stop": case_stop, "mismatch": case_mismatch,
     "preflight": case_preflight}[case]()
print("FAILED: " + "; ".join(failures) if failures else "PASS", flush=True)
sys.exit(1 if failures else 0)
