#!/usr/bin/python3
"""Plots of the paper reproductions (scripts/reproduce_papers.sh) and a markdown table of Table I beside the
paper's measured values. Usage: plot_papers.py <results-dir>"""
import csv
import json
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = sys.argv[1]
MODELS = ["massless", "elastic", "r1", "r2", "r3"]
LABELS = {"massless": "massless", "elastic": "elastic (32)", "r1": "Simplified R1", "r2": "Simplified R2",
          "r3": "Simplified R3"}


def read(name):
    with open(f"{out}/{name}") as f:
        return list(csv.DictReader(f))


def by_model(rows):
    groups = defaultdict(list)
    for r in rows:
        groups[r["model"]].append(r)
    return groups


def plot_models(csv_name, x_key, x_label, x_scale, title, png_name):
    """dX and dL of every model, and nu_max / eta_max of R2, against one variable (time or payload)."""
    rows = by_model(read(csv_name))
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for m in MODELS:
        x = [float(r[x_key]) * x_scale for r in rows[m]]
        ax[0].semilogy(x, [max(float(r["dX_m"]) * 100, 1e-6) for r in rows[m]], label=LABELS[m])
        ax[1].semilogy(x, [max(float(r["dL_m"]) * 100, 1e-6) for r in rows[m]], label=LABELS[m])
    x = [float(r[x_key]) * x_scale for r in rows["r2"]]
    ax[2].plot(x, [float(r["nu_max"]) for r in rows["r2"]], label="nu_max (35)")
    ax[2].plot(x, [float(r["eta_max"]) for r in rows["r2"]], label="eta_max (36)")
    ax[0].set_ylabel("dX (34), cm")
    ax[1].set_ylabel("dL (33), cm")
    ax[2].set_ylabel("validity")
    ax[2].set_xlabel(x_label)
    ax[0].legend(fontsize=8)
    ax[2].legend(fontsize=8)
    ax[0].set_title(title)
    fig.tight_layout()
    fig.savefig(f"{out}/{png_name}", dpi=110)


plot_models("fig3_trajectory.csv", "time_s", "time, s", 1.0,
            "papers/000 Fig. 3: CoGiRo, 500 kg, smoothed trapezoidal trajectory", "fig3_trajectory.png")
plot_models("fig4_payload.csv", "mass_kg", "payload, kg", 1.0,
            "papers/000 Fig. 4: CoGiRo, Pc = (0, 0, 0), payload 100-800 kg", "fig4_payload.png")

# papers/000 Table I beside the paper's measured dX (cm), models L, R1, E, R2.
PAPER = [(11.89, 11.83, 2.08, 0.32), (13.91, 13.90, 2.61, 0.93), (5.86, 5.76, 1.66, 1.72), (5.65, 5.28, 2.71, 2.33),
         (9.05, 8.38, 3.03, 2.49), (9.37, 8.98, 4.25, 3.96), (6.85, 7.35, 3.12, 2.85), (5.63, 5.48, 2.73, 2.65),
         (8.61, 7.82, 1.01, 1.08), (10.40, 10.07, 2.70, 2.05), (9.55, 9.43, 2.21, 1.91), (8.25, 7.95, 1.98, 2.01)]
PAPER_NU_ETA = [(0.004, 0.006), (0.006, 0.008), (0.013, 0.005), (0.020, 0.005), (0.011, 0.005), (0.015, 0.007),
                (0.013, 0.006), (0.013, 0.006), (0.018, 0.008), (0.007, 0.007), (0.007, 0.005), (0.008, 0.005)]
rows = by_model(read("table1.csv"))
lines = ["| pose | target (m) | dX_L | dX_R1 | dX_E | dX_R2 | dX_R3 | nu_max | eta_max |",
         "|---|---|---|---|---|---|---|---|---|"]
for i in range(len(rows["r2"])):
    r = {m: rows[m][i] for m in MODELS}
    target = f"({float(r['r2']['target_x']):.1f}, {float(r['r2']['target_y']):.1f}, {float(r['r2']['target_z']):.1f})"
    ours = [float(r[m]["dX_m"]) * 100 for m in ("massless", "r1", "elastic", "r2", "r3")]
    paper = PAPER[i]
    cells = [f"{ours[k]:.2f} ({paper[k]:.2f})" for k in range(4)] + [f"{ours[4]:.4f}"]
    nu, eta = float(r["r2"]["nu_max"]), float(r["r2"]["eta_max"])
    lines.append(f"| P{i + 1} | {target} | " + " | ".join(cells) +
                 f" | {nu:.3f} ({PAPER_NU_ETA[i][0]:.3f}) | {eta:.4f} ({PAPER_NU_ETA[i][1]:.3f}) |")
with open(f"{out}/table1.md", "w") as f:
    f.write("dX in cm, ours (the paper's measured value); nu_max, eta_max of the R2 model, ours (paper's).\n\n")
    f.write("\n".join(lines) + "\n")

fig, ax = plt.subplots(figsize=(9, 4.5))
width = 0.15
for k, (m, pk) in enumerate([("massless", 0), ("r1", 1), ("elastic", 2), ("r2", 3)]):
    xs = [i + (k - 1.5) * width for i in range(12)]
    ax.bar(xs, [float(r["dX_m"]) * 100 for r in rows[m]], width, label=f"{LABELS[m]} (simulated)")
    ax.plot(xs, [PAPER[i][pk] for i in range(12)], "k_", markersize=9)
ax.plot([], [], "k_", label="paper, measured")
ax.set_xticks(range(12))
ax.set_xticklabels([f"P{i + 1}" for i in range(12)])
ax.set_ylabel("dX (34), cm")
ax.set_title("papers/000 Table I: CoGiRo, 210 kg, simulated plant vs the paper's measurements")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(f"{out}/table1.png", dpi=110)

# papers/001 Section 4: camera robot along its line.
rows = read("camera_robot_line.csv")
s = [float(r["s"]) * 10.0 for r in rows]  # 10 s from start to end
fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
for c in range(1, 5):
    ax[0].plot(s, [float(r[f"Ts{c}"]) for r in rows], "--", label=f"cable {c} straight")
    ax[0].plot(s, [float(r[f"Tc{c}"]) for r in rows], label=f"cable {c} catenary")
    ax[1].plot(s, [float(r[f"epsilon{c}"]) for r in rows], label=f"cable {c}")
    ax[2].plot(s, [float(r[f"omega{c}"]) for r in rows], label=f"cable {c}")
ax[0].set_ylabel("tension at B, N")
ax[1].set_ylabel("epsilon (10), %")
ax[2].set_ylabel("omega (11), %")
ax[2].set_xlabel("time along the line, s")
ax[0].legend(fontsize=7, ncol=2)
ax[0].set_title("papers/001 Fig. 3-4: camera robot, 50 kg, (25,25,5) -> (65,53,18)")
fig.tight_layout()
fig.savefig(f"{out}/camera_robot_line.png", dpi=110)
print(f"plot_papers: wrote PNGs and table1.md in {out}")
