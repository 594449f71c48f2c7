"""The studies of cdpr.sweep and its command line (python3 -m cdpr.sweep montecarlo|calibration|grid|workspace|benchmark,
docs/sweeps.md): each maps its items over the cluster with cdpr.sweep's engine, then writes CSV and PNG."""
import argparse
import itertools
import json
import math
import os
import shlex
import sys
import time

import numpy as np
import pandas as pd

from . import _sweep_tasks, sim
from .sweep import _local_cluster, comparable, map_ordered, run

# ---------------------------------------------------------------------------------------------------------
# Studies


def _scripts_dir(given=None):
    if given:
        return os.path.abspath(given)
    try:
        from . import _checkout  # noqa: PLC0415 - written into the build tree's package only
    except ImportError:
        raise SystemExit("cdpr.sweep montecarlo: this package is not a build tree's: pass --scripts "
                         "CHECKOUT/scripts (it reuses scripts/robustness_montecarlo.py)") from None
    return _checkout.SCRIPTS_DIR


def montecarlo(seeds, robot_key, client=None, n_workers=None, scripts_dir=None):
    """The robustness Monte Carlo of scripts/robustness_montecarlo.py (its rows, both feedback modes per
    draw) with each run in-process on the cluster: (rows, the module, its Robot)."""
    scripts = _scripts_dir(scripts_dir)
    mc = _sweep_tasks._montecarlo_module(scripts)
    if robot_key not in mc.ROBOTS:
        raise SystemExit(f"cdpr.sweep montecarlo: --robot '{robot_key}': expected one of {', '.join(mc.ROBOTS)}")
    robot = mc.ROBOTS[robot_key]

    def error_row(item, text):
        seed = item[0]
        return mc.make_row(seed, robot, {m: mc.RunResult(command=[], error=text) for m in mc.MODES},
                           mc.DEFAULT_SIM_RELATIVE)

    rows = map_ordered(_sweep_tasks.montecarlo_row, [(s, robot_key, scripts) for s in seeds], client, n_workers,
                       label="montecarlo", error_row=error_row)
    return rows, mc, robot


def calibration(seeds, tool, extra, client=None, n_workers=None, scripts_dir=None):
    """The self-calibration Monte Carlo of scripts/calibration_montecarlo.py, one tool process per draw on the
    cluster: (rows in the seeds' order, the module)."""
    scripts = _scripts_dir(scripts_dir)
    mc = _sweep_tasks._calibration_module(scripts)
    tool = str(tool or mc.TOOL)
    if not os.path.exists(tool):
        raise SystemExit(f"cdpr.sweep calibration: --tool {tool}: not found (cmake --build build/host --target "
                         "self_calibration)")

    def error_row(item, text):
        return {"seed": item[0], "status": "error", "error": text}

    rows = map_ordered(_sweep_tasks.calibration_row, [(s, tool, list(extra), scripts) for s in seeds], client,
                       n_workers, label="calibration", error_row=error_row)
    return rows, mc


def workspace_points(robot_name, grid, margin):
    from . import robot as _robot, workspace  # noqa: PLC0415
    low, high = workspace.grid_box(_robot.load(robot_name), margin)
    axes = [np.linspace(lo, hi, n) for lo, hi, n in zip(low, high, grid)]
    return axes, [tuple(float(v) for v in p) for p in itertools.product(*axes)]


def workspace_map(robot_name, grid, orientations_deg, mass, margin=0.1, client=None, n_workers=None):
    """The map's frame: every grid point at every orientation (cdpr.workspace.evaluate_pose), one task per
    (orientation, z) slice; and the grid's axes."""
    axes, points = workspace_points(robot_name, grid, margin)
    items = []
    for rot in orientations_deg:
        for z in axes[2]:
            items.append((robot_name, [p for p in points if p[2] == float(z)], tuple(rot), mass))
    chunks = map_ordered(_sweep_tasks.workspace_rows, items, client, n_workers, label="workspace",
                         error_row=lambda item, text: [{"status": "error", "error": text} for _ in item[1]])
    frame = pd.DataFrame([row for chunk in chunks for row in chunk])
    frame.insert(0, "robot", robot_name)
    return frame, axes


