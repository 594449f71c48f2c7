#!/usr/bin/env python3
"""Writes an example of a user's time-stamped 6-DOF trajectory for cdpr_sim (coordinator/pose_csv.h):
the platform frame's origin P on a figure of eight through CoGiRo's workspace while it rolls, pitches and
yaws by +-10 degrees (each angle's largest excursion), from rest to rest.

  example_pose_trajectory.py DURATION_S ROW_PERIOD_S [POSITION_SCALE] > FILE.csv

POSITION_SCALE (default 1) shrinks the figure of eight (a shorter test trajectory within the speed limits).

Every coordinate is a sum of sines under the window sin^2(pi t / T), so the motion starts and ends at rest.
host_sim/sim/scenarios/cogiro-orientation.csv is `example_pose_trajectory.py 60 0.5`;
tests/sim/scenarios/short-orientation.csv is `example_pose_trajectory.py 15 0.25 0.3`.
"""
import math
import sys


def main():
    duration, period = float(sys.argv[1]), float(sys.argv[2])
    scale_p = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
    rows = int(round(duration / period))
    print(f"# {rows + 1} poses over {duration:g} s: scripts/example_pose_trajectory.py {' '.join(sys.argv[1:])}")
    print("t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg")
    def angles(u):
        window = math.sin(math.pi * u) ** 2
        return (math.sin(6 * math.pi * u) * window, math.sin(4 * math.pi * u + 0.5) * window,
                math.sin(2 * math.pi * u) * math.sin(math.pi * u))
    # Each angle scaled so that its largest excursion is exactly 10 degrees.
    grid = [angles(i / 20000) for i in range(20001)]
    scale = [10.0 / max(abs(a[j]) for a in grid) for j in range(3)]
    for k in range(rows + 1):
        t = k * period
        u = t / duration
        window = math.sin(math.pi * u) ** 2
        x = scale_p * 1.5 * math.sin(2 * math.pi * u) * window
        y = scale_p * 1.0 * math.sin(4 * math.pi * u) * window
        z = 1.0 + scale_p * 0.8 * window
        roll, pitch, yaw = (a * s for a, s in zip(angles(u), scale))
        print(f"{t:.3f},{x:.6f},{y:.6f},{z:.6f},{roll:.4f},{pitch:.4f},{yaw:.4f}")

if __name__ == "__main__":
    main()
