"""The trot's trajectories (paper sec. 3.4): half-ellipse foot arcs and the straight body line.

A foot arc goes from lift-off to touchdown in the vertical plane through both: above the
chord it rises sin(pi u) times the apex height, u = t / T, and along the chord it follows
(1 - cos(pi v)) / 2 with v running from 0 to 1 while u runs over [a, 1 - a]. So it leaves
and lands moving straight up and down, as on an ellipse, has reached its foothold's xy before
the last of its descent (a foot that touches down then is where it was meant to be), and its
apex is raised until the arc clears the terrain under it. The body moves at constant
velocity from one step centre's pose to the next, its orientation about a fixed axis.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from roughdog.robot.transforms import exp_so3, log_so3
from roughdog.terrain import HeightMap

VERTICAL_SHARE = 0.15
_CLEARANCE_SAMPLES = np.linspace(0.2, 0.8, 13)  # u at which the arc's clearance is checked:
# nearer its ends the foot is rising or landing, close to the ground by design


@dataclasses.dataclass(frozen=True, eq=False)
class FootArc:
    """One foot's swing, world frame: from `p0` to `p1` (3,) in `duration` s, apex `height_m`
    above the chord."""

    p0: np.ndarray
    p1: np.ndarray
    duration: float
    height_m: float
    vertical_share: float = VERTICAL_SHARE  # a: the share of the arc at each end spent
    # moving only up (down)

    def _along(self, u: float) -> tuple[float, float]:
        """(share of the chord covered, its rate per unit u) at u."""
        a = self.vertical_share
        v = min(max((u - a) / (1.0 - 2.0 * a), 0.0), 1.0)
        rate = 0.5 * math.pi * math.sin(math.pi * v) / (1.0 - 2.0 * a) if 0 < v < 1 else 0.0
        return 0.5 * (1.0 - math.cos(math.pi * v)), rate

    def position(self, t: float) -> np.ndarray:
        u = min(max(t / self.duration, 0.0), 1.0)
        s, _ = self._along(u)
        p = self.p0 + s * (self.p1 - self.p0)
        p[2] += self.height_m * math.sin(math.pi * u)
        return p

    def velocity(self, t: float) -> np.ndarray:
        if not 0.0 <= t <= self.duration:
            return np.zeros(3)
        u = t / self.duration
        _, rate = self._along(u)
        v = rate / self.duration * (self.p1 - self.p0)
        v[2] += self.height_m * math.pi * math.cos(math.pi * u) / self.duration
        return v


def arc_over(
    course: HeightMap,
    p0: np.ndarray,
    p1: np.ndarray,
    duration_s: float,
    *,
    height_m: float,
    clearance_m: float,
    max_height_m: float,
    foot_radius_m: float,
) -> FootArc:
    """The arc from p0 to p1 (foot centres), its apex at least `height_m` over the chord and
    high enough that the foot's bottom clears the terrain under it by `clearance_m` at every
    sampled point (up to `max_height_m`)."""
    p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
    u = _CLEARANCE_SAMPLES
    v = np.clip((u - VERTICAL_SHARE) / (1.0 - 2.0 * VERTICAL_SHARE), 0.0, 1.0)
    s = 0.5 * (1.0 - np.cos(np.pi * v))
    xy = p0[:2] + s[:, None] * (p1[:2] - p0[:2])
    chord_z = p0[2] + s * (p1[2] - p0[2])
    need = course.height(xy[:, 0], xy[:, 1]) + foot_radius_m + clearance_m - chord_z
    h = max(height_m, float(np.max(need / np.sin(np.pi * u))))
    return FootArc(p0.copy(), p1.copy(), float(duration_s), min(h, max_height_m))


@dataclasses.dataclass(frozen=True, eq=False)
class BodyLine:
    """The body's pose moving at constant rate from (p0, R0) to (p1, R1) over `duration`;
    given a start velocity `v0` (3,), its position instead comes to rest at p1 on a cubic
    that leaves p0 at v0 (a stop from a trot)."""

    p0: np.ndarray
    R0: np.ndarray
    p1: np.ndarray
    R1: np.ndarray
    duration: float
    v0: np.ndarray | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "_axis", log_so3(self.R0.T @ self.R1))

    def pose(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """The pose at t, held at the line's ends."""
        s = min(max(t / self.duration, 0.0), 1.0) if self.duration > 0 else 1.0
        R = self.R0 @ exp_so3(s * self._axis)
        if self.v0 is None:
            return self.p0 + s * (self.p1 - self.p0), R
        # Hermite basis: p0 at rate v0 to p1 at rest.
        h00, h10, h01 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2
        return h00 * self.p0 + h10 * self.duration * self.v0 + h01 * self.p1, R

    def velocity(self) -> np.ndarray:
        """The body's velocity (3,) along the line, m/s (at rest at the end of a stop)."""
        if self.v0 is not None or self.duration <= 0:
            return np.zeros(3)
        return (self.p1 - self.p0) / self.duration


__all__ = ["BodyLine", "FootArc", "arc_over"]
