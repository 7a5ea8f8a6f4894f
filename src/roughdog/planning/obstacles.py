"""The obstacle ahead of the feet, read from the height map: a step up or down, a barrier or
a gap, with its edges on each foot line, so that a maneuver can place its feet by them.

Heights are sampled along the course's direction (start -> goal) on three lines: the body's
centre line and the left and right foot lines. An edge is a change of at least `min_rise_m`
within `edge_run_m`. The first edge ahead decides the kind: a drop of more than a leg's reach
that comes back up is a gap, and so is a trench (a drop whose floor, too short for the
stance, comes back up to about its level within `trench_max_m`); a rise that falls back
within `barrier_max_m` is a barrier; any other rise is a step up, any other drop a step down.
A slanted obstacle's edges differ from line to line; `yaw_rad` is the slant of the near edge
from straight across. An obstacle `spans` the path when every line finds the same kind on one
straight edge, a barrier reaches its full height at once, and the ground past a barrier or a
step's top stays level: a wall, trench or step, not a rock, a row of rocks or a log.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog.terrain.heightmap import HeightMap

KINDS = ("step_up", "step_down", "barrier", "gap")


@dataclasses.dataclass(frozen=True)
class ObstacleConfig:
    min_rise_m: float = 0.05  # an edge: the ground changes this much ...
    edge_run_m: float = 0.03  # ... within this distance along the line
    barrier_max_m: float = 0.15  # a rise that falls back within this is a barrier
    gap_depth_m: float = 0.1  # a drop this deep that comes back up is a gap
    gap_max_m: float = 0.35  # ... if it comes back up within this
    trench_max_m: float = 0.15  # a shallower drop (an edge's) that comes back up to its level
    # within this is a gap too: its floor is too short for the stance, so the feet cross it
    lines_m: tuple[float, ...] = (0.0, 0.074, -0.074)  # centre, left, right (lateral, m)
    settle_m: float = 0.04  # the far side's level is read this far past its edge
    straight_m: float = 0.015  # spans: the centre's near edge this near the sides' mean,
    level_m: float = 0.015  # the ground past a barrier or a step's top level within this ...
    tread_m: float = 0.12  # ... for this far past `settle_m`


@dataclasses.dataclass(frozen=True, eq=False)
class Obstacle:
    """The first obstacle ahead. Distances `s` run along the course direction from the point
    the search started at; the per-line arrays follow `ObstacleConfig.lines_m`."""

    kind: str  # one of KINDS
    near_s_m: np.ndarray  # (L,) the near edge on each line
    far_s_m: np.ndarray  # (L,) the far edge (a barrier's or gap's; a step's = its near edge)
    near_z_m: float  # the ground before the near edge (centre line)
    far_z_m: float  # the ground after the obstacle
    top_z_m: float  # a barrier's top (else the higher of near and far)
    origin_xy: np.ndarray  # (2,) where s = 0
    direction: np.ndarray  # (2,) unit, the direction s runs in
    lines_m: tuple[float, ...]
    spans: bool  # across the path on every line (module docstring)

    @property
    def rise_m(self) -> float:
        """Far side minus near side."""
        return self.far_z_m - self.near_z_m

    @property
    def width_m(self) -> float:
        """Along the course, from near to far edge (narrowest line; 0 for a step)."""
        return float(np.min(self.far_s_m - self.near_s_m))

    @property
    def yaw_rad(self) -> float:
        """The near edge's slant from straight across (positive: the left side farther)."""
        left, right = self.near_s_m[1], self.near_s_m[2]
        span = self.lines_m[1] - self.lines_m[2]
        return float(np.arctan2(left - right, span))

    def near_s_at(self, lateral_m) -> np.ndarray:
        """The near edge's distance at lateral offsets (left positive), by its slant."""
        return self.near_s_m[0] + np.tan(self.yaw_rad) * np.asarray(lateral_m, dtype=float)

    def far_s_at(self, lateral_m) -> np.ndarray:
        left, right = self.far_s_m[1], self.far_s_m[2]
        slope = (left - right) / (self.lines_m[1] - self.lines_m[2])
        return self.far_s_m[0] + slope * np.asarray(lateral_m, dtype=float)

    def frame(self, p_xy) -> tuple[np.ndarray, np.ndarray]:
        """Points (..., 2) in W as (s along the course from the origin, lateral left)."""
        d = np.asarray(p_xy, dtype=float) - self.origin_xy
        n = np.array([-self.direction[1], self.direction[0]])
        return d @ self.direction, d @ n

    def point(self, s_m, lateral_m) -> np.ndarray:
        """(..., 2) W points at distance `s_m` and lateral offset `lateral_m`."""
        n = np.array([-self.direction[1], self.direction[0]])
        s, y = np.broadcast_arrays(np.asarray(s_m, float), np.asarray(lateral_m, float))
        return self.origin_xy + s[..., None] * self.direction + y[..., None] * n

    def describe(self) -> str:
        what = self.kind.replace("_", " ")
        at = self.point(self.near_s_m[0], 0.0)
        size = (
            f"{100 * abs(self.rise_m):.1f} cm"
            if self.kind.startswith("step")
            else f"{100 * self.width_m:.1f} cm wide, "
            + (
                f"{100 * (self.top_z_m - self.near_z_m):.1f} cm high"
                if self.kind == "barrier"
                else f"far side {100 * self.rise_m:+.1f} cm"
            )
        )
        return f"a {what} ({size}) at x = {at[0]:.2f} m"