def volume_table(frame, axes):
    """Per orientation: the wrench-feasible volume with catenary and straight cables (grid cells x cell
    volume), the poses where only one of the two holds, and each model's dX over the catenary workspace."""
    from . import workspace  # noqa: PLC0415
    cell = float(np.prod([(a[-1] - a[0]) / (len(a) - 1) if len(a) > 1 else 1.0 for a in axes]))
    rows = []
    for rot, g in frame.groupby(["roll_deg", "pitch_deg", "yaw_deg"], sort=False):
        cat, straight = g["feasible_catenary"].fillna(False).astype(bool), g["feasible_straight"].fillna(False).astype(bool)
        row = {"roll_deg": rot[0], "pitch_deg": rot[1], "yaw_deg": rot[2], "points": len(g),
               "volume_catenary_m3": cat.sum() * cell, "volume_straight_m3": straight.sum() * cell,
               "only_straight_points": int((straight & ~cat).sum()), "only_catenary_points": int((cat & ~straight).sum())}
        for m in workspace.MODELS:
            d = g.loc[cat, f"dX_{m}_mm"].dropna()
            row[f"dX_{m}_median_mm"] = float(d.median()) if len(d) else math.nan
            row[f"dX_{m}_max_mm"] = float(d.max()) if len(d) else math.nan
        rows.append(row)
    return pd.DataFrame(rows)


