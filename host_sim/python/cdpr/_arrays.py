"""Argument handling shared by the vectorised functions: numpy broadcasting without copying scalars, the
dtype rules, and the errors= policy (raise an exception naming the first bad point, or return statuses)."""
import math

import numpy as np


class CdprError(ValueError):
    """Bad input or a failed computation. `status` is the C++ status name (e.g. "span_not_positive");
    `index` the first failing point of a vectorised call (a tuple into the broadcast shape), else None."""

    def __init__(self, message, status, index=None):
        super().__init__(message)
        self.status = status
        self.index = index


_ERRORS = ("raise", "status")


def check_errors(errors):
    if errors not in _ERRORS:
        raise ValueError(f"errors={errors!r}: want 'raise' or 'status'")


def as_numeric(name, value):
    """np.asarray(value), refusing what is not a real number (strings, objects, complex, booleans)."""
    try:
        a = np.asarray(value)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}={value!r}: not a number or array of numbers ({e})") from None
    if a.dtype.kind not in "fiu":
        raise TypeError(f"{name}={value!r}: dtype {a.dtype} is not a real number type")
    return a


def float_dtype(arrays, values, dtype):
    """The scalar type of the computation: `dtype` when given (float32 or float64), else numpy's result type of
    the inputs (Python scalars do not widen a float32 array), integers computed in float64, float16 in float32."""
    if dtype is not None:
        d = np.dtype(dtype)
        if d not in (np.dtype(np.float32), np.dtype(np.float64)):
            raise ValueError(f"dtype={dtype!r}: want float32 or float64")
        return d
    d = np.result_type(*[v if isinstance(v, (int, float)) and not isinstance(v, bool) else a
                         for v, a in zip(values, arrays)])
    if d.kind in "iu":
        return np.dtype(np.float64)
    if d == np.float16:
        return np.dtype(np.float32)
    if d not in (np.dtype(np.float32), np.dtype(np.float64)):
        raise TypeError(f"dtype {d}: the model has float32 and float64 paths; pass dtype=np.float64 to round")
    return d


def broadcast_shape(names, arrays):
    try:
        return np.broadcast_shapes(*[a.shape for a in arrays])
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in zip(names, arrays))
        raise ValueError(f"shapes do not broadcast together: {shapes}") from None


def flat(a, shape):
    """1-D C-contiguous: length 1 for a single value (the C++ loop reads it with stride 0), else one per point."""
    if a.size == 1:
        return np.ascontiguousarray(a.reshape(1))
    if a.shape != shape:
        a = np.broadcast_to(a, shape)
    return np.ascontiguousarray(a).reshape(-1)


def integral_orders(name, a):
    """Series orders as int64; a float order must be a whole number (the check of its value is the C++'s)."""
    if a.dtype.kind == "f":
        bad = ~(np.isfinite(a) & (a == np.round(a)))
        if bad.any():
            raise ValueError(f"{name}={a[bad].flat[0]!r}: not a whole number (want 1, 2 or 3)")
        a = np.clip(a, -1, 4)  # out of range stays out of range, and fits int64
    elif a.dtype == np.uint64:
        a = np.minimum(a, 4)
    return a.astype(np.int64)


def finish(result, shape, status_names, names, originals, what, errors, error_class):
    """Reshapes each output to `shape`; with errors="raise" raises error_class naming the first failing point
    (its status and every input there), with the count of failures by status."""
    status = result["status"]
    if errors == "raise" and status.size and status.any():
        failed = np.flatnonzero(status)
        first = int(failed[0])
        index = np.unravel_index(first, shape) if shape else ()
        name = status_names[int(status[first])]
        values = ", ".join(f"{n}={_value_at(a, shape, index)!r}" for n, a in zip(names, originals))
        counts = np.bincount(status[failed], minlength=len(status_names))
        summary = ", ".join(f"{status_names[c]} x{counts[c]}" for c in range(len(counts)) if counts[c])
        where = f" at point {tuple(int(i) for i in index)} of shape {shape}" if shape else ""
        raise error_class(f"{what}: {name}{where}: {values} ({len(failed)} of {status.size} points failed: {summary})",
                          name, tuple(int(i) for i in index))
    out = {}
    for key, value in result.items():
        value = value.reshape(shape)
        out[key] = value[()] if shape == () else value
    return out


def _value_at(a, shape, index):
    v = np.broadcast_to(a, shape)[index] if shape else a.reshape(())[()]
    return v.item() if hasattr(v, "item") else v


def check_finite(name, value, positive=False, allow_none=False):
    """A finite float (for the scalar arguments of the robot and tension functions)."""
    if value is None and allow_none:
        return None
    if isinstance(value, bool):
        raise TypeError(f"{name}={value!r}: not a number")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name}={value!r}: not a number") from None
    if not math.isfinite(v) or (positive and not v > 0):
        raise ValueError(f"{name}={value!r}: want a finite number{' > 0' if positive else ''}")
    return v


def vector3(name, value):
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{name}={value!r}: want 3 numbers") from None
    if a.shape != (3,):
        raise ValueError(f"{name}={value!r}: want 3 numbers, got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name}={value!r}: not finite")
    return a
