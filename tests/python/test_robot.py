"""cdpr.robot: loading, inverse kinematics, and the forward statics, checked like
host_sim/statics/forward_statics_test.cc (an equilibrium constructed without the code under test) and
against model_compare (the papers/000 Section VI pipeline rebuilt from the bindings gives its numbers)."""
import json
import math

import numpy as np
import pytest

import cdpr
from cdpr.robot import RobotError, StaticsError
from conftest import robot_json, run_cli


def test_load_shipped_robots_and_files(cogiro, camera_robot, tmp_path):
    assert (cogiro.name, cogiro.cable_count, cogiro.dof, cogiro.point_mass) == ("CoGiRo", 8, 6, False)
    assert (camera_robot.cable_count, camera_robot.dof, camera_robot.point_mass) == (4, 3, True)
    raw = robot_json("cogiro")
    assert cogiro.exit_points.shape == (8, 3) and cogiro.attachment_points.shape == (8, 3)
    assert cogiro.weight_per_length == raw["cable"]["weight_per_length_w"]
    assert cogiro.axial_stiffness == raw["cable"]["young_modulus_E"] * raw["cable"]["cross_section_A0"]
    assert cogiro.tension_max == raw["cable"]["tension_max"]
    np.testing.assert_array_equal(cogiro.exit_points, np.array(raw["exit_points_A"]))
    assert cdpr.robot.load(cdpr.robot.data_path("cogiro")).cable_count == 8  # by path
    with pytest.raises(RobotError, match="file_not_readable: .*nowhere.json") as info:
        cdpr.robot.load(tmp_path / "nowhere.json")
    assert info.value.status == "file_not_readable"
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(RobotError) as info:
        cdpr.robot.load(tmp_path / "bad.json")
    assert info.value.status == "parse_error"
    with pytest.raises(TypeError, match="robot=42"):
        cdpr.robot.load(42)


def test_inverse_kinematics_is_the_geometry_of_the_points(cogiro):
    angles = np.array([0.02, -0.03, 0.05])
    position = np.array([1.0, -2.0, 1.5])
    g = cdpr.robot.inverse_kinematics(cogiro, position, angles)
    rx = np.array([[1, 0, 0], [0, math.cos(0.02), -math.sin(0.02)], [0, math.sin(0.02), math.cos(0.02)]])
    ry = np.array([[math.cos(-0.03), 0, math.sin(-0.03)], [0, 1, 0], [-math.sin(-0.03), 0, math.cos(-0.03)]])
    rz = np.array([[math.cos(0.05), -math.sin(0.05), 0], [math.sin(0.05), math.cos(0.05), 0], [0, 0, 1]])
    rotation = rx @ ry @ rz  # papers/000 VI-A: X-Y-Z Euler angles
    np.testing.assert_allclose(cdpr.robot.rotation_matrix(angles), rotation, atol=1e-15)
    b = position + cogiro.attachment_points @ rotation.T
    ab = b - cogiro.exit_points
    np.testing.assert_allclose(g.span, np.hypot(ab[:, 0], ab[:, 1]), rtol=1e-14)
    np.testing.assert_allclose(g.height, ab[:, 2], atol=1e-14)
    np.testing.assert_allclose(g.chord, np.linalg.norm(ab, axis=1), rtol=1e-14)
    np.testing.assert_allclose(g.attachment_world, b, atol=1e-14)
    np.testing.assert_allclose(cdpr.robot.xyz_euler_from_rotation(rotation), angles, atol=1e-14)
    # The centre of mass form: P = Pc - R c.
    com = position + rotation @ cogiro.platform_center_of_mass
    g2 = cdpr.robot.inverse_kinematics(cogiro, rotation=rotation, center_of_mass=com)
    np.testing.assert_allclose(g2.span, g.span, rtol=1e-13)


