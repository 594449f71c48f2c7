#!/usr/bin/python3
"""Plots of the paper reproductions (scripts/reproduce_papers.sh) and a markdown table of Table I beside the
paper's measured values. Usage: plot_papers.py <results-dir>"""
import csv
import json
import sys
from collections import defaultdict

import matplotlib

from paper_values import PAPER, PAPER_NU_ETA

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


def table1_markdown(csv_name, md_name, mass_text):
    """Table I at one mass beside the paper's values; nu_bound is the vertical-balance bound (tension/nu_bound.h)."""
    rows = by_model(read(csv_name))
    lines = ["| pose | target (m) | dX_L | dX_R1 | dX_E | dX_R2 | dX_R3 | nu_max | nu_bound | eta_max |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for i in range(len(rows["r2"])):
        r = {m: rows[m][i] for m in MODELS}
        target = (f"({float(r['r2']['target_x']):.1f}, {float(r['r2']['target_y']):.1f}, "
                  f"{float(r['r2']['target_z']):.1f})")
        ours = [float(r[m]["dX_m"]) * 100 for m in ("massless", "r1", "elastic", "r2", "r3")]
        paper = PAPER[i]
        cells = [f"{ours[k]:.2f} ({paper[k]:.2f})" for k in range(4)] + [f"{ours[4]:.4f}"]
        nu, eta = float(r["r2"]["nu_max"]), float(r["r2"]["eta_max"])
        bound = float(r["r2"]["nu_max_lower_bound"])
        lines.append(f"| P{i + 1} | {target} | " + " | ".join(cells) +
                     f" | {nu:.4f} ({PAPER_NU_ETA[i][0]:.3f}) | {bound:.4f} | {eta:.4f} ({PAPER_NU_ETA[i][1]:.3f}) |")
    with open(f"{out}/{md_name}", "w") as f:
        f.write(f"papers/000 Table I at {mass_text}. dX in cm, ours (the paper's measured value); nu_max, eta_max of\n"
                "the R2 model, ours (paper's); nu_bound: no tension distribution of this pose and mass has a smaller\n"
                "nu_max (vertical balance, host_sim/tension/public/tension/nu_bound.h).\n\n")
        f.write("\n".join(lines) + "\n")
    return rows


table1_markdown("table1_475kg.csv", "table1_475kg.md", "475 kg (the mass that fits, scripts/table1_mass_fit.py)")
rows = table1_markdown("table1.csv", "table1.md", "210 kg (the paper's stated mass)")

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
print(f"plot_papers: wrote PNGs, table1.md and table1_475kg.md in {out}")
