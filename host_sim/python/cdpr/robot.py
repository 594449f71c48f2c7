"""Robot descriptions (host_sim/robot), inverse kinematics into the cables' vertical planes, and the forward
statics on exact elastic catenaries (host_sim/statics, the simulator's plant).

Poses: `position` is the platform origin P in the world frame, or give `center_of_mass` (Pc, as the papers
do) instead; `rotation` is None (identity), three X-Y-Z Euler angles in rad (papers/000 VI-A) or a 3x3
rotation matrix (platform -> world).
"""
import os
from dataclasses import dataclass

import numpy as np

from . import _arrays
from ._core import robot as _core

Robot = _core.Robot
ROBOTS = ("cogiro", "camera_robot")  # the descriptions shipped in host_sim/data


class RobotError(_arrays.CdprError):
    """A robot file that does not load, or a pose the inverse kinematics rejects."""


class StaticsError(_arrays.CdprError):
    """Forward statics with bad input or without an equilibrium (`status`: bad_input, cable_failed,
    not_converged)."""


def data_path(name):
    """The file of a shipped robot: the installed package's data/ folder, else the build's host_sim/data."""
    installed = os.path.join(os.path.dirname(__file__), "data", name + ".json")
    return installed if os.path.exists(installed) else _core.shared_data_path(name + ".json")


def load(robot="cogiro"):
    """A shipped robot by name (ROBOTS) or any robot JSON file by path."""
    if not isinstance(robot, (str, os.PathLike)):
        raise TypeError(f"robot={robot!r}: want a name in {ROBOTS} or a path")
    path = data_path(robot) if robot in ROBOTS else os.fspath(robot)
    status, message, model = _core.load(path)
    if status != "ok":
        raise RobotError(f"cdpr.robot.load({robot!r}): {status}: {message}", status)
    return model


def rotation_matrix(rotation):
    """None -> identity; (3,) X-Y-Z Euler angles (rad) -> R = Rx Ry Rz; (3, 3) -> itself (checked finite)."""
    if rotation is None:
        return np.eye(3)
    try:
        r = np.asarray(rotation, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"rotation={rotation!r}: want None, 3 Euler angles or a 3x3 matrix") from None
    if not np.isfinite(r).all():
        raise ValueError(f"rotation={rotation!r}: not finite")
    if r.shape == (3,):
        return _core.rotation_from_xyz_euler(r)
    if r.shape == (3, 3):
        return r
    raise ValueError(f"rotation={rotation!r}: want 3 Euler angles or a 3x3 matrix, got shape {r.shape}")


def xyz_euler_from_rotation(rotation):
    r = rotation_matrix(rotation)
    return _core.xyz_euler_from_rotation(r)


def platform_origin(robot, center_of_mass, rotation=None):
    """P = Pc - R c, c the platform's centre of mass in the platform frame (robot.PoseFromCenterOfMass)."""
    check_robot(robot)
    r = rotation_matrix(rotation)
    return _arrays.vector3("center_of_mass", center_of_mass) - r @ robot.platform_center_of_mass


def check_robot(robot):
    if not isinstance(robot, Robot):
        raise TypeError(f"robot={robot!r}: want a cdpr.robot.Robot (cdpr.robot.load)")


def pose(robot, position=None, center_of_mass=None, rotation=None):
    """(P, R) from exactly one of position / center_of_mass."""
    check_robot(robot)
    if (position is None) == (center_of_mass is None):
        raise ValueError("give exactly one of position (platform origin P) and center_of_mass (Pc)")
    r = rotation_matrix(rotation)
    if position is not None:
        return _arrays.vector3("position", position), r
    return platform_origin(robot, center_of_mass, r), r