def test_inverse_kinematics_bad_poses(cogiro, camera_robot):
    with pytest.raises(RobotError, match="bad_pose.*not orthonormal") as info:
        cdpr.robot.inverse_kinematics(cogiro, [0, 0, 1], 2 * np.eye(3))
    assert info.value.status == "bad_pose"
    with pytest.raises(ValueError, match="position=\\[0, nan, 1\\]: not finite"):
        cdpr.robot.inverse_kinematics(cogiro, [0, float("nan"), 1])
    with pytest.raises(ValueError, match="want 3 numbers, got shape \\(2,\\)"):
        cdpr.robot.inverse_kinematics(cogiro, [0, 1])
    with pytest.raises(ValueError, match="exactly one of position"):
        cdpr.robot.inverse_kinematics(cogiro, [0, 0, 1], center_of_mass=[0, 0, 1])
    below_exit_point = camera_robot.exit_points[0] - np.array([0, 0, 5])
    with pytest.raises(RobotError) as info:
        cdpr.robot.inverse_kinematics(camera_robot, below_exit_point)
    assert info.value.status == "vertical_cable"


def constructed_equilibrium(robot, position, rotation, nominal_h):
    """forward_statics_test.cc's construction: H cancelling the horizontal force (and Mz), each cable's L0 and
    vertical force from the inverse catenary, then the mass and centre of mass the rest carries."""
    g = cdpr.robot.inverse_kinematics(robot, position, rotation)
    m = robot.cable_count
    u = g.horizontal_direction
    rows = [-u[:, 0], -u[:, 1]]
    if not robot.point_mass:
        rows.append(-np.cross(g.attachment_offset, u)[:, 2])
    a = np.array(rows)
    h0 = nominal_h * (1 + 0.15 * np.sin(1.7 * np.arange(m) + 0.3))
    h = h0 - a.T @ np.linalg.solve(a @ a.T, a @ h0)
    s = cdpr.catenary.inverse(g.span, g.height, h, robot.weight_per_length, robot.axial_stiffness)
    f = -h[:, None] * u + s.vertical_force_b[:, None] * np.array([0, 0, 1.0])
    weight = f[:, 2].sum()
    moment = np.cross(g.attachment_offset, f).sum(axis=0)
    rc_world = np.array([-moment[1] / weight, moment[0] / weight, 0.2])
    com_platform = cdpr.robot.rotation_matrix(rotation).T @ rc_world
    return s.unstrained_length, h, s.vertical_force_b, weight / robot.gravity, com_platform


def rotation_angle(r):
    """The angle of rotation r (rad), well-conditioned at every angle: atan2(|vee(r - r^T)| / 2, (trace r - 1) / 2).

    acos((trace r - 1) / 2) turns one rounding of the trace near 3 into 2e-8 rad; the skew part carries the small
    angles to full relative precision instead.
    """
    skew = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return math.atan2(np.linalg.norm(skew) / 2, (np.trace(r) - 1) / 2)


@pytest.mark.parametrize("angle", [0.0, 1e-12, 3e-9, 0.7, 3.0])
def test_rotation_angle_of_an_axis_angle_rotation(angle):
    # Rodrigues' formula about a unit axis: the angle back to a few roundings (4e-16 absolute below 1 rad,
    # where the skew part is 2 sin(angle) to a few ulp; relative near pi, where the cosine part decides).
    axis = np.array([2.0, -1.0, 0.5]) / np.linalg.norm([2.0, -1.0, 0.5])
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    r = np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k
    assert abs(rotation_angle(r) - angle) <= 4e-16 + 4e-16 * angle


@pytest.mark.parametrize("position", [(0, 0, 1), (4, -3.6, 1), (-5, 3, 1.1), (2, 1, 2.5)])
def test_forward_statics_recovers_the_constructed_cogiro_pose(cogiro, position):
    truth = (0.02, -0.03, 0.05)
    l0, h, fbz, mass, com = constructed_equilibrium(cogiro, np.array(position, float), truth, 1500)
    eq = cdpr.robot.forward_statics(cogiro, l0, mass=mass, center_of_mass_platform=com,
                                    start_position=np.array(position) + [0.03, -0.02, 0.04],
                                    start_rotation=(0.03, -0.04, 0.06))
    assert np.linalg.norm(eq.position - position) < 1e-9
    # 1e-9 m and 1e-9 rad: the solver stops at a wrench residual of 1e-13 of the tensions (StaticsOptions); the
    # pose lands within 7e-15 m and rad of the constructed one (measured at these four positions), and the
    # rotation angle below resolves 1e-16 rad, so the bound tests the solver, not the measure or the BLAS.
    assert rotation_angle(eq.rotation.T @ cdpr.robot.rotation_matrix(truth)) < 1e-9
    np.testing.assert_allclose(eq.horizontal_force, h, rtol=1e-6)
    np.testing.assert_allclose(eq.vertical_force_b, fbz, atol=1e-6 * h.max())
    assert eq.iterations < 15


