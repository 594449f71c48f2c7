"""cdpr.tension.distribute against tension_compare (the same methods and checks, printed), the equilibrium
recomputed here in numpy from the returned forces, the symmetric camera robot centre of
catenary_distribution_test.cc, and the failure statuses."""
import re

import numpy as np
import pytest

import cdpr
from cdpr.tension import TensionError, distribute
from conftest import robot_json, run_cli

# "(b) Liu & Qiu, as printed" (the paper's literal iteration) has no binding: its rows do not match.
ROW = re.compile(r"^  \((a|b|c)\) (polygon centroid|polygon min-norm|Liu & Qiu, project|Newton)\s+(\S+)\s+iter\s+(\d+) "
                 r"solves\s+(\d+)\s+\|F\|\s+(\S+) N\s+\|M\|\s+(\S+) Nm\s+bound excess\s+(\S+) N")
METHOD_OF_LABEL = {"polygon centroid": "polygon_centroid", "polygon min-norm": "polygon_min_norm",
                   "Liu & Qiu, project": "liu_qiu", "Newton": "newton"}


def parse_tension_compare(text):
    """{(x, y, z): {method: (status, iterations, solves, |F| text, |M| text, excess text)}}"""
    poses, current = {}, None
    for line in text.splitlines():
        m = re.match(r"^Pc = \((\S+), (\S+), (\S+)\)$", line)
        if m:
            current = poses.setdefault(tuple(float(v) for v in m.groups()), {})
            continue
        m = ROW.match(line)
        if m:
            current[METHOD_OF_LABEL[m.group(2)]] = (m.group(3), int(m.group(4)), int(m.group(5))) + m.group(6, 7, 8)
    return poses


@pytest.mark.parametrize("robot_name,mass", [("cogiro", 210.0), ("camera_robot", None)])
def test_matches_tension_compare_on_its_default_poses(robot_name, mass):
    robot = cdpr.robot.load(robot_name)
    expected = parse_tension_compare(run_cli("tension_compare", ["--robot", robot_name]))
    # CoGiRo: the table1_static_poses_com_m of cogiro.json; the camera robot: 11 points of papers/001 4.1.
    poses = robot_json(robot_name).get("table1_static_poses_com_m", [None] * 11)
    assert len(expected) == len(poses)
    for position, rows in expected.items():
        assert len(rows) == 4  # (a) x 2, (b), (c)
        for method, (status, iterations, solves, force, moment, excess) in rows.items():
            d = distribute(robot, center_of_mass=position, mass=mass, method=method, errors="status")
            # tension_compare prints Pc with %g: 6 digits are the whole position for these poses.
            assert (d.status, d.iterations, d.inner_solves) == (status, iterations, solves), (position, method)
            assert ("%9.2e" % d.check.force_residual).strip() == force, (position, method)
            assert ("%9.2e" % d.check.moment_residual).strip() == moment, (position, method)
            assert "%.3f" % d.check.largest_bound_excess == excess, (position, method)


@pytest.mark.parametrize("method", cdpr.tension.METHODS)
def test_returned_forces_balance_the_weight(cogiro, method):
    """Sum of -H u_i + v_i e_z and of their moments about P, plus the weight at Pc, recomputed here."""
    com, mass = np.array([1.0, -0.5, 1.2]), 210.0
    d = distribute(cogiro, center_of_mass=com, mass=mass, method=method)
    g = cdpr.robot.inverse_kinematics(cogiro, center_of_mass=com)
    f = -d.horizontal_force[:, None] * g.horizontal_direction + d.vertical_force_b[:, None] * [0, 0, 1.0]
    weight = np.array([0, 0, -mass * cogiro.gravity])
    assert np.linalg.norm(f.sum(axis=0) + weight) < 1e-9 * mass * cogiro.gravity
    moment = np.cross(g.attachment_offset, f).sum(axis=0) + np.cross(cogiro.platform_center_of_mass, weight)
    assert np.linalg.norm(moment) < 1e-9 * mass * cogiro.gravity
    np.testing.assert_allclose(d.tension_b, np.hypot(d.horizontal_force, d.vertical_force_b), rtol=1e-12)
    assert d.status == "ok" and d.check.violated_count == 0


def test_camera_robot_centre_is_symmetric(camera_robot):
    # Mirror-image cables: equal H, and 4 v(H) = m g with the firmware's slope (17) at that H.
    d = distribute(camera_robot, center_of_mass=(50, 45, 10), method="newton")
    h = d.horizontal_force[0]
    assert np.ptp(d.horizontal_force) < 1e-9 * h
    g = cdpr.robot.inverse_kinematics(camera_robot, center_of_mass=(50, 45, 10))
    e = cdpr.cable.evaluate(h, g.span[0], g.height[0], camera_robot.weight_per_length, 1e300)
    assert 4 * (-h * e.tan_beta_b) == pytest.approx(camera_robot.platform_mass * camera_robot.gravity, abs=1e-8)


def test_too_low_upper_bound_is_infeasible_and_names_the_upper_bounds(cogiro):
    with pytest.raises(TensionError) as info:
        distribute(cogiro, center_of_mass=(0, 0, 1), mass=210, tension_max=150)
    assert info.value.status == "infeasible" and "upper bound" in str(info.value)
    d = info.value.distribution
    assert d.violated and all(side == "max" for _, side, _ in d.violated)
    assert d.check.force_residual < 1e-6  # the least-violating point still balances the wrench
    assert distribute(cogiro, center_of_mass=(0, 0, 1), mass=210, tension_max=150, errors="status").status == \
        "infeasible"


def test_bad_arguments_name_the_value(cogiro):
    with pytest.raises(ValueError, match="method='simplex'"):
        distribute(cogiro, center_of_mass=(0, 0, 1), method="simplex")
    with pytest.raises(ValueError, match="inner='exact'"):
        distribute(cogiro, center_of_mass=(0, 0, 1), method="liu_qiu", inner="exact")
    with pytest.raises(ValueError, match="mass=0"):
        distribute(cogiro, center_of_mass=(0, 0, 1), mass=0)
    with pytest.raises(ValueError, match="tension_min=nan"):
        distribute(cogiro, center_of_mass=(0, 0, 1), tension_min=float("nan"))
    with pytest.raises(ValueError, match="weight_per_length=-1"):
        distribute(cogiro, center_of_mass=(0, 0, 1), weight_per_length=-1)
    with pytest.raises(TensionError) as info:  # bounds in the wrong order: the C++ validation names them
        distribute(cogiro, center_of_mass=(0, 0, 1), tension_min=500, tension_max=400)
    assert info.value.status == "bad_input" and "500" in str(info.value)
    with pytest.raises(TensionError) as info:
        distribute(cogiro, center_of_mass=(0, 0, 1), method="newton", weight_per_length=0)
    assert info.value.status == "bad_input" and "weight_per_length" in str(info.value)


def test_a_problem_that_cannot_be_built_raises_whatever_errors_says(camera_robot):
    below_exit_point = camera_robot.exit_points[0] - np.array([0, 0, 5])
    for errors in ("raise", "status"):
        with pytest.raises(TensionError, match="bad_input: inverse kinematics failed: vertical_cable") as info:
            distribute(camera_robot, below_exit_point, errors=errors)
        assert info.value.distribution is None
