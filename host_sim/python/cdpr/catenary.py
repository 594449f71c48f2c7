"""The exact elastic catenary of one cable (host_sim/catenary, Irvine; papers/000 (1)-(3)), in float64.

A at (0, 0), B at (span, height), span > 0, z up; w the weight per length (N/m), EA0 the axial stiffness (N),
inf for an inextensible cable. Forces as the `catenary` CLI prints them: horizontal_force H > 0; the vertical
components of the force the cable exerts on A and on B, positive upward (vertical_force_a, vertical_force_b).
Each point is a cold Newton solve that either meets the solver's tolerance or reports not_converged.
"""
from typing import NamedTuple

import numpy as np

from . import _arrays
from ._core import catenary as _core

STATUS_NAMES = dict(_core.STATUS_NAMES)  # code -> name, as host_sim/catenary/public/catenary/status.h
STATUS_CODES = {name: code for code, name in STATUS_NAMES.items()}


class CatenaryError(_arrays.CdprError):
    """A point the solver rejects or cannot solve; `status` is its catenary::Status name."""


class Solution(NamedTuple):
    """Per point, shaped like the broadcast inputs; NaN (iterations -1) where status != 0."""
    horizontal_force: np.ndarray   # H (N)
    vertical_force_a: np.ndarray   # FAz, on A, upward positive (N)
    vertical_force_b: np.ndarray   # FBz, on B, upward positive (N)
    unstrained_length: np.ndarray  # L0 (m)
    tension_a: np.ndarray          # |tau| at A (N)
    tension_b: np.ndarray          # |tau| at B (N)
    iterations: np.ndarray         # Newton iterations
    status: np.ndarray             # uint8 catenary::Status codes, 0 = ok


def _solve(run, what, names, values, errors):
    _arrays.check_errors(errors)
    arrays = [_arrays.as_numeric(n, v) for n, v in zip(names, values)]
    shape = _arrays.broadcast_shape(names, arrays)
    n = int(np.prod(shape, dtype=np.int64))
    flats = [_arrays.flat(a.astype(np.float64, copy=False), shape) for a in arrays]
    result = run(n, flats[0], flats[1], flats[2], flats[4], flats[3])  # C++ order: ..., EA0, w
    return Solution(**_arrays.finish(result, shape, STATUS_NAMES, names, arrays, what, errors, CatenaryError))


def forward(span, height, length, w, EA0, *, errors="raise"):
    """The cable of unstrained length `length` between A and B -> H and the end forces (SolveForward)."""
    return _solve(_core.forward, "cdpr.catenary.forward", ("span", "height", "length", "w", "EA0"),
                  (span, height, length, w, EA0), errors)


def inverse(span, height, horizontal_force, w, EA0, *, errors="raise"):
    """The cable between A and B whose horizontal force is `horizontal_force` -> L0 and the end forces
    (SolveInverse)."""
    return _solve(_core.inverse, "cdpr.catenary.inverse", ("span", "height", "horizontal_force", "w", "EA0"),
                  (span, height, horizontal_force, w, EA0), errors)
