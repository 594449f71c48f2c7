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
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what, flush=True)
    if not ok:
        failures.append(what)


class Emulator:
    """The emulator process, its output read as it comes: each winch's newest state and when it changed."""

    def __init__(self, scenario, name):
        self.log = open(os.path.join(out_dir, name + "_emulator.txt"), "w")
        self.proc = subprocess.Popen([emulator, "--bus", BUS, "--scenario", scenario], stdout=subprocess.PIPE,
                                     text=True)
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


def case_main():
    lockstep = subprocess.run([cdpr_sim, "--scenario", main_scenario, "--bus", "inproc:", "--in-process", "--quiet",
                               "--json", "--out", os.path.join(out_dir, "lockstep")], capture_output=True, text=True)
    reference = json.loads(lockstep.stdout)["tracking_max_mm"]
    emu = Emulator(main_scenario, "main")
    rc, out, _ = finish(start_coordinator(main_scenario, "main"), timeout_s=120)
    emu.stop()
    s = summary_of(out)
    check(rc == 0, "main: the coordinator exits 0 (exit %d)" % rc)
    check(s.get("completed") is True and not s.get("faults"), "main: the trajectory completed without faults (%s)" %
          fault_codes(s))
    got = s.get("tracking_max_mm", float("nan"))
    print("main: tracking error max %.3f mm in real time, %.3f mm in lockstep (ratio %.3f)" %
          (got, reference, got / reference), flush=True)
    check(abs(got - reference) <= 0.2 * reference, "main: tracking within 20 % of the lockstep run's")
    print_timing(s)


def mid_move(name, act):
    """Starts the pair on the short scenario, waits for every winch operational, lets it move 1 s, then act()."""
    emu = Emulator(short_scenario, name)
    proc = start_coordinator(short_scenario, name)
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
        print("kill: every winch in hold %.1f ms after the kill" % ((max(changed.values()) - killed_ns) * 1e-6))


def case_stall():
    def stall(_, e):
        e.proc.send_signal(signal.SIGSTOP)
        time.sleep(0.05)
        e.proc.send_signal(signal.SIGCONT)
    emu, proc, _ = mid_move("stall", stall)
    rc, out, _ = finish(proc)
    held = emu.wait_all("hold", 5)
    emu.stop()
    s = summary_of(out)
    print("stall: the coordinator's faults: %s" % fault_codes(s))
    check(rc == 1 and s.get("faults"), "stall: the coordinator stopped on a fault (exit %d)" % rc)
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
    rc, _, err = finish(start_coordinator(short_scenario, "mismatch", ["--robot", moved]))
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
