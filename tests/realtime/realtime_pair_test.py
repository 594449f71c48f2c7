"""cdpr_coordinator and cdpr_robot_emulator as two processes on the UDP bus, against the wall clock.

Run inside a private lo-only network namespace (scripts/run_in_netns.sh). Cases (argv[5:], default all):
  main      the scenario completes without faults; the tracking error of Pc (max) is within 20 % of the
            lockstep run's (cdpr_sim on the same scenario, in-process); the timing figures are printed, not
            asserted (wall-clock limits do not belong in a test on a shared machine)
  kill      the coordinator SIGKILLed mid-move: every winch holds on its own (setpoint_timeout or
            coordinator_heartbeat_lost); the time from the kill is printed
  stall     the emulator stopped 50 ms mid-move (SIGSTOP/SIGCONT): the coordinator stops on the fault and every
            winch confirms hold; the summary names the fault
  stop      'stop' typed on the coordinator's stdin mid-move: every winch confirms hold, exit 1
  mismatch  the coordinator given a robot file whose exit point differs: it refuses to move, naming the winch
            and the parameter, and nothing moves
usage: realtime_pair_test.py COORDINATOR EMULATOR CDPR_SIM OUT_DIR MAIN_SCENARIO SHORT_SCENARIO ROBOT_FILE [CASE...]
"""
import json
import os
import signal
import subprocess
import sys
import threading
import time

coordinator, emulator, cdpr_sim, out_dir, main_scenario, short_scenario, robot_file = sys.argv[1:8]
cases = sys.argv[8:] or ["mismatch", "stop", "kill", "stall", "main"]
os.makedirs(out_dir, exist_ok=True)
BUS = "udp:239.74.163.2:43113"
WINCHES = 8
# The protocol's timeouts (the winch's setpoint 20 ms, the coordinator's feedback 30 ms) are shorter than the
# stalls of a loaded shared CI machine (28-30 ms measured with 20 runnable processes on 2 cores), which stop a
# run there as they would stop the robot. The runs that must complete give both sides 250 ms; the stall case
# keeps the coordinator's 30 ms, which its 50 ms stall must trip.
TOLERANT_WINCHES = ["--winch-parameter", "setpoint_timeout_s=0.25"]
TOLERANT_COORDINATOR = TOLERANT_WINCHES + ["--feedback-timeout", "0.25"]
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what, flush=True)
    if not ok:
        failures.append(what)


class Emulator:
    """The emulator process, its output read as it comes: each winch's newest state and when it changed."""

    def __init__(self, scenario, name, options=()):
        self.log = open(os.path.join(out_dir, name + "_emulator.txt"), "w")
        self.proc = subprocess.Popen([emulator, "--bus", BUS, "--scenario", scenario, *TOLERANT_WINCHES, *options],
                                     stdout=subprocess.PIPE, text=True)
        self.state = {}
        self.changed_ns = {}
        self.lines = []
        self.lock = threading.Lock()
        threading.Thread(target=self._read, daemon=True).start()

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

    def wait_all(self, state, timeout_s):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            with self.lock:
                if len(self.state) == WINCHES and all(s[0] == state for s in self.state.values()):
                    return True
            time.sleep(0.005)
        return False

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
                             "--json", *extra], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def finish(proc, timeout_s=60):
    try:
        out, err = proc.communicate(timeout=timeout_s)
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


def print_timing(s):
    t = s.get("timing", {})
    print("timing: exchange period p50 %.3f ms, p99 %.3f ms, max %.3f ms, deadline misses %d, late frames %d "
          "(%d exchanges; load: whatever else runs on this machine)" %
          (t.get("period_p50_ms", 0), t.get("period_p99_ms", 0), t.get("period_max_ms", 0),
           t.get("deadline_misses", 0), t.get("late_frames", 0), t.get("exchanges", 0)), flush=True)


def fault_codes(s):
    return [f["code"] for f in s.get("faults", [])]


def read_csv(path):
    rows = [line.strip().split(",") for line in open(path)][1:]
    return [(int(r[0]), float(r[1]), float(r[2]), float(r[3])) for r in rows if len(r) == 4]


