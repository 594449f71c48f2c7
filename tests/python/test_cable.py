"""cdpr.cable.evaluate against the cable_eval CLI (the same model behind a text pipe), against the closed
forms the C++ tests use (firmware/cable/catenary_test.cc), and its statuses and dtype rules."""
import math

import numpy as np
import pytest

import cdpr
from cdpr.cable import CableModelError, Evaluation, evaluate
from conftest import run_cli

W_COGIRO = 0.62784
EA_COGIRO = 35e9 * 8.2051e-6


def workspace_points(count, seed):
    """Cables of the precision domain of firmware/cable (xb 0.1..30 m, zb -15..15 m, tbx 10..20000 N)."""
    rng = np.random.default_rng(seed)
    return (10 ** rng.uniform(1, math.log10(20000), count), rng.uniform(0.1, 30, count), rng.uniform(-15, 15, count))


# Inputs the model rejects, each with the status the CLI must name too (cable/status.h).
BAD_LINES = [
    ((-1, 10, 0, 1, 1e9), "horizontal_force_not_positive"),
    ((100, 0, 0, 1, 1e9), "span_not_positive"),
    ((100, 10, 0, 0, 1e9), "weight_not_positive"),
    ((100, 10, 0, 1, 0), "stiffness_not_positive"),
    ((float("nan"), 10, 0, 1, 1e9), "not_finite"),
    ((0.1, 30, 2, W_COGIRO, EA_COGIRO), "too_slack"),
    ((3e5, 10, 2, W_COGIRO, EA_COGIRO), "strain_too_large"),
]


@pytest.mark.parametrize("scalar", ["float", "double"])
@pytest.mark.parametrize("order", [1, 2, 3])
def test_matches_cable_eval_digit_for_digit(scalar, order):
    tbx, xb, zb = workspace_points(300, seed=order)
    rows = [(t, x, z, W_COGIRO, EA_COGIRO) for t, x, z in zip(tbx, xb, zb)] + [r for r, _ in BAD_LINES]
    stdin = "".join(" ".join(repr(float(v)) for v in row) + "\n" for row in rows)
    lines = run_cli("cable_eval", ["--scalar", scalar, "--order", order], stdin=stdin).splitlines()
    assert len(lines) == len(rows)
    a = np.array(rows, dtype=np.float64).T
    dtype = np.float32 if scalar == "float" else np.float64
    e = evaluate(a[0], a[1], a[2], a[3], a[4], order, dtype=dtype, errors="status")
    c1, c1_status = cdpr.cable.integration_constant_c1(a[0], a[1], a[2], a[3], dtype=dtype, errors="status")
    assert e.unstrained_length.dtype == dtype
    for i, line in enumerate(lines):
        if line.startswith("error "):
            assert cdpr.cable.STATUS_NAMES[int(e.status[i])] == line.split()[1], (i, rows[i])
            assert np.isnan(e.unstrained_length[i])
            continue
        assert e.status[i] == 0 and c1_status[i] == 0, (i, rows[i])
        ours = [e.unstrained_length[i], e.tan_beta_b[i], e.tan_beta_a[i], c1[i], e.nu[i], e.eta[i]]
        assert " ".join("%.9g" % float(v) for v in ours) == line, (i, rows[i])
    assert [line.split()[1] for line in lines[-len(BAD_LINES):]] == [s for _, s in BAD_LINES]


def test_level_span_is_the_symmetric_catenary():
    # zb = 0: L0 = (2/mu) sinh(h), tan(beta_b) = sinh(h) = -tan(beta_a), mu = w / tbx, h = mu xb / 2.
    tbx, xb, w = 150.0, 12.0, W_COGIRO
    mu = w / tbx
    h = mu * xb / 2
    e = evaluate(tbx, xb, 0.0, w, EA_COGIRO, 1)
    assert e.unstrained_length == pytest.approx(2 / mu * math.sinh(h), abs=1e-12)
    assert e.tan_beta_b == pytest.approx(math.sinh(h), abs=1e-15)
    assert e.tan_beta_a == pytest.approx(-math.sinh(h), abs=1e-15)
    assert e.nu == pytest.approx(w * xb / tbx, abs=1e-16)


