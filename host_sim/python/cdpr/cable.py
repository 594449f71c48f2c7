"""The firmware's closed-form hefty-cable model (firmware/cable, papers/000), vectorised over numpy arrays.

One cable in its vertical plane: exit point A at the origin, attachment B at (xb, zb), z up; tbx the horizontal
force at B (N), w the weight per length (N/m), EA0 the axial stiffness (N). The same C++ template the winches
run (cdpr::cable::Evaluate<float> or <double>), one call per point, no Python in the loop.
"""
from typing import NamedTuple

import numpy as np

from . import _arrays
from ._core import cable as _core

STATUS_NAMES = dict(_core.STATUS_NAMES)  # code -> name, as firmware/cable/public/cable/status.h
STATUS_CODES = {name: code for code, name in STATUS_NAMES.items()}


class CableModelError(_arrays.CdprError):
    """A point the model rejects; `status` is its cable::Status name (e.g. "too_slack")."""


class Evaluation(NamedTuple):
    """Per point, shaped like the broadcast inputs; NaN where status != 0 (errors="status" only)."""
    unstrained_length: np.ndarray  # L0 (31) at the requested order (m)
    tan_beta_b: np.ndarray         # dz/dx at B (17)
    tan_beta_a: np.ndarray         # dz/dx at A, leaving A towards B
    vertical_force_b: np.ndarray   # tbz = tbx tan(beta_b) (N)
    tension_b: np.ndarray          # |tau_b| (N)
    max_tension: np.ndarray        # largest tension along the cable (N)
    nu: np.ndarray                 # w xb / tbx (21)
    eta: np.ndarray                # max_tension / EA0 (36)
    status: np.ndarray             # uint8 cable::Status codes, 0 = ok (names: STATUS_NAMES)


_NAMES = ("tbx", "xb", "zb", "w", "EA0", "order")


def evaluate(tbx, xb, zb, w, EA0, order=3, *, dtype=None, errors="raise", out=None):
    """cdpr::cable::Evaluate at every point of the broadcast inputs.

    order: 1 (mass only), 2 (mass and elasticity), 3 (the full series (31)); may be an array too.
    dtype: float32 or float64 (the model's two host paths); default: numpy's result type of the inputs
    (float32 arrays stay float32; integers are computed in float64).
    errors: "raise" (default) raises CableModelError naming the first failing point's status and inputs;
    "status" returns the statuses in Evaluation.status and NaN outputs at those points.
    out: an Evaluation from an earlier call of the same shape and dtype, written in place instead of allocating
    nine new arrays (what a control loop calling this every cycle wants; see benchmark/evaluate_benchmark.py).
    """
    _arrays.check_errors(errors)
    values = (tbx, xb, zb, w, EA0)
    arrays = [_arrays.as_numeric(n, v) for n, v in zip(_NAMES, values)]
    orders = _arrays.integral_orders("order", _arrays.as_numeric("order", order))
    scalar = _arrays.float_dtype(arrays, values, dtype)
    shape = _arrays.broadcast_shape(_NAMES, arrays + [orders])
    n = int(np.prod(shape, dtype=np.int64))
    with np.errstate(over="ignore"):  # a float64 beyond float32's range becomes inf: status not_finite
        flats = [_arrays.flat(a.astype(scalar, copy=False), shape) for a in arrays]
    run = _core.evaluate_float32 if scalar == np.float32 else _core.evaluate_float64
    views = None if out is None else _out_arrays(out, shape, scalar, flats)
    result = run(n, *flats, _arrays.flat(orders, shape), views)
    out = _arrays.finish(result, shape, STATUS_NAMES, _NAMES, arrays + [_arrays.as_numeric("order", order)],
                         "cdpr.cable.evaluate", errors, CableModelError)
    return Evaluation(**out)


def _out_arrays(out, shape, scalar, inputs):
    """The flat views of `out`'s arrays, each checked to be writable in place and apart from the inputs."""
    if not isinstance(out, Evaluation):
        raise TypeError(f"out={type(out).__name__}: want an Evaluation from cdpr.cable.evaluate")
    views = {}
    for field in Evaluation._fields:
        a = getattr(out, field)
        want = np.uint8 if field == "status" else scalar
        if not isinstance(a, np.ndarray) or a.shape != shape or a.dtype != want or not a.flags.c_contiguous:
            got = f"{a.dtype} {a.shape}" if isinstance(a, np.ndarray) else type(a).__name__
            raise ValueError(f"out.{field}: {got}, want a C-contiguous {np.dtype(want)} array of shape {shape}")
        if any(np.may_share_memory(a, i) for i in inputs):
            raise ValueError(f"out.{field} shares memory with an input")
        views[field] = a.reshape(-1)
    return views


def integration_constant_c1(tbx, xb, zb, w, *, dtype=None, errors="raise"):
    """C1 (15) per point (cdpr::cable::IntegrationConstantC1); returns (c1, status)."""
    _arrays.check_errors(errors)
    names = _NAMES[:4]
    values = (tbx, xb, zb, w)
    arrays = [_arrays.as_numeric(n, v) for n, v in zip(names, values)]
    scalar = _arrays.float_dtype(arrays, values, dtype)
    shape = _arrays.broadcast_shape(names, arrays)
    n = int(np.prod(shape, dtype=np.int64))
    with np.errstate(over="ignore"):
        flats = [_arrays.flat(a.astype(scalar, copy=False), shape) for a in arrays]
    c1, status = (_core.c1_float32 if scalar == np.float32 else _core.c1_float64)(n, *flats)
    out = _arrays.finish({"c1": c1, "status": status}, shape, STATUS_NAMES, names, arrays,
                         "cdpr.cable.integration_constant_c1", errors, CableModelError)
    return out["c1"], out["status"]
