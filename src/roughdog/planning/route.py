"""Route: the body centre's path over the course, a polyline of xy waypoints (paper sec. 3.1).

The footstep planner only asks a route for "the point d ahead of p" and the heading there, so
any route planner (a straight line here; value iteration later) hides behind this interface.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog import RoughdogError
from roughdog.terrain.heightmap import HeightMap

_MIN_SEGMENT_M = 1e-9


@dataclasses.dataclass(frozen=True, eq=False)
class Route:
    """A polyline of body xy waypoints (K, 2) in W with the arc length at each (K,), m.

    `heading_rad`, when set, is the body yaw all along (the body sidesteps along the route
    instead of turning to follow it); otherwise the yaw is the polyline's direction."""

    waypoints_xy: np.ndarray
    heading_rad: float | None = None
    s_m: np.ndarray = dataclasses.field(init=False)

    def __post_init__(self) -> None:
        p = np.asarray(self.waypoints_xy, dtype=float)
        if p.ndim != 2 or p.shape[1] != 2 or not np.all(np.isfinite(p)):
            raise RoughdogError(f"waypoints_xy: expected finite (K, 2), got shape {p.shape}")
        keep = np.r_[True, np.linalg.norm(np.diff(p, axis=0), axis=1) > _MIN_SEGMENT_M]
        p = p[keep]
        if len(p) < 2:
            raise RoughdogError("waypoints_xy: needs at least two distinct points")
        s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))]
        for arr in (p, s):
            arr.setflags(write=False)
        object.__setattr__(self, "waypoints_xy", p)
        object.__setattr__(self, "s_m", s)
        seg = np.diff(s)  # per segment: start, direction over squared length, length
        object.__setattr__(self, "_seg", (p[:-1], np.diff(p, axis=0), seg * seg, seg))

    @classmethod
    def straight(cls, course: HeightMap, *, past_goal_m: float = 0.25) -> Route:
        """Start -> goal, extended `past_goal_m` beyond the goal line so walking doesn't stall."""
        start = np.asarray(course.start[:2], dtype=float)
        end = np.asarray(course.goal, dtype=float) + past_goal_m * course.direction
        return cls(np.stack([start, end]))

    @property
    def length_m(self) -> float:
        return float(self.s_m[-1])

    def point_at(self, s_m: float) -> np.ndarray:
        """The point (2,) at arc length s (clamped to [0, length])."""
        s = float(np.clip(s_m, 0.0, self.length_m))
        k = self._segment(s)
        t = (s - self.s_m[k]) / (self.s_m[k + 1] - self.s_m[k])
        return self.waypoints_xy[k] + t * (self.waypoints_xy[k + 1] - self.waypoints_xy[k])

    def heading_at(self, s_m: float) -> float:
        """Yaw (rad) of the body at arc length s: the route's direction, or `heading_rad`."""
        if self.heading_rad is not None:
            return float(self.heading_rad)
        k = self._segment(float(np.clip(s_m, 0.0, self.length_m)))
        d = self.waypoints_xy[k + 1] - self.waypoints_xy[k]
        return float(np.arctan2(d[1], d[0]))

    def nearest(self, p_xy: np.ndarray) -> tuple[float, np.ndarray]:
        """(s_m, point (2,)) of the route point nearest to p (first one on ties)."""
        p = np.asarray(p_xy, dtype=float)[:2]
        a, ab, seg_sq, seg_len = self._seg
        d = p - a
        t = np.clip((d[:, 0] * ab[:, 0] + d[:, 1] * ab[:, 1]) / seg_sq, 0.0, 1.0)
        ex, ey = d[:, 0] - t * ab[:, 0], d[:, 1] - t * ab[:, 1]
        k = int(np.argmin(ex * ex + ey * ey))
        return float(self.s_m[k] + t[k] * seg_len[k]), a[k] + t[k] * ab[k]

    def point_ahead(self, p_xy: np.ndarray, d_m: float) -> np.ndarray:
        """The point (2,) `d_m` further along the route than p's projection (clamped at the end)."""
        s, _ = self.nearest(p_xy)
        return self.point_at(s + d_m)

    def _segment(self, s: float) -> int:
        return int(np.clip(np.searchsorted(self.s_m, s, side="right") - 1, 0, len(self.s_m) - 2))


__all__ = ["Route"]