def plot_workspace(frame, axes, out, title):
    """One PNG per orientation: the horizontal slice at the middle z, feasibility and each model's dX."""
    from . import workspace  # noqa: PLC0415
    plt = _pyplot()
    from matplotlib.colors import ListedColormap, LogNorm  # noqa: PLC0415
    paths = []
    z_mid = float(axes[2][len(axes[2]) // 2])
    for k, (rot, g) in enumerate(frame.groupby(["roll_deg", "pitch_deg", "yaw_deg"], sort=False)):
        s = g[np.isclose(g["z_m"], z_mid)]
        xs, ys = np.unique(s["x_m"]), np.unique(s["y_m"])
        fig, ax = plt.subplots(1, 1 + len(workspace.MODELS), figsize=(4.0 * (1 + len(workspace.MODELS)), 3.8))

        def grid_of(values):
            out_grid = np.full((len(ys), len(xs)), np.nan)
            for (x, y, v) in zip(s["x_m"], s["y_m"], values):
                out_grid[np.searchsorted(ys, y), np.searchsorted(xs, x)] = v
            return out_grid
        cat = s["feasible_catenary"].fillna(False).astype(bool).to_numpy()
        straight = s["feasible_straight"].fillna(False).astype(bool).to_numpy()
        category = grid_of(np.where(cat & straight, 3, np.where(cat, 2, np.where(straight, 1, 0))))
        cmap = ListedColormap(["#dddddd", "tab:red", "tab:green", "tab:blue"])
        extent = (xs[0], xs[-1], ys[0], ys[-1])
        ax[0].imshow(category, origin="lower", extent=extent, cmap=cmap, vmin=-0.5, vmax=3.5, aspect="auto")
        ax[0].set_title("feasible: blue both, red straight only,\ngreen catenary only, grey neither", fontsize=8)
        values = s[[f"dX_{m}_mm" for m in workspace.MODELS]].to_numpy(dtype=float)
        finite = values[np.isfinite(values) & (values > 0)]
        norm = LogNorm(vmin=max(finite.min(), 1e-4), vmax=finite.max()) if finite.size else None
        for a, m in zip(ax[1:], workspace.MODELS):
            im = a.imshow(grid_of(np.clip(s[f"dX_{m}_mm"].to_numpy(dtype=float), 1e-4, None)), origin="lower",
                          extent=extent, norm=norm, aspect="auto", cmap="viridis")
            a.set_title(f"dX {m} (mm)", fontsize=9)
            fig.colorbar(im, ax=a, shrink=0.8)
        for a in ax:
            a.set_xlabel("x of Pc (m)")
        ax[0].set_ylabel("y of Pc (m)")
        fig.suptitle(f"{title}, roll/pitch/yaw {rot[0]:g}/{rot[1]:g}/{rot[2]:g} deg, z = {z_mid:.2f} m")
        path = os.path.join(out, f"workspace_slice_{k}.png")
        fig.tight_layout()
        fig.savefig(path, dpi=90)
        plt.close(fig)
        paths.append(path)
    return paths


def _pyplot():
    import matplotlib  # noqa: PLC0415 - only the plots need it
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415
    return plt


def grid_samples(params):
    """The cartesian product of KEY=V1,V2 / KEY=START:STOP:COUNT / KEY=JSON-list parameters, as dicts."""
    names, values = [], []
    for text in params:
        key, sep, spec = text.partition("=")
        if not sep or not key:
            raise SystemExit(f"cdpr.sweep grid: --param '{text}': expected KEY=V1,V2,... or KEY=START:STOP:COUNT")
        if spec.count(":") == 2:
            try:
                start, stop, count = spec.split(":")
                vals = [float(v) for v in np.linspace(float(start), float(stop), int(count))]
            except ValueError:
                raise SystemExit(f"cdpr.sweep grid: --param '{text}': START:STOP:COUNT wants numbers") from None
        elif isinstance(_value(spec), list):  # a JSON list of the values: KEY='[[[0,0,1],[1,0,1]], ...]'
            vals = _value(spec)
        else:
            vals = [_value(v) for v in spec.split(",")]
        names.append(key)
        values.append(vals)
    return [dict(zip(names, combo)) for combo in itertools.product(*values)]


def _value(text):
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


# ---------------------------------------------------------------------------------------------------------
# Command line


def _client_of(a):
    return "serial" if a.serial else (a.scheduler or None)


def _main_montecarlo(a):
    seeds = list(range(a.first_seed, a.first_seed + a.samples))
    out = a.out or os.path.join("out", "sweeps", f"montecarlo-{a.robot}")
    os.makedirs(out, exist_ok=True)
    start = time.monotonic()
    rows, mc, robot = montecarlo(seeds, a.robot, _client_of(a), a.workers, a.scripts)
    wall_s = time.monotonic() - start
    ev = mc.evaluate(rows, robot)
    mc.write_csv(rows, os.path.join(out, "samples.csv"))
    plots = mc.plot(rows, robot, out)
    command = "python3 -m cdpr.sweep " + shlex.join(a.argv)
    mc.write_summary(os.path.join(out, "summary.md"), rows, ev, command, wall_s, plots)
    print(mc.target_table(ev))
    print()
    print(mc.failed_list(ev))
    print(f"\n{'PASS' if ev.passed else 'FAIL'}: {len(rows)} samples in {wall_s:.0f} s on "
          f"{_describe(a)}; {out}/samples.csv, {out}/summary.md, {len(plots)} plots")
    return 0 if ev.passed else 1


def _main_calibration(a):
    seeds = list(range(a.first_seed, a.first_seed + a.draws))
    out = a.out or os.path.join("out", "sweeps", "calibration")
    os.makedirs(out, exist_ok=True)
    extra = [x for x in a.rest if x != "--"]
    start = time.monotonic()
    rows, mc = calibration(seeds, a.tool, extra, _client_of(a), a.workers, a.scripts)
    wall_s = time.monotonic() - start
    pd.DataFrame(rows).to_csv(os.path.join(out, "draws.csv"), index=False)
    errors = [f"seed {r['seed']}: {r['error']}" for r in rows if r.get("error")]
    ran = [r for r in rows if not r.get("error")]
    lines = mc.summary_lines(ran) if ran else []
    command = "python3 -m cdpr.sweep " + shlex.join(a.argv)
    with open(os.path.join(out, "summary.md"), "w", encoding="utf-8") as f:
        f.write(f"Produced by `{command}` ({len(rows)} draws in {wall_s:.0f} s on {_describe(a)}).\n\n```\n")
        f.write("\n".join(lines + errors) + "\n```\n")
    print("\n".join(lines + errors))
    unsolved = sum(1 for r in ran if r["status"] != "ok")
    print(f"\n{len(rows)} draws in {wall_s:.0f} s on {_describe(a)}, {len(errors)} with an error, {unsolved} not "
          f"solved; {out}/draws.csv, {out}/summary.md")
    return 0 if not errors and unsolved == 0 else 1


def _main_grid(a):
    samples = grid_samples(a.param)
    out = a.out or os.path.join("out", "sweeps", "grid")
    os.makedirs(out, exist_ok=True)
    start = time.monotonic()
    frame = run(samples, a.scenario, _client_of(a), a.workers)
    wall_s = time.monotonic() - start
    frame.to_csv(os.path.join(out, "samples.csv"), index=False)
    names = [c.partition("=")[0] for c in a.param]
    numeric = [n for n in names if all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                       for v in (s[n] for s in samples))]
    first = numeric[0] if numeric else None  # the x axis: the first numeric parameter, else the sample index
    if first is None:
        frame["sample"] = range(len(frame))
        first = "sample"
    plt = _pyplot()
    metrics = [m for m in ("tracking_error_max_mm", "dX_end_mm", "nu_max") if m in frame.columns]
    fig, axes = plt.subplots(1, len(metrics), figsize=(4.5 * len(metrics), 3.8), squeeze=False)
    rest = [n for n in names if n != first and n in numeric or (n != first and all(
        isinstance(s[n], str) for s in samples))]  # lines per combination of the others (lists aside)
    groups = frame.groupby(rest, sort=False) if rest else [((), frame)]
    for ax, metric in zip(axes[0], metrics):
        for key, g in groups:
            ax.plot(g[first], g[metric], marker="o", label=", ".join(f"{n}={v}" for n, v in
                                                                     zip(rest, np.atleast_1d(key))) or None)
        ax.set_xlabel(first)
        ax.set_ylabel(metric)
        ax.grid(True, alpha=0.3)
        if rest:
            ax.legend(fontsize=7)
    fig.suptitle(f"{a.scenario}: {len(frame)} samples")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "grid.png"), dpi=100)
    failed = int((frame["error"] != "").sum())
    print(f"{len(frame)} samples in {wall_s:.1f} s on {_describe(a)}, {failed} with an error; "
          f"{out}/samples.csv, {out}/grid.png")
    return 0 if failed == 0 else 1


