#!/usr/bin/python3
"""PNG plots of a cdpr_sim CSV log (docs/simulation.md): pose error over time, cable tensions, bus load.

usage: /usr/bin/python3 scripts/plot_simulation.py out/sim/<scenario>[/log.csv] [output-folder]
Uses Debian's python3-matplotlib and python3-numpy only.
"""
import csv
import os
import sys

import numpy as np

from plot_common import pyplot, save_figure

plt = pyplot()


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    if not data:
        raise SystemExit(f"plot_simulation: {path} has no data rows")
    columns = {name: np.array([float(r[i]) for r in data]) for i, name in enumerate(header)}
    return columns


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    log = sys.argv[1]
    if os.path.isdir(log):  # the output folder itself
        log = os.path.join(log, "log.csv")
    if not os.path.isfile(log):
        raise SystemExit(f"plot_simulation: no log file '{log}' (expected a cdpr_sim log.csv or its folder)")
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.dirname(log) or "."
    c = load(log)
    t = c["time_s"]
    cables = sorted(int(k.split("_")[1]) for k in c if k.startswith("tension_"))

    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    ax[0].plot(t, c["error_mm"], color="tab:red")
    ax[0].set_ylabel("|Pc reached - target| (mm)")
    ax[0].set_title("Platform pose error (centre of mass)")
    ax[0].grid(True, alpha=0.3)
    for axis, name in zip("xyz", ("tab:blue", "tab:orange", "tab:green")):
        ax[1].plot(t, c[f"target_{axis}_m"], color=name, linestyle="--", linewidth=1, label=f"target {axis}")
        ax[1].plot(t, c[f"reached_{axis}_m"], color=name, linewidth=1, label=f"reached {axis}")
    ax[1].set_xlabel("time (s)")
    ax[1].set_ylabel("position (m)")
    ax[1].legend(ncol=3, fontsize=8)
    ax[1].grid(True, alpha=0.3)
    save_figure(fig, out, "pose_error.png")

    fig, ax = plt.subplots(figsize=(9, 4.5))
    for i in cables:
        ax.plot(t, c[f"tension_{i}_n"], linewidth=1, label=f"cable {i}")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("tension at the exit point (N)")
    ax.set_title("Cable tensions (exact catenary at A)")
    ax.legend(ncol=4, fontsize=8)
    ax.grid(True, alpha=0.3)
    save_figure(fig, out, "tensions.png")

    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(t[1:], c["bus_load_percent"][1:], color="tab:purple", linewidth=1)
    ax.axhline(60, color="gray", linestyle="--", linewidth=1, label="60 % budget")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("bus load (% of 1 Mbit/s)")
    ax.set_title("Measured CAN bus load (worst-case bit lengths, per log period)")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    save_figure(fig, out, "bus_load.png")
    print(f"plots: {out}/pose_error.png, {out}/tensions.png, {out}/bus_load.png")


if __name__ == "__main__":
    main()