def _line_edges(h: np.ndarray, ds: float, c: ObstacleConfig):
    """The first obstacle on one line's height profile: (kind, i_near, i_far) or None."""
    n = max(1, int(round(c.edge_run_m / ds)))
    change = h[n:] - h[:-n]
    hits = np.flatnonzero(np.abs(change) >= c.min_rise_m)
    if hits.size == 0:
        return None
    i = int(hits[0])
    level = h[i]
    # The edge itself: the first sample past the change's first half.
    i_edge = i + int(np.argmax(np.abs(h[i : i + n + 1] - level) >= 0.5 * c.min_rise_m))
    after = h[i_edge:]
    if change[i] < 0:
        deep = np.flatnonzero(after[: int(c.gap_max_m / ds)] < level - c.gap_depth_m)
        if deep.size:
            back = np.flatnonzero(after[deep[0] :] > level - c.gap_depth_m)
            if back.size and (deep[0] + back[0]) * ds <= c.gap_max_m:
                return "gap", i_edge, i_edge + int(deep[0] + back[0])
        back = np.flatnonzero(after[: int(c.trench_max_m / ds)] > level - 0.5 * c.min_rise_m)
        if back.size:  # a trench
            return "gap", i_edge, i_edge + int(back[0])
        return "step_down", i_edge, i_edge
    down = np.flatnonzero(after < level + 0.5 * c.min_rise_m)
    if down.size and down[0] * ds <= c.barrier_max_m:
        return "barrier", i_edge, i_edge + int(down[0])
    return "step_up", i_edge, i_edge


def _spans(kind, found, near, i_near: int, near_z: float, top: float, ds, c) -> bool:
    """Every line found `kind`, the near edges lie on one straight line, a barrier reaches
    90 % of its height within half an edge run (a wall, not a log's round flank), and the
    ground past a barrier, a step's top or a trench, from `settle_m` on, stays within
    `level_m` for `tread_m` on every line (a floor or a tread, not rocks or a log)."""
    if not all(edges is not None and edges[0] == kind for edges, _ in found):
        return False
    if abs(near[0] - np.mean(near[1:])) > c.straight_m:
        return False
    if kind == "barrier":
        h0, n = found[0][1], max(1, int(round(0.5 * c.edge_run_m / ds)))
        if float(np.max(h0[i_near : i_near + n + 1])) < near_z + 0.9 * (top - near_z):
            return False
    trench = kind == "gap" and all(
        float(np.min(h[edges[1] : edges[2] + 1])) > near_z - c.gap_depth_m for edges, h in found
    )
    if kind in ("barrier", "step_up") or trench:
        skip, tread = int(round(c.settle_m / ds)), int(round(c.tread_m / ds))
        beyond = [h[min(edges[2] + skip, h.size - 1) :][:tread] for edges, h in found]
        return all(float(np.ptp(b)) <= c.level_m for b in beyond)
    return True


