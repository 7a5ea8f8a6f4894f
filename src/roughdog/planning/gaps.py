"""Gaps across a route: bands of ground out of the legs' reach, found from the height map.

A foot cannot stand where the ground lies more than a leg's reach below the ground on both
sides of it (a trench, a gap between two boards). Along each foot line (the route offset to
the left and right feet) such points form runs; a run's length along the route is the gap a
foot must step over. A gap wider than the walk's longest step is found here, before the walk
reaches it, so that the walk stops short of it and reports it as needing a maneuver.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy import ndimage

from roughdog.planning.route import Route
from roughdog.terrain.heightmap import HeightMap


@dataclasses.dataclass(frozen=True)
class GapConfig:
    reach_m: float = 0.1  # ground this far below the ground on both sides is out of reach
    side_window_m: float = 0.25  # ... the ground within this distance before and after
    foot_lines_m: tuple[float, ...] = (-0.074, 0.0, 0.074)  # lateral offsets of the lines


@dataclasses.dataclass(frozen=True)
class Gap:
    """A band out of reach across the route: where it starts along it and how wide it is
    (the narrowest of the foot lines' runs), and where its near edge is."""

    s_m: float  # route distance of the near edge (the earliest foot line's)
    width_m: float
    near_xy: np.ndarray  # (2,) on the route

    def describe(self) -> str:
        return (
            f"a {100 * self.width_m:.1f} cm gap at x = {self.near_xy[0]:.2f} m, "
            f"y = {self.near_xy[1]:.2f} m"
        )


def find_gaps(course: HeightMap, route: Route, config: GapConfig = GapConfig()) -> list[Gap]:
    """The gaps across `route`, in order along it."""
    ds = course.resolution
    s = np.arange(0.0, route.length_m, ds)
    if s.size < 3:
        return []
    pts = np.array([route.point_at(v) for v in s])
    yaw = np.array([route.heading_at(v) for v in s])
    normal = np.column_stack([-np.sin(yaw), np.cos(yaw)])
    win = max(1, int(round(config.side_window_m / ds)))
    runs_per_line = []
    for off in config.foot_lines_m:
        xy = pts + off * normal
        h = np.asarray(course.height(xy[:, 0], xy[:, 1]), dtype=float)
        before = ndimage.maximum_filter1d(h, size=win, origin=(win - 1) // 2, mode="nearest")
        after = ndimage.maximum_filter1d(h, size=win, origin=-(win // 2), mode="nearest")
        hole = h < np.minimum(before, after) - config.reach_m
        labels, n = ndimage.label(hole)
        runs_per_line.append(
            [(s[labels == k][0], s[labels == k][-1] + ds) for k in range(1, n + 1)]
        )
    gaps = []
    for s0, s1 in runs_per_line[0]:
        # The same band on every line: a run on each overlapping this one's reach.
        matched = [(s0, s1)]
        for runs in runs_per_line[1:]:
            near = [r for r in runs if r[0] < s1 + 0.2 and r[1] > s0 - 0.2]
            if not near:
                break
            matched.append(min(near, key=lambda r: abs(r[0] - s0)))
        else:
            start = min(r[0] for r in matched)
            width = min(r[1] - r[0] for r in matched)
            gaps.append(Gap(float(start), float(width), route.point_at(start)))
    return gaps


def gap_within(gaps: list[Gap], route: Route, centre_xy: np.ndarray, reach_m: float) -> Gap | None:
    """The first of `gaps` not already behind the feet's centre, if its near edge lies within
    `reach_m` of that centre along the route."""
    s_c, _ = route.nearest(centre_xy)
    for gap in gaps:
        if gap.s_m > s_c - 0.1:  # not one already behind
            return gap if s_c + reach_m >= gap.s_m else None
    return None


__all__ = ["Gap", "GapConfig", "find_gaps", "gap_within"]