def _main_workspace(a):
    grid = tuple(int(v) for v in a.grid.split(","))
    orientations = [tuple(float(v) for v in o.split(",")) for o in a.orientations.split(";")]
    if len(grid) != 3 or min(grid) < 1 or any(len(o) != 3 for o in orientations):
        raise SystemExit("cdpr.sweep workspace: --grid NX,NY,NZ and --orientations 'R,P,Y;R,P,Y' (deg)")
    out = a.out or os.path.join("out", "sweeps", f"workspace-{a.robot}")
    os.makedirs(out, exist_ok=True)
    from . import robot as _robot  # noqa: PLC0415
    mass = a.mass if a.mass is not None else _robot.load(a.robot).platform_mass
    start = time.monotonic()
    frame, axes = workspace_map(a.robot, grid, orientations, mass, a.margin, _client_of(a), a.workers)
    wall_s = time.monotonic() - start
    frame.to_csv(os.path.join(out, "points.csv"), index=False)
    table = volume_table(frame, axes)
    table.to_csv(os.path.join(out, "volumes.csv"), index=False)
    plots = plot_workspace(frame, axes, out, f"{a.robot}, {mass:g} kg")
    command = "python3 -m cdpr.sweep " + shlex.join(a.argv)
    with open(os.path.join(out, "volumes.md"), "w", encoding="utf-8") as f:
        f.write(f"Produced by `{command}` ({len(frame)} poses in {wall_s:.0f} s on {_describe(a)}).\n\n")
        f.write(table.to_markdown(index=False, floatfmt=".4g") if _has_tabulate() else table.to_string(index=False))
        f.write("\n")
    errors = int((frame["error"].fillna("") != "").sum())
    print(table.to_string(index=False))
    print(f"\n{len(frame)} poses in {wall_s:.0f} s on {_describe(a)}, {errors} with an error; {out}/points.csv, "
          f"{out}/volumes.csv, {out}/volumes.md, {len(plots)} plots")
    return 0 if errors == 0 else 1


def _has_tabulate():
    try:
        import tabulate  # noqa: F401, PLC0415
        return True
    except ImportError:
        return False


