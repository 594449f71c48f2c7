"""Tension distribution (host_sim/tension) for a robot carrying a mass at a pose, every result checked.

Methods (METHODS):
  polygon_centroid   (a) the linearized relation (20) of papers/000, centroid of the feasible polygon [20];
                     bounds on tbx (24)
  polygon_min_norm   (a) the same polygon, its point of least ||tbx||
  liu_qiu            (b) Liu & Qiu's fixed-point iteration on catenary cables (papers/001 Section 3); bounds
                     on the tension at B (7)
  newton             (c) a Newton solve of the same coupled problem
  straight_line      massless cables with (b)'s objective and bounds (papers/001's T^s)
The check is tension/check.h's: residuals and bounds recomputed from the horizontal forces alone, with the
linearized model for (a) and the catenary for the others.
"""
from dataclasses import dataclass

import numpy as np

from . import _arrays
from . import robot as _robot
from ._core import tension as _core

METHODS = tuple(_core.METHODS)


class TensionError(_arrays.CdprError):
    """A distribution that failed (`status`: bad_input, infeasible, diverged, ...); `distribution` holds the
    result anyway (for infeasible: the least-violating forces and the violated bounds)."""

    def __init__(self, message, status, distribution):
        super().__init__(message, status)
        self.distribution = distribution


@dataclass(frozen=True)
class Check:
    model: str                   # "linearized" or "catenary"
    force_residual: float        # N
    moment_residual: float       # N m
    largest_bound_excess: float  # N, <= 0 inside the bounds
    violated_count: int
    max_tension: float           # catenary: largest tension along any cable (N), else 0


@dataclass(frozen=True)
class Distribution:
    status: str
    message: str
    horizontal_force: np.ndarray  # tbx per cable (N)
    vertical_force_b: np.ndarray  # force on the platform at B, upward positive (N)
    tension_b: np.ndarray         # |tau_b| (N)
    iterations: int
    inner_solves: int
    last_step: float
    violated: list                # (cable index from 0, "min" | "max", excess N) per violated bound
    check: Check


def distribute(robot, position=None, *, center_of_mass=None, rotation=None, mass=None, method="polygon_centroid",
               inner="variance", tolerance=None, max_iterations=None, weight_per_length=None, tension_min=None,
               tension_max=None, errors="raise"):
    """The cable forces that hold `mass` (kg, at the platform's centre of mass; default the platform's own
    mass) at the pose. weight_per_length, tension_min, tension_max override the robot's values (N/m, N);
    inner ("variance" | "literal"), tolerance (N) and max_iterations apply to liu_qiu and newton.
    errors="raise" raises TensionError unless the status is ok; "status" returns the Distribution whatever its
    status. A problem that cannot be built (tension::MakeProblem: say the pose puts a cable vertical) raises
    TensionError either way, with distribution None."""
    _arrays.check_errors(errors)
    if method not in METHODS:
        raise ValueError(f"method={method!r}: want one of {METHODS}")
    if inner not in ("variance", "literal"):
        raise ValueError(f"inner={inner!r}: want 'variance' or 'literal'")
    p, r = _robot.pose(robot, position, center_of_mass, rotation)
    mass = robot.platform_mass if mass is None else _arrays.check_finite("mass", mass, positive=True)
    tolerance = (_core.DEFAULT_TOLERANCE if tolerance is None else
                 _arrays.check_finite("tolerance", tolerance, positive=True))
    iterations = _core.DEFAULT_MAX_ITERATIONS if max_iterations is None else max_iterations
    if isinstance(iterations, bool) or not isinstance(iterations, (int, np.integer)) or iterations < 1:
        raise ValueError(f"max_iterations={max_iterations!r}: want an integer >= 1")
    nan = float("nan")  # the robot's value (the C++ side reads NaN as "not overridden")
    w = nan if weight_per_length is None else _arrays.check_finite("weight_per_length", weight_per_length)
    if w < 0:
        raise ValueError(f"weight_per_length={weight_per_length!r}: want >= 0")
    t_min = nan if tension_min is None else _arrays.check_finite("tension_min", tension_min)
    t_max = nan if tension_max is None else _arrays.check_finite("tension_max", tension_max)
    d = _core.distribute(robot, p, r, mass, method, inner, tolerance, int(iterations), w, t_min, t_max)
    if "check" not in d:  # the problem itself was rejected (MakeProblem)
        raise TensionError(f"cdpr.tension.distribute: {d['status']}: {d['message']}", d["status"], None)
    d["check"] = Check(**d["check"])
    result = Distribution(**d)
    if errors == "raise" and result.status != "ok":
        raise TensionError(f"cdpr.tension.distribute({method}): {result.status}: {result.message}",
                           result.status, result)
    return result
