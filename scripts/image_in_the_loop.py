#!/usr/bin/env python3
"""The same scenario with host-compiled winches and with the cross-compiled winch images under QEMU, side
by side (docs/image_in_the_loop.md):

  scripts/image_in_the_loop.py [--cdpr-sim PATH] [--image PATH] [--out DIR] [--no-repeat] [cdpr_sim options]

Runs cdpr_sim three times with the given options (default: the main scenario): host-compiled winches, the
images (--winch-image), and the images again. Prints, from the two logs (log.csv, one row per logged sample):
the largest difference of each cable's L0 command, of the platform tracking error and any sample where a
winch state differs; whether the faults and final states agree; whether the two image runs' logs are
byte-identical; and the speed of both runs with where the wall time went. Exits 0 when every target of the
issue holds (L0 within 5 um at every sample, tracking error within 0.05 mm, same states and faults,
identical image logs), 1 otherwise, 2 when a run failed.
"""
import argparse
import csv
import filecmp
import json
import os
import subprocess
import sys

L0_BOUND_UM = 5.0
TRACKING_BOUND_MM = 0.05


def run(cdpr_sim, args, out, extra):
    cmd = [cdpr_sim, *args, "--json", "--out", out, *extra]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=3600)
    if p.returncode not in (0, 1, 3):  # 1: faults, 3: degraded (calibration refused); both ran and summarised
        sys.exit(f"image_in_the_loop: {' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    summary = json.loads(p.stdout)
    stats = [line for line in p.stderr.splitlines() if line.startswith("image-in-the-loop:")]
    return summary, stats, os.path.join(out, "log.csv")


def read_log(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def compare(host_log, image_log):
    header, host = read_log(host_log)
    header_i, image = read_log(image_log)
    problems = []
    if header != header_i:
        return ["the logs have different columns"], {}
    if len(host) != len(image):
        problems.append(f"{len(host)} host samples, {len(image)} image samples")
    l0_cols = [i for i, h in enumerate(header) if h.startswith("l0_command_")]
    state_cols = [i for i, h in enumerate(header) if h.startswith("state_")]
    err_col = header.index("error_mm")
    worst_l0 = {header[c]: (0.0, None) for c in l0_cols}
    worst_err = (0.0, None)
    state_diffs = []
    for h, m in zip(host, image):
        t = h[0]
        for c in l0_cols:
            d = abs(float(h[c]) - float(m[c])) * 1e6
            if d > worst_l0[header[c]][0]:
                worst_l0[header[c]] = (d, t)
        d = abs(float(h[err_col]) - float(m[err_col]))
        if d > worst_err[0]:
            worst_err = (d, t)
        for c in state_cols:
            if h[c] != m[c]:
                state_diffs.append((t, header[c], h[c], m[c]))
    for name, (d, t) in worst_l0.items():
        if d > L0_BOUND_UM:
            problems.append(f"{name}: differs by {d:.1f} um at t = {t} s (bound {L0_BOUND_UM} um)")
    if worst_err[0] > TRACKING_BOUND_MM:
        problems.append(f"tracking error differs by {worst_err[0]:.4f} mm at t = {worst_err[1]} s")
    if state_diffs:
        t, col, a, b = state_diffs[0]
        problems.append(f"{len(state_diffs)} samples with another winch state, first t = {t} s {col}: host {a}, image {b}")
    figures = {
        "samples": min(len(host), len(image)),
        "l0_max_um": max(d for d, _ in worst_l0.values()) if worst_l0 else 0.0,
        "tracking_max_mm": worst_err[0],
        "state_differences": len(state_diffs),
    }
    return problems, figures


def speed_line(name, s):
    split = s["time_split_s"]
    return (f"  {name:<8} {s['simulated_s']:.2f} s simulated in {s['wall_s']:.2f} s ({s['realtime_factor']:.2f}x real "
            f"time): plant {split['plant']:.2f} s, coordinator + bus {split['coordinator_and_bus']:.2f} s, "
            f"winches {split['winches']:.2f} s")


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cdpr-sim", default=os.path.join(root, "build/host/host_sim/sim/cdpr_sim"))
    ap.add_argument("--image", default=os.path.join(root, "build/cortex-m4f/firmware/winch_pil_image/winch_pil_image.elf"))
    ap.add_argument("--out", default=os.path.join(root, "out/image_in_the_loop"))
    ap.add_argument("--no-repeat", action="store_true", help="skip the second image run (byte-identity)")
    args, sim_args = ap.parse_known_args()
    for path, what in ((args.cdpr_sim, "cdpr_sim (host preset)"), (args.image, "winch_pil_image.elf (cortex-m4f preset)")):
        if not os.path.isfile(path):
            sys.exit(f"image_in_the_loop: {what} not found at {path}")

    host, _, host_log = run(args.cdpr_sim, sim_args, os.path.join(args.out, "host"), [])
    image, stats, image_log = run(args.cdpr_sim, sim_args, os.path.join(args.out, "image"), ["--winch-image", args.image])
    problems, figures = compare(host_log, image_log)
    for key in ("completed", "final_winch_states"):
        if host[key] != image[key]:
            problems.append(f"{key}: host {host[key]}, image {image[key]}")
    host_faults = [(f["node"], f["code"], f["winch_code"], f["time_s"]) for f in host["faults"]]
    image_faults = [(f["node"], f["code"], f["winch_code"], f["time_s"]) for f in image["faults"]]
    if host_faults != image_faults:
        problems.append(f"faults: host {host_faults}, image {image_faults}")
    for s, name in ((host, "host"), (image, "image")):
        if s["error"]:
            problems.append(f"{name} run: {s['error']}")

    print(f"scenario {host['scenario']} ({host['platform']} platform), {figures.get('samples', 0)} logged samples")
    print(f"  L0 command: largest |host - image| {figures.get('l0_max_um', float('nan')):.3f} um (bound {L0_BOUND_UM} um)")
    print(f"  tracking error: largest |host - image| {figures.get('tracking_max_mm', float('nan')):.4f} mm "
          f"(bound {TRACKING_BOUND_MM} mm); host max {host['tracking_error_max_mm']:.3f} mm, "
          f"image max {image['tracking_error_max_mm']:.3f} mm")
    print(f"  winch states: {figures.get('state_differences', 0)} samples differ; faults host {len(host_faults)}, "
          f"image {len(image_faults)}")
    if host["injected_at_s"] is not None or image["injected_at_s"] is not None:
        keys = ("detection_latency_s", "first_hold_latency_s", "all_hold_latency_s", "motion_after_detection_mm")
        figure = lambda v: "null" if v is None else f"{v:.4f}"  # null: not reached in that run
        print("  fault detection: " + ", ".join(f"{k} host {figure(host[k])} image {figure(image[k])}" for k in keys))
        for k in keys:
            if host[k] != image[k]:
                problems.append(f"{k}: host {host[k]}, image {image[k]}")
    if not args.no_repeat:
        _, _, again_log = run(args.cdpr_sim, sim_args, os.path.join(args.out, "image_again"), ["--winch-image", args.image])
        same = filecmp.cmp(image_log, again_log, shallow=False)
        print(f"  two image runs: logs {'byte-identical' if same else 'DIFFER'}")
        if not same:
            problems.append("the two image runs' logs differ")
    print("speed:")
    print(speed_line("host", host))
    print(speed_line("images", image))
    for line in stats:
        print("  " + line)
    if problems:
        print("DIFFERENCES:")
        for p in problems:
            print("  " + p)
        return 1
    print("all targets met")
    return 0


if __name__ == "__main__":
    sys.exit(main())