def test_taut_cable_tends_to_the_stretched_chord():
    # w -> 0: straight cable, L0 = chord (1 - T/EA + (T/EA)^2), T = tbx chord / xb.
    tbx, xb, zb, ea = 2000.0, 3.0, 4.0, 1e5
    strain = tbx * 5.0 / xb / ea
    e = evaluate(tbx, xb, zb, 1e-9, ea, 3)
    assert e.unstrained_length == pytest.approx(5.0 * (1 - strain + strain * strain), abs=1e-9)
    assert e.tan_beta_b == pytest.approx(zb / xb, abs=1e-9)
    assert e.tension_b == pytest.approx(tbx * 5.0 / xb, abs=1e-6)


def test_series_orders_match_their_integrals():
    # Order k adds (-1)^(k+1) (tbx/EA)^(k-1) * integral of cosh^k(mu x + C1) over [0, xb] (Simpson, C1 by
    # bisection on (13)): computed here in numpy, independent of the closed forms.
    tbx, xb, zb, w, ea = 40.0, 20.0, -6.0, 1.8424, 1e5
    mu = w / tbx
    lo, hi = -20.0, 20.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (math.cosh(mu * xb + mid) - math.cosh(mid)) / mu - zb > 0:
            hi = mid
        else:
            lo = mid
    c1 = 0.5 * (lo + hi)
    x = np.linspace(0, xb, 20001)
    simpson = np.where(np.arange(x.size) % 2 == 1, 4.0, 2.0)
    simpson[0] = simpson[-1] = 1.0

    def integral(power):
        return float(np.sum(np.cosh(mu * x + c1) ** power * simpson) * (xb / 20000) / 3)

    strain = tbx / ea
    l1 = integral(1)
    l2 = l1 - strain * integral(2)
    l3 = l2 + strain * strain * integral(3)
    e = evaluate(tbx, xb, zb, w, ea, np.array([1, 2, 3]))
    np.testing.assert_allclose(e.unstrained_length, [l1, l2, l3], rtol=0, atol=1e-9)
    assert e.tan_beta_a[0] == pytest.approx(math.sinh(c1), abs=1e-9)
    c1_model, _ = cdpr.cable.integration_constant_c1(tbx, xb, zb, w)
    assert c1_model == pytest.approx(c1, abs=1e-12)


# firmware/cable/catenary_test.cc EachBadInputHasItsOwnCode, float32: (tbx, xb, zb, w, EA0, order) -> status.
NAN, INF = float("nan"), float("inf")
STATUS_CASES = [
    ((100, 10, 2, W_COGIRO, EA_COGIRO, 3), "ok"),
    ((100, 0, 2, W_COGIRO, EA_COGIRO, 3), "span_not_positive"),
    ((100, -1, 2, W_COGIRO, EA_COGIRO, 3), "span_not_positive"),
    ((0, 10, 2, W_COGIRO, EA_COGIRO, 3), "horizontal_force_not_positive"),
    ((-5, 10, 2, W_COGIRO, EA_COGIRO, 3), "horizontal_force_not_positive"),
    ((100, 10, 2, 0, 1e5, 3), "weight_not_positive"),
    ((100, 10, 2, -1, 1e5, 3), "weight_not_positive"),
    ((100, 10, 2, 0.6, 0, 3), "stiffness_not_positive"),
    ((NAN, 10, 2, W_COGIRO, EA_COGIRO, 3), "not_finite"),
    ((INF, 10, 2, W_COGIRO, EA_COGIRO, 3), "not_finite"),
    ((100, NAN, 2, W_COGIRO, EA_COGIRO, 3), "not_finite"),
    ((100, 10, -INF, W_COGIRO, EA_COGIRO, 3), "not_finite"),
    ((100, 10, 2, NAN, 1e5, 3), "not_finite"),
    ((100, 10, 2, 0.6, INF, 3), "not_finite"),
    ((0.1, 30, 2, W_COGIRO, EA_COGIRO, 3), "too_slack"),
    ((1e-30, 10, 2, W_COGIRO, EA_COGIRO, 3), "too_slack"),
    ((100, 1e-38, 10, W_COGIRO, EA_COGIRO, 3), "overflow"),
    ((3e5, 10, 2, W_COGIRO, EA_COGIRO, 3), "strain_too_large"),
    ((100, 10, 2, W_COGIRO, EA_COGIRO, 4), "invalid_order"),
    ((100, 10, 2, W_COGIRO, EA_COGIRO, 0), "invalid_order"),
]


