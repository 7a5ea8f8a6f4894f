"""Cubic-spline algebra, linear in the waypoints (paper sec. 5.1).

A spline has knot times t_0..t_{K-1} (h_i = t_{i+1} - t_i), positions x (K, n) and velocities
v (K, n). Segment i is the cubic Hermite interpolant of (x_i, v_i) -> (x_{i+1}, v_{i+1}):
  a_i = x_i, b_i = v_i, c_i = 3(x_{i+1} - x_i)/h_i^2 - (2 v_i + v_{i+1})/h_i,
  d_i = 2(x_i - x_{i+1})/h_i^3 + (v_i + v_{i+1})/h_i^2.
Position, velocity and acceleration at any time are therefore linear in (x, v):
p(t) = Wx(t) x + Wv(t) v with K-length weight rows, which the motion QPs stack into sparse
constraint matrices. C2 continuity at the interior knots is H1 v = H2 x (tridiagonal).
Outside [t_0, t_{K-1}] every evaluation uses the clamped time (position held at the ends).
"""

from __future__ import annotations

import bisect
import dataclasses

import numpy as np
from scipy.linalg import solve_banded


def _segments(knots: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(segment index, local time s, segment length h) for times t, clamped to the knots."""
    t = np.clip(t, knots[0], knots[-1])
    i = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, len(knots) - 2)
    return i, t - knots[i], knots[i + 1] - knots[i]


def _hermite(x0, x1, v0, v1, s, h, h2, h3, order: int):
    """The cubic through (x0, v0) and (x1, v1) over a segment of length h (h2 = h^2,
    h3 = h^3), or its first or second derivative, at local time s."""
    c = 3 * (x1 - x0) / h2 - (2 * v0 + v1) / h
    d = 2 * (x0 - x1) / h3 + (v0 + v1) / h2
    if order == 0:
        return x0 + s * (v0 + s * (c + s * d))
    if order == 1:
        return v0 + s * (2 * c + 3 * s * d)
    return 2 * c + 6 * s * d


def spline_weights(
    knots: np.ndarray, t: np.ndarray | float, order: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """Weights (Wx, Wv), each (M, K), with d^order p / dt^order (t_m) = Wx[m] x + Wv[m] v."""
    knots = np.asarray(knots, dtype=float)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    i, s, h = _segments(knots, t)
    u = s / h
    if order == 0:  # Hermite basis h00, h10, h01, h11
        w = (
            1 - 3 * u**2 + 2 * u**3,
            h * (u - 2 * u**2 + u**3),
            3 * u**2 - 2 * u**3,
            h * (u**3 - u**2),
        )
    elif order == 1:
        w = ((6 * u**2 - 6 * u) / h, 1 - 4 * u + 3 * u**2, (6 * u - 6 * u**2) / h, 3 * u**2 - 2 * u)
    elif order == 2:
        w = ((12 * u - 6) / h**2, (6 * u - 4) / h, (6 - 12 * u) / h**2, (6 * u - 2) / h)
    else:
        raise ValueError(f"order: expected 0, 1 or 2, got {order!r}")
    rows = np.arange(len(t))
    Wx = np.zeros((len(t), len(knots)))
    Wv = np.zeros((len(t), len(knots)))
    Wx[rows, i], Wv[rows, i], Wx[rows, i + 1], Wv[rows, i + 1] = w
    return Wx, Wv


def knot_acceleration_weights(knots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(Wx, Wv), each (K, K): acceleration at every knot, 2 c_i (the last from its segment end)."""
    return spline_weights(knots, np.asarray(knots, dtype=float), order=2)


def c2_matrices(knots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(H1, H2), each (K-2, K): the C2 conditions at the interior knots are H1 v = H2 x."""
    h = np.diff(np.asarray(knots, dtype=float))
    K = len(h) + 1
    r = np.arange(K - 2)
    hp, hn = h[:-1], h[1:]  # h_{i-1}, h_i for interior knot i = r + 1
    H1 = np.zeros((K - 2, K))
    H2 = np.zeros((K - 2, K))
    H1[r, r], H1[r, r + 1], H1[r, r + 2] = hn, 2 * (hp + hn), hp
    H2[r, r], H2[r, r + 1], H2[r, r + 2] = -3 * hn / hp, 3 * (hn / hp - hp / hn), 3 * hp / hn
    return H1, H2


def clamped_velocities(
    knots: np.ndarray, x: np.ndarray, v0: np.ndarray, vT: np.ndarray
) -> np.ndarray:
    """Knot velocities (K, n) of the C2 spline through x (K, n) with end velocities v0, vT."""
    x = np.asarray(x, dtype=float).reshape(len(knots), -1)
    H1, H2 = c2_matrices(knots)
    v = np.zeros_like(x)
    v[0], v[-1] = v0, vT
    if len(knots) > 2:
        rhs = H2 @ x - np.outer(H1[:, 0], v[0]) - np.outer(H1[:, -1], v[-1])
        inner = H1[:, 1:-1]
        ab = np.zeros((3, len(inner)))
        ab[0, 1:] = np.diag(inner, 1)
        ab[1] = np.diag(inner)
        ab[2, :-1] = np.diag(inner, -1)
        v[1:-1] = solve_banded((1, 1), ab, rhs)
    return v


@dataclasses.dataclass(frozen=True, eq=False)
class CubicSpline:
    """Piecewise-cubic Hermite trajectory: knots (K,) s, x (K, n), v (K, n); C2 when the
    velocities satisfy H1 v = H2 x. Evaluations are vectorised over t and clamp t to the knots."""

    knots: np.ndarray
    x: np.ndarray
    v: np.ndarray

    def __post_init__(self) -> None:
        knots = np.array(self.knots, dtype=float)
        x = np.array(self.x, dtype=float).reshape(len(knots), -1)
        v = np.array(self.v, dtype=float).reshape(x.shape)
        if len(knots) < 2 or np.any(np.diff(knots) <= 0):
            raise ValueError("CubicSpline: need >= 2 strictly increasing knots")
        for name, arr in (("knots", knots), ("x", x), ("v", v)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def duration(self) -> float:
        return float(self.knots[-1] - self.knots[0])

    def _eval(self, t: np.ndarray | float, order: int) -> np.ndarray:
        if isinstance(t, (float, int)):  # the controller's one time a tick: no array set-up
            return self._eval_scalar(float(t), order)
        t_arr = np.asarray(t, dtype=float)
        i, s, h = _segments(self.knots, t_arr.reshape(-1))
        out = _hermite(
            self.x[i],
            self.x[i + 1],
            self.v[i],
            self.v[i + 1],
            s[:, None],
            h[:, None],
            h[:, None] ** 2,
            h[:, None] ** 3,
            order,
        )
        return out.reshape(t_arr.shape + (self.x.shape[1],))

    def _eval_scalar(self, t: float, order: int) -> np.ndarray:
        """`_eval` at one time (equal to it up to rounding)."""
        knots = self.knots
        t = min(max(t, knots[0]), knots[-1])
        i = min(max(bisect.bisect_right(knots, t) - 1, 0), len(knots) - 2)
        s, h = t - knots[i], knots[i + 1] - knots[i]
        h2 = h * h
        return _hermite(self.x[i], self.x[i + 1], self.v[i], self.v[i + 1], s, h, h2, h2 * h, order)

    def position(self, t: np.ndarray | float) -> np.ndarray:
        """Position at t: shape (n,) for scalar t, (..., n) for an array."""
        return self._eval(t, 0)

    def velocity(self, t: np.ndarray | float) -> np.ndarray:
        return self._eval(t, 1)

    def acceleration(self, t: np.ndarray | float) -> np.ndarray:
        return self._eval(t, 2)


__all__ = [
    "CubicSpline",
    "c2_matrices",
    "clamped_velocities",
    "knot_acceleration_weights",
    "spline_weights",
]