def truth_tracking(target_rows, truth_rows):
    """|true Pc - target| at every exchange of the running trajectory, the truth interpolated linearly between
    its 10 ms samples (at 0.5 m/s the interpolation is exact on a straight move, and off by at most a_max
    (10 ms)^2 / 8 = 6 um at 0.5 m/s^2). Returns (max, rms) over all exchanges and over those at least 1 s
    after a stall (an exchange more than 8 ms after the one before), and the counts."""
    truth_t = [r[0] for r in truth_rows]
    errors, away = [], []
    last_stall, previous = None, None
    j = 0
    for t, x, y, z in target_rows:
        if previous is not None and t - previous > 8_000_000:
            last_stall = t
        previous = t
        while j + 1 < len(truth_t) and truth_t[j + 1] < t:
            j += 1
        if j + 1 >= len(truth_t) or truth_t[j] > t:
            continue
        a, b = truth_rows[j], truth_rows[j + 1]
        w = (t - a[0]) / (b[0] - a[0])
        e = sum((a[k] + w * (b[k] - a[k]) - p) ** 2 for k, p in ((1, x), (2, y), (3, z))) ** 0.5 * 1e3
        errors.append(e)
        if last_stall is None or t - last_stall >= 1_000_000_000:
            away.append(e)

    def stats(v):
        return (max(v), (sum(e * e for e in v) / len(v)) ** 0.5) if v else (float("nan"), float("nan"))
    return stats(errors), stats(away), len(errors), len(away)


def case_main():
    # The reference: cdpr_sim on the same scenario in lockstep, the plant's truth against the target.
    lockstep = subprocess.run([cdpr_sim, "--scenario", main_scenario, "--bus", "inproc:", "--in-process", "--quiet",
                               "--json", "--out", os.path.join(out_dir, "lockstep")], capture_output=True, text=True)
    reference = json.loads(lockstep.stdout)
    truth_path = os.path.join(out_dir, "main_truth.csv")
    target_path = os.path.join(out_dir, "main_target.csv")
    emu = Emulator(main_scenario, "main", ["--truth-log", truth_path])
    rc, out, _ = finish(start_coordinator(main_scenario, "main", TOLERANT_COORDINATOR + ["--target-log", target_path]),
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
    (all_max, all_rms), (away_max, away_rms), n_all, n_away = truth_tracking(read_csv(target_path),
                                                                               read_csv(truth_path))
    print("main: true tracking error of Pc: whole run max %.3f mm, rms %.3f mm; away from stalls (%d of %d "
          "exchanges) max %.3f mm, rms %.3f mm; lockstep max %.3f mm, rms %.3f mm; the coordinator's own estimate "
          "(forward statics on the fed-back lengths) max %.3f mm, rms %.3f mm" %
          (all_max, all_rms, n_away, n_all, away_max, away_rms, reference["tracking_error_max_mm"],
           reference["tracking_error_rms_mm"], s.get("tracking_error_max_mm", float("nan")),
           s.get("tracking_error_rms_mm", float("nan"))), flush=True)
    check(n_away > 0.5 * n_all, "main: most of the run away from stalls")
    for name, got, want in (("max", away_max, reference["tracking_error_max_mm"]),
                            ("rms", away_rms, reference["tracking_error_rms_mm"])):
        check(abs(got - want) <= 0.2 * want,
              "main: true tracking %s away from stalls %.3f mm within 20 %% of the lockstep run's %.3f mm" %
              (name, got, want))
    print_timing(s)


def mid_move(name, act, coordinator_options=TOLERANT_COORDINATOR):
    """Starts the pair on the short scenario, waits for every winch operational, lets it move 1 s, then act()."""
    emu = Emulator(short_scenario, name)
    proc = start_coordinator(short_scenario, name, coordinator_options)
    moving = emu.wait_all("operational", 15)
    check(moving, name + ": every winch operational")
    time.sleep(1.0)
    acted_ns = time.monotonic_ns()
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
        time.sleep(0.05)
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
    time.sleep(0.2)
    states, _ = emu.states()
    emu.stop()
    check(rc == 2, "mismatch: the coordinator exits 2 (exit %d)" % rc)
    check("winch 3 exit_point_x_m: winch has" in err, "mismatch: winch 3's exit_point_x_m is named")
    check("refusing to move" in err, "mismatch: it refuses to move")
    check(all(s[0] == "pre_operational" for s in states.values()) and len(states) == WINCHES,
          "mismatch: every winch still pre-operational (%s)" % states)


for case in cases:
    print("== " + case, flush=True)
    {"main": case_main, "kill": case_kill, "stall": case_stall, "stop": case_stop, "mismatch": case_mismatch}[case]()
print("FAILED: " + "; ".join(failures) if failures else "PASS", flush=True)
sys.exit(1 if failures else 0)
