#!/usr/bin/python3
"""Which carried mass makes papers/000 Table I consistent? (docs/paper_reproductions.md)

For each mass on a 5 kg grid (100-800 kg), model_compare --table1 gives our nu_max, eta_max (R2 model) and the
massless dX per pose, and nu_bound, the smallest nu_max any tension distribution of that pose and mass can
have (vertical balance). A mass is consistent when the bound is at most the paper's nu_max (within its
rounding) at all 12 poses; the fit is the consistent mass with the smallest rms of the log ratios ours/paper
of nu_max, eta_max and massless dX together. Then, at that mass, the elastic and R2 dX with a plant EA0
different from the models' (--plant-ea-scale): their range and their correlation with the paper's pose pattern.
Usage: table1_mass_fit.py <model_compare binary>   (prints JSON)"""
import json
import math
import subprocess
import sys

from paper_values import PAPER, PAPER_NU_ETA, ROUNDING

binary = sys.argv[1]


def run(mass, model, ea_scale=1.0):
    out = subprocess.run([binary, "--mass", str(mass), "--table1", "--json", "--model", model,
                          "--plant-ea-scale", str(ea_scale)], capture_output=True, text=True)
    return json.loads(out.stdout)["poses"] if out.returncode == 0 else None


def rms(v):
    return math.sqrt(sum(x * x for x in v) / len(v))


def correlation(a, b):
    ma, mb = sum(a) / len(a), sum(b) / len(b)
    num = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    return num / math.sqrt(sum((x - ma) ** 2 for x in a) * sum((y - mb) ** 2 for y in b))


sweep = []
for mass in range(100, 801, 5):
    r2, massless = run(mass, "r2"), run(mass, "massless")
    if r2 is None or massless is None or len(r2) != 12 or len(massless) != 12:
        sweep.append({"mass_kg": mass, "all_poses_feasible": False})
        continue
    log_nu = [math.log(p["nu_max"] / PAPER_NU_ETA[i][0]) for i, p in enumerate(r2)]
    log_eta = [math.log(p["eta_max"] / PAPER_NU_ETA[i][1]) for i, p in enumerate(r2)]
    log_dx = [math.log(100 * p["dX_m"] / PAPER[i][0]) for i, p in enumerate(massless)]
    sweep.append({
        "mass_kg": mass, "all_poses_feasible": True,
        "poses_bound_above_paper_nu": [i + 1 for i, p in enumerate(r2)
                                       if p["nu_max_lower_bound"] > PAPER_NU_ETA[i][0] + ROUNDING],
        "nu_ratio_geomean": math.exp(sum(log_nu) / 12), "eta_ratio_geomean": math.exp(sum(log_eta) / 12),
        "nu_ratio_range": [math.exp(min(log_nu)), math.exp(max(log_nu))],
        "eta_ratio_range": [math.exp(min(log_eta)), math.exp(max(log_eta))],
        "dX_massless_ratio_range": [math.exp(min(log_dx)), math.exp(max(log_dx))],
        "nu_bound_minus_paper_nu": [p["nu_max_lower_bound"] - PAPER_NU_ETA[i][0] for i, p in enumerate(r2)],
        "dX_massless_ratio_geomean": math.exp(sum(log_dx) / 12),
        "rms_log_ratio": math.sqrt((rms(log_nu) ** 2 + rms(log_eta) ** 2 + rms(log_dx) ** 2) / 3),
        "max_dX_elastic_cm": max(100 * p["dX_m"] for p in run(mass, "elastic")),
        "max_dX_r2_cm": max(100 * p["dX_m"] for p in r2)})
consistent = [s for s in sweep if s["all_poses_feasible"] and not s["poses_bound_above_paper_nu"]]
fit = min(consistent, key=lambda s: s["rms_log_ratio"])
complete = [s for s in sweep if s["all_poses_feasible"]]
plant_e = []
paper_e, paper_r2 = [p[2] for p in PAPER], [p[3] for p in PAPER]
for scale in (1.0, 0.75, 1.5):
    e = [100 * p["dX_m"] for p in run(fit["mass_kg"], "elastic", scale)]
    r = [100 * p["dX_m"] for p in run(fit["mass_kg"], "r2", scale)]
    plant_e.append({"plant_ea_scale": scale, "dX_elastic_cm": [min(e), max(e)],
                    "dX_r2_cm": [min(r), max(r)], "correlation_elastic_with_paper": correlation(e, paper_e),
                    "correlation_r2_with_paper": correlation(r, paper_r2)})
print(json.dumps({
    "at_210_kg": next(s for s in sweep if s["mass_kg"] == 210),
    "masses_with_an_infeasible_pose_kg": [s["mass_kg"] for s in sweep if not s["all_poses_feasible"]],
    "lightest_consistent_kg": consistent[0]["mass_kg"],
    "best_rms_any_kg": min(complete, key=lambda s: s["rms_log_ratio"])["mass_kg"],
    "fit": fit,
    "max_dX_elastic_cm_any_mass": max(s["max_dX_elastic_cm"] for s in complete),
    "max_dX_r2_cm_any_mass": max(s["max_dX_r2_cm"] for s in complete),
    "plant_ea_at_fit": plant_e, "sweep": sweep}, indent=1))