def test_every_status_in_one_call_as_a_status_array():
    columns = list(zip(*[args for args, _ in STATUS_CASES]))
    e = evaluate(*[np.array(c, dtype=np.float64) for c in columns[:5]], np.array(columns[5]), dtype=np.float32,
                 errors="status")
    assert [cdpr.cable.STATUS_NAMES[int(s)] for s in e.status] == [s for _, s in STATUS_CASES]
    failed = e.status != 0
    for field in e._fields[:-1]:
        values = getattr(e, field)
        assert np.isnan(values[failed]).all(), field  # failed points: NaN, explained by the status
        assert np.isfinite(values[~failed]).all(), field


@pytest.mark.parametrize("args,status", STATUS_CASES[1:], ids=[s for _, s in STATUS_CASES[1:]])
def test_every_status_raises_naming_status_and_value(args, status):
    with pytest.raises(CableModelError) as info:
        evaluate(*args, dtype=np.float32)
    assert info.value.status == status
    message = str(info.value)
    assert message.startswith(f"cdpr.cable.evaluate: {status}: ")
    for name, value in zip(("tbx", "xb", "zb", "w", "EA0", "order"), args):
        assert f"{name}={value!r}" in message


def test_error_names_the_first_failing_point_of_an_array_and_counts_the_rest():
    tbx = np.array([[100.0, 100.0, -2.0], [100.0, 0.0, 100.0]])
    with pytest.raises(CableModelError) as info:
        evaluate(tbx, np.array([[10.0, 10.0, 10.0], [10.0, 10.0, 10.0]]), 0.0, 1.0, 1e9)
    assert info.value.index == (0, 2)
    assert "horizontal_force_not_positive at point (0, 2) of shape (2, 3): tbx=-2.0, xb=10.0" in str(info.value)
    assert "(2 of 6 points failed: horizontal_force_not_positive x2)" in str(info.value)
    assert isinstance(info.value, cdpr.CdprError) and isinstance(info.value, ValueError)


def test_dtypes():
    f32 = np.float32
    assert evaluate(np.array([100, 200], f32), 10, 0, W_COGIRO, EA_COGIRO).unstrained_length.dtype == f32
    assert evaluate(np.array([100.0, 200.0]), 10, 0, W_COGIRO, EA_COGIRO).unstrained_length.dtype == np.float64
    assert evaluate(np.array([100, 200]), 10, 0, 1, 1000000).unstrained_length.dtype == np.float64  # integers
    assert evaluate(np.array([100], np.float16), 10, 0, 1, 1e6).unstrained_length.dtype == f32
    # A float64 array with a float32 one: float64, unless dtype says otherwise.
    mixed = evaluate(np.array([100.0]), np.array([10.0], f32), 0, 1, 1e6)
    assert mixed.unstrained_length.dtype == np.float64
    assert evaluate(np.array([100.0]), 10, 0, 1, 1e6, dtype="float32").unstrained_length.dtype == f32
    # float32 and float64 agree to the float precision promised in cable/catenary.h for this cable.
    tbx, xb, zb = workspace_points(1000, seed=7)
    single = evaluate(tbx.astype(f32), xb.astype(f32), zb.astype(f32), W_COGIRO, EA_COGIRO, errors="status")
    double = evaluate(tbx.astype(f32).astype(np.float64), xb.astype(f32).astype(np.float64),
                      zb.astype(f32).astype(np.float64), float(f32(W_COGIRO)), float(f32(EA_COGIRO)),
                      errors="status")
    np.testing.assert_array_equal(single.status, double.status)
    ok = single.status == 0  # a few steep, taut cables of the box have tension > EA0: strain_too_large
    assert ok.sum() > 990
    err = np.abs(single.unstrained_length[ok].astype(np.float64) - double.unstrained_length[ok])
    assert (err <= 4e-6 + 2e-7 * double.unstrained_length[ok]).all(), err.max()
    # Scalars in, scalars out.
    scalar = evaluate(100.0, 10.0, 0.0, 1.0, 1e9)
    assert isinstance(scalar.unstrained_length, np.float64) and scalar.status == 0


