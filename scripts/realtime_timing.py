#!/usr/bin/python3
"""The timing table of docs/realtime.md in one command: the coordinator against the robot emulator on the UDP
bus in a private network namespace (tests/realtime/realtime_pair_test.py's main case), RUNS times, every
figure as the range over the runs, with the load the machine had. Measure on an idle machine for the target.

    scripts/realtime_timing.py [--runs N] [--scenario S] [--build DIR] [--no-build]

Beside each run, realtime_period_baseline runs the coordinator's 4 ms loop with nothing in it (the same
scheduling and clock): its deadline misses in the same run are the machine's own.

Builds cdpr_coordinator, cdpr_robot_emulator, cdpr_sim and realtime_period_baseline in the build directory
(default build/host, the host preset's) unless --no-build. Each run's logs and figures in BUILD/realtime_timing/run<i>/. Exit 0 when
every run passed realtime_pair_test.py's checks, 1 otherwise (the table is printed either way), 77 when no
private network namespace can be made here.
"""
import argparse
import datetime
import json
import os
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--runs", type=int, default=3)
parser.add_argument("--scenario", default="cogiro-trajectory")
parser.add_argument("--build", default=os.path.join(root, "build", "host"))
parser.add_argument("--no-build", action="store_true")
args = parser.parse_args()
if args.runs < 1:
    parser.error("--runs %d: expected at least 1" % args.runs)

targets = ["cdpr_coordinator", "cdpr_robot_emulator", "cdpr_sim", "realtime_period_baseline"]
if not args.no_build:
    subprocess.run(["cmake", "--build", args.build, "--target", *targets, "--", "-j2"], check=True,
                   stdout=subprocess.DEVNULL)
binaries = [os.path.join(args.build, "host_sim", "realtime", "cdpr_coordinator"),
            os.path.join(args.build, "host_sim", "realtime", "cdpr_robot_emulator"),
            os.path.join(args.build, "host_sim", "sim", "cdpr_sim")]
baseline_binary = os.path.join(args.build, "host_sim", "realtime", "realtime_period_baseline")
for b in binaries + [baseline_binary]:
    if not os.access(b, os.X_OK):
        sys.exit("realtime_timing: no %s (build it, or drop --no-build)" % b)

load_before = os.getloadavg()
runs, passed = [], True
for i in range(args.runs):
    out = os.path.join(args.build, "realtime_timing", "run%d" % (i + 1))
    command = ["sh", os.path.join(root, "scripts", "run_in_netns.sh"), sys.executable,
               os.path.join(root, "tests", "realtime", "realtime_pair_test.py"), *binaries, args.scenario,
               os.path.join(root, "tests", "sim", "scenarios", "short-move.json"),
               os.path.join(root, "host_sim", "data", "cogiro.json"), "main", "--out", out]
    # Longer than the pair's run (its lockstep reference, the preflight, the trajectory and the stop).
    baseline = subprocess.Popen([baseline_binary, "--duration", "60"], stdout=subprocess.PIPE,
                                stderr=subprocess.DEVNULL, text=True)
    result = subprocess.run(command, capture_output=True, text=True)
    baseline_out, _ = baseline.communicate()
    if result.returncode == 77:
        sys.stdout.write(result.stdout + result.stderr)
        sys.exit(77)
    path = os.path.join(out, "main_figures.json")
    if not os.path.exists(path):
        sys.stdout.write(result.stdout + result.stderr)
        sys.exit("realtime_timing: run %d left no %s" % (i + 1, path))
    with open(path) as f:
        runs.append(json.load(f))
    try:
        runs[-1]["baseline"] = json.loads(baseline_out)
    except ValueError:
        sys.exit("realtime_timing: run %d: realtime_period_baseline printed no figures (%r)" % (i + 1, baseline_out))
    print("run %d: deadline misses: the coordinator %d, the empty loop beside it %d (its longest period %.1f ms)" %
          (i + 1, runs[-1]["timing"]["deadline_misses"], runs[-1]["baseline"]["deadline_misses"],
           runs[-1]["baseline"]["period_max_ms"]), file=sys.stderr)
    passed = passed and result.returncode == 0
    print("run %d of %d: %s, load average %.1f" % (i + 1, args.runs, "passed" if result.returncode == 0 else
                                                   "FAILED (see %s)" % out, os.getloadavg()[0]), file=sys.stderr)
