#!/usr/bin/python3
"""The self-calibration run (cdpr_sim --scenario cogiro-self-calibration) on other draws of the plant's truth
and the sensors' noise: the built-in scenario with plant_errors' seed and its gauge offsets' seed set to N and
the run's noise seed (cdpr_sim --seed) too, for each N asked; one row per seed and the count within the issue's
targets (docs/calibration.md, "The run in the simulator"). Without the noise seed every draw would share one
noise realisation, and the fit's noise-driven errors would repeat from draw to draw.

  /usr/bin/python3 scripts/self_calibration_seeds.py [--cdpr-sim PATH] [--tension-margin-n N] [--hold-s S] 1 2 3

--tension-margin-n and --hold-s replace the scenario's self_calibration.tension_margin_n (the design's narrowing
of the tension bounds) and hold_s.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIO = os.path.join(ROOT, "host_sim", "sim", "scenarios", "cogiro-self-calibration.json")
# The targets: every exit point within 1.0 mm, encoder zero within 0.2 mm, EA0 within 1 %, held-out
# static error after calibration <= 0.5 mm.
TARGETS = {"exit_point_error_max_mm": 1.0, "encoder_zero_error_max_mm": 0.2, "axial_stiffness_error_max": 0.01,
           "verification_dX_max_mm_after": 0.5}
COLUMNS = list(TARGETS) + ["verification_dX_max_mm_before", "straight_cable_verification_dX_max_mm",
                           "encoder_zero_sigma_max_mm", "chi_square_per_dof"]


def run(cdpr_sim, seed, margin_n, hold_s, work):
    with open(SCENARIO) as f:
        s = json.load(f)
    s["name"] = "cogiro-self-calibration-seed-%d" % seed
    s["plant_errors"]["seed"] = seed
    s["self_calibration"]["plant_gauge_offsets"]["seed"] = seed
    if margin_n is not None:
        s["self_calibration"]["tension_margin_n"] = margin_n
    if hold_s is not None:
        s["self_calibration"]["hold_s"] = hold_s
    path = os.path.join(work, "seed-%d.json" % seed)
    with open(path, "w") as f:
        json.dump(s, f)
    out = subprocess.run([cdpr_sim, "--scenario", path, "--seed", str(seed), "--json", "--quiet", "--out",
                          os.path.join(work, str(seed))],
                         capture_output=True, text=True, check=False)
    try:
        return out.returncode, json.loads(out.stdout)
    except json.JSONDecodeError:
        return out.returncode, {"error": out.stderr.strip()[-300:]}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cdpr-sim", default=os.path.join(ROOT, "build", "host", "host_sim", "sim", "cdpr_sim"))
    p.add_argument("--tension-margin-n", type=float)
    p.add_argument("--hold-s", type=float)
    p.add_argument("seeds", nargs="+", type=int)
    a = p.parse_args()
    print("| seed | exit | " + " | ".join(COLUMNS) + " | all targets |")
    print("|" + "---|" * (len(COLUMNS) + 3))
    within = 0
    with tempfile.TemporaryDirectory() as work:
        for seed in a.seeds:
            rc, j = run(a.cdpr_sim, seed, a.tension_margin_n, a.hold_s, work)
            c = j.get("calibration", {})
            ok = rc == 0 and c.get("status") == "ok" and all(
                c.get(k) is not None and c[k] <= v for k, v in TARGETS.items())
            within += ok
            cells = ["%.4g" % c[k] if isinstance(c.get(k), (int, float)) else "-" for k in COLUMNS]
            why = "" if rc == 0 else " (%s)" % (c.get("message") or j.get("error") or
                                                  ", ".join(f["winch_code"] for f in j.get("faults", [])))
            print("| %d | %d%s | %s | %s |" % (seed, rc, why, " | ".join(cells), "yes" if ok else "no"))
    print("%d of %d seeds within every target" % (within, len(a.seeds)))
    return 0 if within == len(a.seeds) else 1


if __name__ == "__main__":
    sys.exit(main())