def test_forward_statics_recovers_the_camera_robot_position(camera_robot):
    position = np.array([50.0, 45.0, 10.0])
    l0, _, _, mass, _ = constructed_equilibrium(camera_robot, position, None, 1000)
    eq = cdpr.robot.forward_statics(camera_robot, l0, mass=mass, start_position=position + [0.2, -0.1, 0.1])
    assert np.linalg.norm(eq.position - position) < 1e-9


def test_forward_statics_bad_input(cogiro):
    lengths = np.full(8, 9.5)
    with pytest.raises(ValueError, match="shape \\(7,\\), want \\(8,\\)"):
        cdpr.robot.forward_statics(cogiro, lengths[:7], start_position=[0, 0, 1])
    with pytest.raises(ValueError, match="mass=-3"):
        cdpr.robot.forward_statics(cogiro, lengths, mass=-3, start_position=[0, 0, 1])
    with pytest.raises(StaticsError) as info:
        cdpr.robot.forward_statics(cogiro, np.r_[lengths[:7], -1.0], start_position=[0, 0, 1])
    assert info.value.status == "bad_input" and "unstrained_length_m[7]" in str(info.value)
    with pytest.raises(ValueError, match="max_iterations=0"):
        cdpr.robot.forward_statics(cogiro, lengths, start_position=[0, 0, 1], max_iterations=0)


@pytest.mark.parametrize("order", [1, 2, 3])
def test_model_comparison_rebuilt_from_the_bindings_matches_model_compare(cogiro, order):
    """papers/000 Section VI: tbx from (20) + polygon centroid, L0 from the series at `order`, sent to the
    exact-catenary plant; model_compare does the same in C++."""
    targets = [(0.0, 0.0, 1.0), (2.0, 1.0, 2.0), (-3.0, 2.0, 0.5)]  # > 5 cm apart: no warm start in the CLI
    args = ["--mass", 210, "--model", f"r{order}", "--json"]
    for t in targets:
        args += ["--pose", ",".join(repr(v) for v in t)]
    expected = json.loads(run_cli("model_compare", args))["poses"]
    for target, ref in zip(targets, expected):
        g = cdpr.robot.inverse_kinematics(cogiro, center_of_mass=target)
        d = cdpr.tension.distribute(cogiro, center_of_mass=target, mass=210, method="polygon_centroid")
        e = cdpr.cable.evaluate(d.horizontal_force, g.span, g.height, cogiro.weight_per_length,
                                cogiro.axial_stiffness, order)
        eq = cdpr.robot.forward_statics(cogiro, e.unstrained_length, mass=210, start_center_of_mass=target)
        exact = cdpr.catenary.inverse(g.span, g.height, d.horizontal_force, cogiro.weight_per_length,
                                      cogiro.axial_stiffness)
        assert eq.center_of_mass.tolist() == ref["reached"]  # the same C++ on the same inputs: the same bits
        assert np.linalg.norm(eq.center_of_mass - target) == pytest.approx(ref["dX_m"], rel=1e-12)
        assert np.abs(e.unstrained_length - exact.unstrained_length).max() == pytest.approx(ref["dL_m"], rel=1e-12)
        assert e.nu.max() == pytest.approx(ref["nu_max"], rel=1e-15)
        assert (e.max_tension / cogiro.axial_stiffness).max() == pytest.approx(ref["eta_max"], rel=1e-15)


def test_functions_taking_a_robot_name_a_wrong_one():
    for call in (lambda: cdpr.robot.inverse_kinematics("cogiro", [0, 0, 1]),
                 lambda: cdpr.robot.forward_statics(None, [9.0] * 8, start_position=[0, 0, 1]),
                 lambda: cdpr.tension.distribute({"name": "cogiro"}, [0, 0, 1])):
        with pytest.raises(TypeError, match="robot=.*: want a cdpr.robot.Robot"):
            call()
