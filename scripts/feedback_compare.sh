#!/usr/bin/env bash
# The feedback comparison (docs/feedback_design.md): each scenario x feedback mode (planned, blend, measured) on the dynamic
# platform, in-process, printed as one table (docs/feedback_design.md shows its output), with the plots of
# every run in out/feedback/<scenario>/<mode>/.
#   ./scripts/feedback_compare.sh [--no-plots] [--seed N]
# --seed N: the sensors' noise and the plant's random draws of every run from seed N (cdpr_sim --seed; default
# 1, the table in docs/feedback_design.md); the runs go to out/feedback-seedN/ then.
# Columns: max / RMS tracking error of Pc while the trajectory runs; dX at rest (end of the 5 s end hold);
# residual motion = max |Pc - Pc(end)| from 3 s after the last move to the end (oscillation and the
# estimator's settling together); residual oscillation = max |Pc - its 1 s centred mean| over the same
# window (oscillation alone); at the hold: the same residual motion cut at the coordinator's hold (the end
# hold's last 2 s, under feedback alone), then dX there and the motion after it (the run's last 0.2 s: the drums
# brake at their instantaneous lengths); the lowest tension against tension_min; the faults.
# Uses build/host (configures and builds cdpr_sim). Exit 0 when every run could be set up (a run with
# faults is a result, not a failure of this script).
set -euo pipefail
cd "$(dirname "$0")/.."
plots=1
seed=1
while [ $# -gt 0 ]; do
  case "$1" in
    --no-plots) plots=0 ;;
    --seed)
      [[ "${2:-}" =~ ^[0-9]+$ ]] || { echo "feedback_compare: --seed needs a non-negative integer, got '${2:-}'" >&2; exit 2; }
      seed="$2"
      shift ;;
    *) echo "feedback_compare: unknown argument '$1' (usage: feedback_compare.sh [--no-plots] [--seed N])" >&2; exit 2 ;;
  esac
  shift
done
root="out/feedback"
[ "$seed" = 1 ] || root="out/feedback-seed$seed"

cmake --preset host >/dev/null
cmake --build --preset host --target cdpr_sim -- -j2 >/dev/null
sim="build/host/host_sim/sim/cdpr_sim"

scenarios=(feedback-main feedback-payload-450 feedback-payload-550 feedback-ea0-minus-10 feedback-ea0-plus-10
           camera-robot-dynamic)
modes=(planned blend measured)
results=()
for s in "${scenarios[@]}"; do
  for f in "${modes[@]}"; do
    out="$root/$s/$f"
    mkdir -p "$out"
    rc=0
    # Planned feedback uses no sensor, so cdpr_sim refuses it with a stiffness_calibration: the planned row of
    # the EA0 scenarios is their uncalibrated run.
    uncalibrated=()
    [ "$f" = planned ] && uncalibrated=(--no-stiffness-calibration)
    "$sim" --quiet --bus inproc: --scenario "$s" --feedback "$f" "${uncalibrated[@]}" --seed "$seed" --json --out "$out" >"$out/summary.json" 2>"$out/stderr.txt" || rc=$?
    if [ "$rc" -eq 2 ]; then
      echo "feedback_compare: $s / $f could not run: $(cat "$out/stderr.txt")" >&2
      exit 2
    fi
    if [ "$plots" -eq 1 ]; then
      /usr/bin/python3 scripts/plot_simulation.py "$out/log.csv" "$out" >/dev/null 2>&1 || echo "feedback_compare: plotting $out failed" >&2
    fi
    results+=("$s" "$f" "$out")
  done
done

/usr/bin/python3 - "${results[@]}" <<'PY'
import csv, json, math, sys

def oscillation_mm(log_path, from_s, to_s):
    rows = [(float(r["time_s"]), float(r["reached_x_m"]), float(r["reached_y_m"]), float(r["reached_z_m"]))
            for r in csv.DictReader(open(log_path))]
    worst = -1.0
    for i, (t, *p) in enumerate(rows):
        if not (from_s <= t <= to_s - 0.5) or t < from_s + 0.5:
            continue
        window = [q[1:] for q in rows if abs(q[0] - t) <= 0.5]
        mean = [sum(c) / len(window) for c in zip(*window)]
        worst = max(worst, math.dist(p, mean) * 1e3)
    return worst

args = sys.argv[1:]
print("| scenario | feedback | max / RMS tracking (mm) | dX at rest (mm) | residual motion (mm) | residual oscillation (mm) | at the hold: residual motion / dX / motion after (mm) | min tension (N) | faults |")
print("|---|---|---|---|---|---|---|---|---|")
for k in range(0, len(args), 3):
    s, f, out = args[k:k + 3]
    d = json.load(open(f"{out}/summary.json"))
    scenario = json.load(open(f"host_sim/sim/scenarios/{s}.json"))
    move_end = d["simulated_s"] - 0.2 - scenario.get("end_hold_s", 1.0)
    osc = oscillation_mm(f"{out}/log.csv", move_end + 3.0, d["simulated_s"]) if d["completed"] else None
    tmin = min(c["min_n"] for c in d["tensions"])
    faults = ", ".join(f"{x['node']}:{x['code']}" + (f"({x['winch_code']})" if x.get("winch_code") else "")
                       for x in d["faults"]) or "none"
    if not d["completed"]:
        faults += " (not completed)"
    residual = d["residual_motion_mm"]
    fmt = lambda v: "-" if v is None else f"{v:.3f}"  # null: not measured (the summary says why)
    print(f"| {s} | {f} | {d['tracking_error_max_mm']:.2f} / {d['tracking_error_rms_mm']:.2f} | {d['dX_end_mm']:.3f} | "
          f"{fmt(residual)} | {fmt(osc)} | {fmt(d['residual_motion_under_feedback_mm'])} / {fmt(d['dX_at_hold_mm'])} / "
          f"{fmt(d['motion_after_hold_mm'])} | {tmin:.0f} (bound {d['tension_bounds_n'][0]:.0f}) | {faults} |")
PY