def _main_benchmark(a):
    """The same samples as a plain loop, on 1 worker and on 2 workers; speed-up and dask's overhead."""
    samples = [{"seed": s} for s in range(1, a.samples + 1)]
    times = {}
    start = time.monotonic()
    for s in samples:
        sim.run(a.scenario, **s)
    times["loop"] = time.monotonic() - start
    frames = {}
    for n in (1, 2):
        from distributed import Client  # noqa: PLC0415
        with _local_cluster(n) as cluster, Client(cluster) as c:
            c.wait_for_workers(n)
            c.run(lambda: __import__("cdpr.sim") and None)  # imported before the clock starts, as for the loop
            start = time.monotonic()
            frames[n] = run(samples, a.scenario, c)
            times[n] = time.monotonic() - start
    same = comparable(frames[1]).equals(comparable(frames[2]))
    n = len(samples)
    print(f"{n} samples of {a.scenario} (seeds 1..{n}), {os.cpu_count()} cores:")
    print(f"  plain loop in this process: {times['loop']:.2f} s ({times['loop'] / n:.3f} s per sample)")
    print(f"  1 worker:  {times[1]:.2f} s, dask's overhead {(times[1] - times['loop']) / n * 1e3:.1f} ms per sample")
    print(f"  2 workers: {times[2]:.2f} s, speed-up over 1 worker {times[1] / times[2]:.2f}x "
          f"(target >= 1.7x on 2 idle cores)")
    print(f"  frames of 1 and 2 workers identical (timing columns aside): {same}")
    return 0 if same else 1


def _describe(a):
    if a.serial:
        return "a plain loop"
    if a.scheduler:
        return f"the cluster at {a.scheduler}"
    return f"a LocalCluster of {a.workers or os.cpu_count()} workers"


def parse_args(argv):
    p = argparse.ArgumentParser(prog="python3 -m cdpr.sweep", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="study", required=True)
    parsers = {}
    for name in ("montecarlo", "calibration", "grid", "workspace", "benchmark"):
        q = sub.add_parser(name)
        q.add_argument("--out")
        if name != "benchmark":
            where = q.add_mutually_exclusive_group()
            where.add_argument("--scheduler", help="a running cluster's scheduler address (tcp://HOST:PORT)")
            where.add_argument("--serial", action="store_true", help="a plain loop in this process")
            q.add_argument("--workers", type=int, help="LocalCluster worker processes (default: one per core)")
        parsers[name] = q
    parsers["montecarlo"].add_argument("--robot", required=True, help="cogiro | camera")
    parsers["montecarlo"].add_argument("--samples", type=int, required=True)
    parsers["montecarlo"].add_argument("--first-seed", type=int, default=1)
    parsers["montecarlo"].add_argument("--scripts", help="the checkout's scripts/ (default: this build's)")
    parsers["calibration"].add_argument("--draws", type=int, required=True)
    parsers["calibration"].add_argument("--first-seed", type=int, default=1)
    parsers["calibration"].add_argument("--tool", help="the self_calibration executable (default: this checkout's "
                                        "build/host one)")
    parsers["calibration"].add_argument("--scripts", help="the checkout's scripts/ (default: this build's)")
    parsers["calibration"].add_argument("rest", nargs=argparse.REMAINDER,
                                        help="-- then self_calibration's options (docs/calibration.md)")
    parsers["grid"].add_argument("--scenario", default="cogiro-trajectory")
    parsers["grid"].add_argument("--param", action="append", required=True)
    parsers["workspace"].add_argument("--robot", required=True, help="cogiro | camera_robot | a robot JSON file")
    parsers["workspace"].add_argument("--grid", default="9,9,3", help="NX,NY,NZ points")
    parsers["workspace"].add_argument("--orientations", default="0,0,0;0,0,10;10,0,0",
                                      help="roll,pitch,yaw in deg, ';' between orientations")
    parsers["workspace"].add_argument("--mass", type=float, help="kg at the platform's centre of mass "
                                      "(default: the platform's own)")
    parsers["workspace"].add_argument("--margin", type=float, default=0.1,
                                      help="fraction of the exit points' box left out on each side")
    parsers["benchmark"].add_argument("--samples", type=int, default=8)
    parsers["benchmark"].add_argument("--scenario", default="cogiro-trajectory")
    a = p.parse_args(argv)
    a.argv = list(argv)
    if a.study == "benchmark":
        a.serial, a.scheduler, a.workers = False, None, None
    for key in ("samples", "workers", "draws"):
        if getattr(a, key, None) is not None and getattr(a, key) < 1:
            p.error(f"--{key} {getattr(a, key)}: want >= 1")
    return a


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        return _STUDIES[a.study](a)
    except sim.SimError as e:  # a bad override or scenario: refused before anything ran
        print(f"python3 -m cdpr.sweep {a.study}: {e}", file=sys.stderr)
        return 2


_STUDIES = {"montecarlo": _main_montecarlo, "calibration": _main_calibration, "grid": _main_grid, "workspace": _main_workspace,
            "benchmark": _main_benchmark}
