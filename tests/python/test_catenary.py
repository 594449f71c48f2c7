"""cdpr.catenary.forward/inverse against the `catenary` CLI (JSON per call), against the closed forms of
host_sim/catenary/catenary_test.cc, and its statuses."""
import json
import math

import numpy as np
import pytest

import cdpr
from cdpr.catenary import CatenaryError, forward, inverse
from conftest import run_cli

W, EA = 0.62784, 287178.5  # CoGiRo's cable
# (span, height, length or H, EA): level, below, above, steep, slack, inextensible
FORWARD_CASES = [(10, 0, 10.3, EA), (9, -5, 10.3, EA), (12, 4, 12.9, EA), (2, -9, 9.5, EA), (20, -3, 25.0, EA),
                 (10, 0, 10.016675001984403, math.inf)]
INVERSE_CASES = [(10, 0, 50, EA), (9, -5, 1500, EA), (12, 4, 300, EA), (2, -9, 20000, EA), (30, -10, 15, EA),
                 (10, 0, 50, math.inf)]


def cli(mode, span, height, given, ea):
    flag = "--length" if mode == "forward" else "--horizontal-force"
    out = run_cli("catenary", [mode, "--span", repr(float(span)), "--height", repr(float(height)), flag,
                               repr(float(given)), "--ea", "inf" if math.isinf(ea) else repr(ea), "--w", repr(W)])
    return json.loads(out)


@pytest.mark.parametrize("mode,cases", [("forward", FORWARD_CASES), ("inverse", INVERSE_CASES)])
def test_matches_the_cli_exactly(mode, cases):
    a = np.array(cases, dtype=np.float64).T
    solve = forward if mode == "forward" else inverse
    s = solve(a[0], a[1], a[2], W, a[3])
    for i, case in enumerate(cases):
        expected = cli(mode, *case)
        # %.17g round-trips a double: the same solver on the same input gives the same bits.
        assert float(s.vertical_force_a[i]) == expected["FAz"], case
        assert float(s.vertical_force_b[i]) == expected["FBz"], case
        assert int(s.iterations[i]) == expected["iterations"], case
        if mode == "forward":
            assert float(s.horizontal_force[i]) == expected["H"], case
        else:
            assert float(s.unstrained_length[i]) == expected["L0"], case


def test_inextensible_symmetric_cable_is_the_closed_form():
    # Level ends, EA = inf: L0 = (2 H / w) sinh(w X / (2 H)), each end carries half the weight.
    span, h = 12.0, 40.0
    l0 = 2 * h / W * math.sinh(W * span / (2 * h))
    s = inverse(span, 0.0, h, W, math.inf)
    assert s.unstrained_length == pytest.approx(l0, rel=1e-13)
    assert s.vertical_force_a == pytest.approx(-0.5 * W * l0, abs=1e-12)
    assert s.vertical_force_b == pytest.approx(-0.5 * W * l0, abs=1e-12)
    assert forward(span, 0.0, l0, W, math.inf).horizontal_force == pytest.approx(h, rel=1e-10)


def test_taut_straight_limit_is_hookes_law():
    ea, span, height = 2.87e5, 10.0, 10.0
    chord = math.hypot(span, height)
    s = forward(span, height, chord / (1 + 1e-4), 1e-9, ea)
    assert s.tension_b == pytest.approx(ea * 1e-4, rel=1e-6)
    assert s.horizontal_force == pytest.approx(ea * 1e-4 * span / chord, abs=1e-6 * ea * 1e-4)


def test_inverse_round_trips_forward_over_an_array():
    span = np.linspace(1, 30, 25)
    height = np.linspace(-15, 10, 25)
    h = np.geomspace(20, 20000, 25)
    inv = inverse(span, height, h, W, EA)
    fwd = forward(span, height, inv.unstrained_length, W, EA)
    np.testing.assert_allclose(fwd.horizontal_force, h, rtol=1e-9)
    # The weight of the cable is the difference of the end forces.
    np.testing.assert_allclose(-(inv.vertical_force_a + inv.vertical_force_b), W * inv.unstrained_length, rtol=1e-12)


STATUS_CASES = [
    (("forward", -1, 0, 2, 1, math.inf), "span_not_positive"),
    (("forward", 1, 0, 0, 1, math.inf), "length_not_positive"),
    (("forward", 1, 0, 2, 0, math.inf), "weight_not_positive"),
    (("forward", 1, 0, 2, 1, 0), "stiffness_not_positive"),
    (("forward", 1, math.nan, 2, 1, 1e5), "not_finite"),
    (("forward", 3, 4, 4.9, 1, math.inf), "no_solution"),  # inextensible and shorter than the chord
    (("inverse", 1, 0, -3, 1, math.inf), "horizontal_force_not_positive"),
    (("inverse", 1, 0, math.inf, 1, math.inf), "not_finite"),
    (("inverse", 1000, 0, 1, 1, math.inf), "no_solution"),  # w X / H = 1000 > 600
]


@pytest.mark.parametrize("args,status", STATUS_CASES, ids=[s for _, s in STATUS_CASES])
def test_statuses_raise_or_come_back_as_an_array(args, status):
    solve = forward if args[0] == "forward" else inverse
    with pytest.raises(CatenaryError) as info:
        solve(*args[1:])
    assert info.value.status == status
    assert f"cdpr.catenary.{args[0]}: {status}: span={args[1]!r}, height={args[2]!r}" in str(info.value)
    good = (10.0, 0.0, 50.0 if args[0] == "inverse" else 10.5, W, EA)
    s = solve(*[np.array([bad, ok]) for bad, ok in zip(args[1:], good)], errors="status")
    assert [cdpr.catenary.STATUS_NAMES[int(c)] for c in s.status] == [status, "ok"]
    assert np.isnan(s.horizontal_force[0]) and s.iterations[0] == -1 and np.isfinite(s.horizontal_force[1])


def test_bad_arguments():
    with pytest.raises(TypeError, match="w='heavy'"):
        forward(10, 0, 10.5, "heavy", EA)
    with pytest.raises(ValueError, match="span \\(2,\\), height \\(3,\\)"):
        forward(np.ones(2), np.ones(3), 10.5, W, EA)


def test_float32_and_integer_inputs_are_solved_in_float64():
    span32 = np.array([9.0, 12.5], np.float32)
    s32 = inverse(span32, np.array([-5, 4]), 1500, W, EA)
    s64 = inverse(span32.astype(np.float64), np.array([-5.0, 4.0]), 1500.0, W, EA)
    assert s32.unstrained_length.dtype == np.float64
    np.testing.assert_array_equal(s32.unstrained_length, s64.unstrained_length)
