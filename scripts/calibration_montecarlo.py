#!/usr/bin/python3
"""Monte Carlo of the self-calibration over drawn plant errors (docs/calibration.md): runs
build/host/host_sim/calibration/self_calibration --json once per seed with the given options and prints,
per summary field, the median, the 95th percentile and the share of draws within the issue's targets.

  /usr/bin/python3 scripts/calibration_montecarlo.py --draws 50 [--jobs 2] [-- self_calibration options...]

--jobs runs that many draws at once (each is one single-threaded process). The same draws on a Dask cluster:
python3 -m cdpr.sweep calibration (docs/sweeps.md), which calls draw() and summary_lines() below. Exits 1 when
a draw's fit did not solve.
"""
import argparse
import concurrent.futures
import json
import pathlib
import subprocess
import sys

TOOL = pathlib.Path(__file__).resolve().parent.parent / "build/host/host_sim/calibration/self_calibration"
TARGETS = {  # the issue's: exit points 1.0 mm, encoder zeros 0.2 mm, EA0 1 %, held-out dX 0.5 mm
    "exit_point_error_max_mm": 1.0,
    "encoder_zero_error_max_mm": 0.2,
    "axial_stiffness_error_max": 0.01,
    "verification_dX_max_mm_after": 0.5,
}
REPORTED = list(TARGETS) + ["verification_dX_max_mm_before", "straight_cable_verification_dX_max_mm",
                            "exit_point_sigma_max_mm", "encoder_zero_sigma_max_mm", "axial_stiffness_sigma_max"]


class DrawError(RuntimeError):
    """A draw the tool could not run (a bad option, a failed verification): the seed and the tool's words."""


def draw(tool, seed, extra):
    """The tool's "calibration" object for one seed, with holds_skipped counted; DrawError when it fails."""
    run = subprocess.run([str(tool), "--seed", str(seed), "--json", *extra], capture_output=True, text=True,
                         check=False)
    if run.returncode not in (0, 1) or not run.stdout.strip():
        raise DrawError(f"seed {seed}: exit {run.returncode}: {run.stderr.strip()}")
    summary = json.loads(run.stdout)
    row = dict(summary["calibration"])
    row["holds_skipped"] = len(summary.get("holds_skipped", []))
    return row


def summary_lines(rows):
    """The table: per reported field the median, p95 and max over the draws, and the share within target."""
    n = len(rows)
    ok = sum(1 for r in rows if r["status"] == "ok")
    skipped = [r["holds_skipped"] for r in rows if r["holds_skipped"]]
    lines = [f"{n} draws, {ok} solved; {len(skipped)} draws left out holds the plant could not make "
             f"({sum(skipped)} holds)",
             f"{'field':45s} {'median':>10s} {'p95':>10s} {'max':>10s} {'within target':>14s}"]
    for field in REPORTED:
        values = sorted(r[field] for r in rows if r.get(field) is not None)
        if len(values) < n:  # null: that fit did not converge (the straight-cable one)
            lines.append(f"{field}: {n - len(values)} of {n} draws without a value (fit not converged)")
        if not values:
            continue
        n_field = len(values)
        median = values[n_field // 2]
        p95 = values[min(n_field - 1, int(0.95 * n_field))]
        share = ""
        if field in TARGETS:
            share = f"{100.0 * sum(v <= TARGETS[field] for v in values) / n:.0f} %"
        lines.append(f"{field:45s} {median:10.4g} {p95:10.4g} {values[-1]:10.4g} {share:>14s}")
    lines.append(f"all four targets in one draw: {100.0 * sum(bool(r['targets_met']) for r in rows) / n:.0f} %")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--draws", type=int, default=50)
    parser.add_argument("--first-seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("rest", nargs=argparse.REMAINDER, help="options passed to self_calibration after --")
    args = parser.parse_args()
    if args.draws < 1:
        sys.exit(f"calibration_montecarlo: --draws {args.draws} must be >= 1")
    if args.jobs < 1:
        sys.exit(f"calibration_montecarlo: --jobs {args.jobs} must be >= 1")
    if not TOOL.exists():
        sys.exit(f"calibration_montecarlo: {TOOL} not built (cmake --build build/host --target self_calibration)")
    extra = [a for a in args.rest if a != "--"]
    seeds = range(args.first_seed, args.first_seed + args.draws)
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            rows = list(pool.map(lambda seed: draw(TOOL, seed, extra), seeds))
    except DrawError as e:
        sys.exit(f"calibration_montecarlo: {e}")
    print("\n".join(summary_lines(rows)))
    return 0 if all(r["status"] == "ok" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