@dataclass(frozen=True)
class Geometry:
    """Per cable (one row each): the vertical plane of papers/000, A at its origin, B at (span, height)."""
    azimuth: np.ndarray               # of A -> B, atan2(dy, dx) (rad)
    span: np.ndarray                  # xb (m)
    height: np.ndarray                # zb = B_z - A_z (m)
    chord: np.ndarray                 # ||AB|| (m)
    horizontal_direction: np.ndarray  # (m, 3) unit, A towards B
    attachment_offset: np.ndarray     # (m, 3) R b_i (m)
    attachment_world: np.ndarray      # (m, 3) B_i (m)
    exit_point: np.ndarray            # (m, 3) A_i (m)


def inverse_kinematics(robot, position=None, rotation=None, *, center_of_mass=None):
    """The cables' vertical planes at a pose (robot::InverseKinematics)."""
    p, r = pose(robot, position, center_of_mass, rotation)
    status, geometry = _core.inverse_kinematics(robot, p, r)
    if status != "ok":
        raise RobotError(f"cdpr.robot.inverse_kinematics: {status} at position {p.tolist()}, rotation "
                         f"{r.tolist()}" + (" (rotation not orthonormal)" if status == "bad_pose" else
                                            " (a B_i straight above or below its A_i)"), status)
    return Geometry(**geometry)


@dataclass(frozen=True)
class Equilibrium:
    position: np.ndarray          # P at equilibrium (m)
    rotation: np.ndarray          # R at equilibrium
    center_of_mass: np.ndarray    # Pc at equilibrium (m)
    horizontal_force: np.ndarray  # H per cable (N)
    vertical_force_b: np.ndarray  # FBz per cable, force on the platform, upward positive (N)
    vertical_force_a: np.ndarray  # FAz per cable, force on the exit point, upward positive (N)
    tension_a: np.ndarray         # |tau| at A (N)
    tension_b: np.ndarray         # |tau| at B (N)
    residual: np.ndarray          # sum of wrenches at P, ~0 (N, N m)
    iterations: int
    geometry: Geometry


def forward_statics(robot, unstrained_length, *, mass=None, center_of_mass_platform=None, start_position=None,
                    start_center_of_mass=None, start_rotation=None, max_iterations=None, force_tolerance_ratio=None):
    """Where the platform carrying `mass` (kg; default the platform's own mass) settles on cables of unstrained
    lengths `unstrained_length` (m, one per cable), exact elastic catenaries (statics::SolveForwardStatics),
    Newton from the start pose. center_of_mass_platform: where that mass is, in the platform frame (m; default
    the platform's own centre of mass). start_center_of_mass is taken at that default."""
    check_robot(robot)
    lengths = np.asarray(_arrays.as_numeric("unstrained_length", unstrained_length), dtype=np.float64)
    if lengths.shape != (robot.cable_count,):
        raise ValueError(f"unstrained_length: shape {lengths.shape}, want ({robot.cable_count},) for {robot.name}")
    mass = robot.platform_mass if mass is None else _arrays.check_finite("mass", mass, positive=True)
    com = (robot.platform_center_of_mass if center_of_mass_platform is None else
           _arrays.vector3("center_of_mass_platform", center_of_mass_platform))
    p, r = pose(robot, start_position, start_center_of_mass, start_rotation)
    iterations = _core.STATICS_MAX_ITERATIONS if max_iterations is None else max_iterations
    if isinstance(iterations, bool) or not isinstance(iterations, (int, np.integer)) or iterations < 1:
        raise ValueError(f"max_iterations={max_iterations!r}: want an integer >= 1")
    ratio = (_core.STATICS_FORCE_TOLERANCE_RATIO if force_tolerance_ratio is None else
             _arrays.check_finite("force_tolerance_ratio", force_tolerance_ratio, positive=True))
    status, message, eq = _core.forward_statics(robot, lengths, mass, com, p, r, int(iterations), ratio)
    if status != "ok":
        raise StaticsError(f"cdpr.robot.forward_statics: {status}: {message}", status)
    eq["geometry"] = Geometry(**eq["geometry"])
    return Equilibrium(**eq)
