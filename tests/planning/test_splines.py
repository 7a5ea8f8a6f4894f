"""Cubic-spline algebra: C2 relations, interpolation, scipy's clamped spline, the linear maps."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.interpolate

from roughdog.planning.splines import (
    CubicSpline,
    c2_matrices,
    clamped_velocities,
    knot_acceleration_weights,
    spline_weights,
)


def _random_spline(rng, K=7, n=3, c2=True):
    knots = np.cumsum(np.r_[0.0, rng.uniform(0.05, 0.3, K - 1)])
    x = rng.normal(size=(K, n))
    v0, vT = rng.normal(size=n), rng.normal(size=n)
    v = clamped_velocities(knots, x, v0, vT) if c2 else rng.normal(size=(K, n))
    return CubicSpline(knots, x, v)


def test_clamped_velocities_satisfy_c2_relations():
    s = _random_spline(np.random.default_rng(0))
    H1, H2 = c2_matrices(s.knots)
    np.testing.assert_allclose(H1 @ s.v, H2 @ s.x, atol=1e-10)


def test_c2_at_knots_and_waypoint_interpolation():
    s = _random_spline(np.random.default_rng(1))
    eps = 1e-9
    inner = s.knots[1:-1]
    for f in (s.position, s.velocity, s.acceleration):
        np.testing.assert_allclose(f(inner - eps), f(inner + eps), atol=1e-5)
    np.testing.assert_allclose(s.position(s.knots), s.x, atol=1e-12)
    np.testing.assert_allclose(s.velocity(s.knots), s.v, atol=1e-12)


def test_non_c2_velocities_break_acceleration_continuity():
    s = _random_spline(np.random.default_rng(2), c2=False)
    inner = s.knots[1:-1]
    jump = s.acceleration(inner + 1e-9) - s.acceleration(inner - 1e-9)
    assert np.abs(jump).max() > 1e-3


def test_matches_scipy_clamped_spline():
    rng = np.random.default_rng(3)
    knots = np.cumsum(np.r_[0.0, rng.uniform(0.05, 0.3, 8)])
    x = rng.normal(size=(9, 2))
    ref = scipy.interpolate.CubicSpline(knots, x, bc_type="clamped")
    ours = CubicSpline(knots, x, clamped_velocities(knots, x, np.zeros(2), np.zeros(2)))
    t = np.linspace(knots[0], knots[-1], 301)
    for k, f in enumerate((ours.position, ours.velocity, ours.acceleration)):
        np.testing.assert_allclose(f(t), ref(t, k), atol=1e-9)


@pytest.mark.parametrize("order", [0, 1, 2])
def test_linear_maps_equal_direct_evaluation(order):
    rng = np.random.default_rng(4 + order)
    s = _random_spline(rng, c2=False)
    t = np.r_[rng.uniform(s.knots[0], s.knots[-1], 50), s.knots]
    Wx, Wv = spline_weights(s.knots, t, order)
    direct = (s.position, s.velocity, s.acceleration)[order](t)
    np.testing.assert_allclose(Wx @ s.x + Wv @ s.v, direct, atol=1e-9)


def test_knot_accelerations_are_twice_c():
    s = _random_spline(np.random.default_rng(7))
    Wx, Wv = knot_acceleration_weights(s.knots)
    h = np.diff(s.knots)[:, None]
    c = 3 * (s.x[1:] - s.x[:-1]) / h**2 - (2 * s.v[:-1] + s.v[1:]) / h
    np.testing.assert_allclose((Wx @ s.x + Wv @ s.v)[:-1], 2 * c, atol=1e-9)


def test_clamps_outside_and_shapes():
    s = _random_spline(np.random.default_rng(8), n=2)
    assert s.position(0.3).shape == (2,)
    assert s.position(np.zeros((4, 5))).shape == (4, 5, 2)
    np.testing.assert_allclose(s.position(-1.0), s.x[0])
    np.testing.assert_allclose(s.position(s.knots[-1] + 5.0), s.x[-1])
    assert s.duration == pytest.approx(s.knots[-1] - s.knots[0])
    with pytest.raises(ValueError):
        CubicSpline(np.array([0.0, 0.0]), np.zeros((2, 1)), np.zeros((2, 1)))


@pytest.mark.parametrize("order", [0, 1, 2])
def test_one_time_equals_the_vectorised_evaluation(order):
    """The controller's scalar evaluation (a fast path) agrees with the array one, at the
    knots, between them and clamped outside."""
    s = _random_spline(np.random.default_rng(9))
    ts = np.r_[-0.2, s.knots, np.linspace(s.knots[0], s.knots[-1], 37), s.knots[-1] + 0.3]
    together = s._eval(ts, order)
    one_by_one = np.array([s._eval(float(t), order) for t in ts])
    np.testing.assert_allclose(one_by_one, together, rtol=1e-12, atol=1e-12)