load_after = os.getloadavg()


def spread(values, form):
    low, high = min(values), max(values)
    return form % low if form % low == form % high else (form % low) + " to " + (form % high)


def timing(key, form="%.3f"):
    return spread([r["timing"].get(key, float("nan")) for r in runs], form)


def mm(group, key):
    return spread([r[group][key] for r in runs], "%.2f")


n = len(runs)
p99_ok = sum(abs(r["timing"]["period_p99_ms"] - 4.0) <= 0.5 for r in runs)
miss_free = sum(r["timing"]["deadline_misses"] == 0 for r in runs)
lockstep = runs[0]["lockstep_mm"]
tracking_ok = sum(abs(r["true_tracking_mm"]["away_max"] - lockstep["max"]) <= 0.2 * lockstep["max"] and
                  abs(r["true_tracking_mm"]["away_rms"] - lockstep["rms"]) <= 0.2 * lockstep["rms"] for r in runs)
print("%s, %d cores, load average %.1f / %.1f / %.1f before and %.1f / %.1f / %.1f after; %s; scenario %s "
      "(%s exchanges); scheduling: %s" %
      (datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"), os.cpu_count(), *load_before,
       *load_after, "every run passed" if passed else "NOT every run passed", args.scenario,
       spread([r["timing"]["exchanges"] for r in runs], "%d"), "; ".join(sorted({s for r in runs
                                                                                  for s in r["scheduling"]}))))
print("command: scripts/realtime_timing.py --runs %d --scenario %s" % (n, args.scenario))
print()
completed = sum(r["completed"] and not r["faults"] for r in runs)
rows = [
    ("runs that completed the trajectory without faults", "%d of %d" % (completed, n),
     "all; the others: %s" % "; ".join(", ".join(r["faults"]) or "not completed" for r in runs
                                       if not (r["completed"] and not r["faults"])) if completed < n else "all"),
    ("exchange period p50", timing("period_p50_ms") + " ms", ""),
    ("exchange period p99", timing("period_p99_ms") + " ms",
     "within 0.5 ms of 4 ms: %d of %d runs" % (p99_ok, n)),
    ("exchange period max", timing("period_max_ms", "%.1f") + " ms", ""),
    ("deadline misses", timing("deadline_misses", "%d"), "0: %d of %d runs" % (miss_free, n)),
    ("the empty 4 ms loop beside it (realtime_period_baseline): deadline misses",
     spread([r["baseline"]["deadline_misses"] for r in runs], "%d"),
     "the machine's own: 0 in %d of %d runs" % (sum(r["baseline"]["deadline_misses"] == 0 for r in runs), n)),
    ("the same loop's period max", spread([r["baseline"]["period_max_ms"] for r in runs], "%.1f") + " ms", ""),
    ("late frames", timing("late_frames", "%d"), ""),
    ("longest work of one exchange", timing("work_max_ms", "%.2f") + " ms", ""),
    ("stalls (a gap over 8 ms)", spread([r["stalls"] for r in runs], "%d"), ""),
    ("true tracking error of Pc, away from stalls",
     "max %s mm, rms %s mm" % (mm("true_tracking_mm", "away_max"), mm("true_tracking_mm", "away_rms")),
     "within 20 %% of lockstep (max %.2f mm, rms %.2f mm): %d of %d runs" %
     (lockstep["max"], lockstep["rms"], tracking_ok, n)),
    ("the same over the whole run",
     "max %s mm, rms %s mm" % (mm("true_tracking_mm", "max"), mm("true_tracking_mm", "rms")), ""),
    ("the coordinator's estimate of Pc against the truth, away from stalls",
     "max %s mm, p99 %s mm, rms %s mm" % (mm("estimate_mm", "away_max"), mm("estimate_mm", "away_p99"),
                                          mm("estimate_mm", "away_rms")),
     "the test checks rms <= 1.0 mm, p99 <= 2.0 mm"),
    ("the static equilibrium of the same lengths against the truth",
     "max %s mm, rms %s mm" % (mm("static_estimate_mm", "away_max"), mm("static_estimate_mm", "away_rms")), ""),
]
print("| figure | measured (%d runs) | target (idle 2-core machine) |" % n)
print("|---|---|---|")
for name, measured, target in rows:
    print("| %s | %s | %s |" % (name, measured, target))
sys.exit(0 if passed else 1)