def find_obstacle(
    course: HeightMap,
    from_xy,
    *,
    look_m: float = 0.6,
    config: ObstacleConfig = ObstacleConfig(),
    direction=None,
) -> Obstacle | None:
    """The first obstacle within `look_m` ahead of `from_xy` along the course (or along the
    unit `direction` (2,), W), or None."""
    ds = course.resolution
    s = np.arange(0.0, look_m + config.barrier_max_m + config.settle_m, ds)
    origin = np.asarray(from_xy, dtype=float)
    direction = course.direction if direction is None else np.asarray(direction, dtype=float)
    normal = np.array([-direction[1], direction[0]])
    found = []
    for off in config.lines_m:
        xy = origin + s[:, None] * direction + off * normal
        h = np.asarray(course.height(xy[:, 0], xy[:, 1]), dtype=float)
        found.append((_line_edges(h, ds, config), h))
    (centre, h0) = found[0]
    if centre is None or s[centre[1]] > look_m:
        return None
    kind = centre[0]
    near, far = [], []
    for edges, _ in found:
        if edges is None or edges[0] != kind:
            edges = centre
        near.append(s[edges[1]])
        far.append(s[edges[2]])
    i_near, i_far = centre[1], centre[2]
    settle = int(round(config.settle_m / ds))
    near_z = float(h0[max(i_near - settle, 0)])
    far_z = float(h0[min(i_far + settle, h0.size - 1)])
    top = float(np.max(h0[i_near : i_far + 1])) if kind == "barrier" else max(near_z, far_z)
    return Obstacle(
        kind,
        np.array(near),
        np.array(far),
        near_z,
        far_z,
        top,
        origin,
        np.asarray(direction, dtype=float),
        tuple(config.lines_m),
        _spans(kind, found, near, i_near, near_z, top, ds, config),
    )


def obstacle_ahead(
    course: HeightMap, from_xy, kind: str, *, max_ahead_m: float, look_m: float = 0.6
) -> Obstacle | str:
    """The first obstacle within `look_m` of `from_xy` if it is a `kind` whose near edge lies
    within `max_ahead_m`; else why not (a maneuver's refusal)."""
    ob = find_obstacle(course, from_xy, look_m=look_m)
    if ob is None:
        return "no obstacle ahead"
    what = kind.replace("_", " ")
    if ob.kind != kind:
        return f"the obstacle ahead is {ob.describe()}, not a {what}"
    ahead_m = float(np.min(ob.near_s_m))
    if ahead_m > max_ahead_m:
        return f"the {what} is {ahead_m:.2f} m ahead, more than {max_ahead_m} m"
    return ob


def squared(
    course: HeightMap, ob: Obstacle, *, look_m: float = 0.6, passes: int = 2
) -> Obstacle | None:
    """The same obstacle read across its near edge: searched from `ob`'s origin along the
    edge's normal (`ob.direction` turned by `-ob.yaw_rad`), so that its edges lie square to
    the new direction (yaw about 0; a second pass takes out what the cells' size left of the
    first's); None if a search finds another kind there."""
    kind = ob.kind
    for _ in range(passes):
        c, s = np.cos(-ob.yaw_rad), np.sin(-ob.yaw_rad)
        d = np.array(
            [c * ob.direction[0] - s * ob.direction[1], s * ob.direction[0] + c * ob.direction[1]]
        )
        ob = find_obstacle(course, ob.origin_xy, look_m=look_m, direction=d)
        if ob is None or ob.kind != kind:
            return None
    return ob


def start_before(course: HeightMap, *, feet_clear_m: float = 0.04, home_x_m: float = 0.0667):
    """The course with its start moved up to its first obstacle: the home stance's front
    feet `feet_clear_m` short of the obstacle's nearest edge (for trying a maneuver alone)."""
    found = find_obstacle(course, course.start[:2], look_m=5.0)
    if found is None:
        return course
    s_edge = float(np.min(found.near_s_m)) - feet_clear_m - home_x_m
    x, y = found.point(s_edge, 0.0)
    return dataclasses.replace(course, start=np.array([x, y, course.start[2]]))


__all__ = [
    "KINDS",
    "Obstacle",
    "ObstacleConfig",
    "find_obstacle",
    "obstacle_ahead",
    "squared",
    "start_before",
]
