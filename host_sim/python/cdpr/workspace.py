"""Workspace maps with sagging cables, one platform pose at a time (the work of one cdpr.sweep workspace task).

At a pose (centre of mass Pc, orientation R) carrying `mass`:
  - wrench feasibility with the exact elastic catenary: tension distribution (b) (cdpr.tension "liu_qiu",
    papers/001 Section 3) within the robot's tension bounds at B; and with straight cables ("straight_line",
    the massless T^s with the same objective and bounds);
  - the static pose error dX (papers/000 (34)) of each cable model, as host_sim/model_compare computes it for
    the identity orientation: the model's unstrained lengths sent to the exact-catenary plant (forward statics),
    dX = |reached Pc - target Pc|. massless: the chord; elastic: chord / (1 + tau / EA0) (32); r1..r3: the
    series (31) of that order. The forces the lengths are evaluated at come from distribution (a)'s polygon
    centroid, massless (w = 0) for massless and elastic, with (20) for the series.
A pose where a step fails keeps its row: the status names what failed, the figures it could not reach are NaN.
"""
import math

import numpy as np

from . import cable, robot as _robot, tension

MODELS = ("massless", "elastic", "r1", "r2", "r3")
INEXTENSIBLE_AXIAL_STIFFNESS_N = 1e15


def _model_lengths(r, geometry, mass, rotation, com):
    """{model: L0 per cable} and {model: why it has none}."""
    lengths, why = {}, {}
    span, height = geometry.span, geometry.height
    chord = np.hypot(span, height)
    massless = tension.distribute(r, center_of_mass=com, rotation=rotation, mass=mass, method="polygon_centroid",
                                  weight_per_length=0.0, errors="status")
    if massless.status == "ok":
        lengths["massless"] = chord
        ea = r.axial_stiffness
        lengths["elastic"] = chord if math.isinf(ea) else chord / (1.0 + massless.tension_b / ea)
    else:
        why["massless"] = why["elastic"] = f"distribution (a) massless: {massless.status}"
    hefty = tension.distribute(r, center_of_mass=com, rotation=rotation, mass=mass, method="polygon_centroid",
                               errors="status")
    if hefty.status == "ok":
        # Inextensible cables (EA0 inf, the camera robot's file): the series' elastic terms go as 1 / EA0, and
        # at 1e15 N they are below 1e-9 of the length for the robots' forces, far below any dX shown.
        ea = r.axial_stiffness if math.isfinite(r.axial_stiffness) else INEXTENSIBLE_AXIAL_STIFFNESS_N
        for order in (1, 2, 3):
            e = cable.evaluate(hefty.horizontal_force, span, height, r.weight_per_length, ea, order=order,
                               errors="status")
            bad = [cable.STATUS_NAMES[int(c)] for c in np.atleast_1d(e.status) if c != 0]
            if bad:
                why[f"r{order}"] = f"series order {order}: {bad[0]}"
            else:
                lengths[f"r{order}"] = np.asarray(e.unstrained_length, dtype=np.float64)
    else:
        for order in (1, 2, 3):
            why[f"r{order}"] = f"distribution (a) (20): {hefty.status}"
    return lengths, why


def evaluate_pose(r, center_of_mass, rotation_deg, mass):
    """One pose's row: feasibility with catenary and straight cables, each model's dX (mm)."""
    com = np.asarray(center_of_mass, dtype=np.float64)
    rotation = np.radians(np.asarray(rotation_deg, dtype=np.float64))
    row = {"x_m": com[0], "y_m": com[1], "z_m": com[2], "roll_deg": rotation_deg[0], "pitch_deg": rotation_deg[1],
           "yaw_deg": rotation_deg[2], "status": "ok"}
    for m in MODELS:
        row[f"dX_{m}_mm"] = math.nan
    try:
        geometry = _robot.inverse_kinematics(r, center_of_mass=com, rotation=rotation)
    except _robot.RobotError as e:
        row.update(feasible_catenary=False, feasible_straight=False, catenary_status=e.status,
                   straight_status=e.status, status=f"inverse kinematics: {e.status}")
        return row
    statuses = {}
    for key, method in (("catenary", "liu_qiu"), ("straight", "straight_line")):
        try:
            statuses[key] = tension.distribute(r, center_of_mass=com, rotation=rotation, mass=mass, method=method,
                                               errors="status").status
        except tension.TensionError as e:
            statuses[key] = e.status
        row[f"feasible_{key}"] = statuses[key] == "ok"
        row[f"{key}_status"] = statuses[key]
    if statuses["catenary"] != "ok":
        row["status"] = "outside the catenary workspace"
        return row
    problems = []
    lengths, why = _model_lengths(r, geometry, mass, rotation, com)
    problems += [f"{m}: {why[m]}" for m in MODELS if m in why]
    for m in MODELS:
        if m not in lengths:
            continue
        try:
            eq = _robot.forward_statics(r, lengths[m], mass=mass, start_center_of_mass=com, start_rotation=rotation)
        except _robot.StaticsError as e:
            problems.append(f"{m}: plant {e.status}")
            continue
        row[f"dX_{m}_mm"] = 1e3 * float(np.linalg.norm(eq.center_of_mass - com))
    if problems:
        row["status"] = "; ".join(problems)
    return row


def grid_box(r, margin, z_fractions=(0.1, 0.7)):
    """The box of centre-of-mass positions the map covers: horizontally the exit points' bounding box shrunk
    by `margin` (a fraction of each side) on every side; vertically from z_fractions[0] to z_fractions[1] of
    the lowest exit point's height (both robots hang their platform below exit points at one height)."""
    exits = np.asarray(r.exit_points)
    low, high = exits.min(axis=0), exits.max(axis=0)
    pad = margin * (high - low)
    top = float(low[2])
    return (np.array([low[0] + pad[0], low[1] + pad[1], z_fractions[0] * top]),
            np.array([high[0] - pad[0], high[1] - pad[1], z_fractions[1] * top]))