@pytest.mark.parametrize("bad,exception,text", [
    (dict(tbx="100"), TypeError, "tbx='100'"),
    (dict(xb=1 + 2j), TypeError, "xb=(1+2j)"),
    (dict(w=[True]), TypeError, "w=[True]"),
    (dict(EA0=object()), TypeError, "EA0="),
    (dict(tbx=np.array([100], np.longdouble)), TypeError, f"dtype {np.dtype(np.longdouble)}"),
    (dict(dtype=np.int32), ValueError, "dtype=<class 'numpy.int32'>"),
    (dict(order=2.5), ValueError, "order=2.5"),
    (dict(order="3"), TypeError, "order='3'"),
    (dict(errors="ignore"), ValueError, "errors='ignore'"),
    (dict(xb=np.ones(3), zb=np.ones(4)), ValueError, "xb (3,), zb (4,)"),
])
def test_bad_arguments_raise_naming_the_value(bad, exception, text):
    args = dict(tbx=100.0, xb=10.0, zb=0.0, w=1.0, EA0=1e9)
    args.update(bad)
    with pytest.raises(exception) as info:
        evaluate(**args)
    assert text in str(info.value)


def test_broadcasting_and_empty_inputs():
    e = evaluate(np.array([[100.0], [200.0]]), np.array([5.0, 10.0, 20.0]), 0.0, W_COGIRO, EA_COGIRO,
                 errors="status")
    assert e.unstrained_length.shape == (2, 3) and (e.status == 0).all()
    for i, t in enumerate((100.0, 200.0)):
        for j, x in enumerate((5.0, 10.0, 20.0)):
            assert e.unstrained_length[i, j] == evaluate(t, x, 0.0, W_COGIRO, EA_COGIRO).unstrained_length
    empty = evaluate(np.zeros(0), 10.0, 0.0, 1.0, 1e9)
    assert empty.unstrained_length.shape == (0,) and empty.status.shape == (0,)
    # A non-contiguous view is read like its copy.
    tbx = np.linspace(50, 500, 20)[::3]
    np.testing.assert_array_equal(evaluate(tbx, 10, 0, 1, 1e9).unstrained_length,
                                  evaluate(tbx.copy(), 10, 0, 1, 1e9).unstrained_length)


def test_float64_to_float32_overflow_is_not_finite_naming_the_original_value():
    with pytest.raises(CableModelError) as info:
        evaluate(1e300, 10.0, 0.0, 1.0, 1e9, dtype=np.float32)
    assert info.value.status == "not_finite" and "tbx=1e+300" in str(info.value)


def test_out_reuses_the_arrays_of_an_earlier_call():
    tbx, xb, zb = workspace_points(50, seed=3)
    first = evaluate(tbx, xb, zb, W_COGIRO, EA_COGIRO, errors="status")
    buffers = evaluate(tbx * 1.5, xb, zb, W_COGIRO, EA_COGIRO, errors="status")
    again = evaluate(tbx, xb, zb, W_COGIRO, EA_COGIRO, errors="status", out=buffers)
    for field in Evaluation._fields:
        assert getattr(again, field) is not getattr(first, field)
        np.testing.assert_array_equal(getattr(again, field), getattr(first, field))
        assert np.shares_memory(getattr(again, field), getattr(buffers, field)), field
    # Written in place: the buffers now hold the second evaluation.
    np.testing.assert_array_equal(buffers.unstrained_length, first.unstrained_length)
    with pytest.raises(ValueError, match=r"out.unstrained_length: float64 \(50,\), want a C-contiguous float32"):
        evaluate(tbx, xb, zb, W_COGIRO, EA_COGIRO, dtype=np.float32, out=buffers)
    with pytest.raises(ValueError, match=r"want a C-contiguous float64 array of shape \(10,\)"):
        evaluate(tbx[:10], xb[:10], zb[:10], W_COGIRO, EA_COGIRO, out=buffers)
    with pytest.raises(ValueError, match="out.unstrained_length shares memory with an input"):
        evaluate(buffers.unstrained_length, xb, zb, W_COGIRO, EA_COGIRO, out=buffers)
    with pytest.raises(TypeError, match="out=dict"):
        evaluate(tbx, xb, zb, W_COGIRO, EA_COGIRO, out={})
