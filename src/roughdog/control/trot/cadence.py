"""Step length and pace from the ground ahead (simple rules, paper sec. 3.4 leaves them open).

The ground's roughness ahead is the largest spread of the terrain about a least-squares plane
fitted to each of small squares round the present footholds and the home spots of the next two
pair steps: a uniform slope, a side slope, the walls of a V-ditch and the twisted blends at a
board's ends count as smooth (one plane over all the squares read those blends as rough and
slowed the trot there), rocks and edges under a foot as rough. Rough ground gets a shorter,
slower step and arcs raised over it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog.control.trot.config import TrotConfig
from roughdog.planning.route import Route
from roughdog.terrain import HeightMap

_SQUARE = np.stack(np.meshgrid(np.linspace(-0.02, 0.02, 5), np.linspace(-0.02, 0.02, 5)), -1)
_SQUARE = _SQUARE.reshape(-1, 2)  # offsets (25, 2) of a 4 cm square's samples


@dataclasses.dataclass(frozen=True)
class Cadence:
    """One pair step's length and pace."""

    d_body_m: float  # target centre this far ahead along the route
    step_s: float  # the pair step's duration
    swing_s: float  # ... of which the pair is in the air
    roughness_m: float  # what they were chosen from
    side_slope: float = 0.0  # rise per metre across the route under the feet


def _spots(
    route: Route, stance_W: np.ndarray, home_B_xy: np.ndarray, ahead_m: float
) -> tuple[np.ndarray, float]:
    """The centres (12, 2) of the squares (the footholds, then the home spots about the
    centres `ahead_m` and twice that along the route) and the route's heading there."""
    centre = stance_W[:, :2].mean(axis=0)
    s0, _ = route.nearest(centre)
    spots = [stance_W[:, :2]]
    for k in (1, 2):
        c, s = route.point_at(s0 + k * ahead_m), s0 + k * ahead_m
        yaw = route.heading_at(s)
        R2 = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
        spots.append(c + home_B_xy @ R2.T)
    return np.vstack(spots), route.heading_at(s0)


def ground_ahead(
    course: HeightMap,
    route: Route,
    stance_W: np.ndarray,
    home_B_xy: np.ndarray,
    ahead_m: float,
) -> tuple[float, float]:
    """(roughness m, side slope) of the ground under the footholds (4, 3) and the home spots
    (offsets `home_B_xy` (4, 2)) of the next two pair steps: the largest peak-to-peak
    departure of a square's terrain from that square's own best plane (a twisted blend or
    the crease of a V-ditch between the feet is not rough, a rock edge under a foot is), and
    the mean rise across the route per metre of the squares' planes."""
    spots, yaw = _spots(route, stance_W, home_B_xy, ahead_m)
    xy = spots[:, None, :] + _SQUARE[None]  # (12, 25, 2)
    z = course.height(xy[..., 0].ravel(), xy[..., 1].ravel()).reshape(xy.shape[:2])
    A = np.column_stack([np.ones(len(_SQUARE)), _SQUARE])  # (25, 3), the same for each square
    coef, *_ = np.linalg.lstsq(A, z.T, rcond=None)  # (3, 12)
    rough = float(np.max(np.ptp(z.T - A @ coef, axis=0)))
    side = np.array([-np.sin(yaw), np.cos(yaw)])
    return rough, float(np.mean(np.abs(side @ coef[1:])))


def roughness_m(
    course: HeightMap,
    route: Route,
    stance_W: np.ndarray,
    home_B_xy: np.ndarray,
    ahead_m: float,
) -> float:
    """The roughness (m) of `ground_ahead`."""
    return ground_ahead(course, route, stance_W, home_B_xy, ahead_m)[0]


def choose(
    config: TrotConfig, roughness: float, ramp: float = 1.0, side_slope: float = 0.0
) -> Cadence:
    """The cadence for ground of this roughness (`side_slope` recorded with it); `ramp` in
    (0, 1] shortens the step (the first steps from a stand)."""
    c = config
    w = float(
        np.clip((roughness - c.smooth_height_m) / (c.rough_height_m - c.smooth_height_m), 0, 1)
    )
    d = (1.0 - w) * c.d_body_m + w * c.d_body_rough_m
    step = (1.0 - w) * c.step_s + w * c.step_rough_s
    return Cadence(d * ramp, step, step * c.swing_fraction, roughness, side_slope)


def limited(config: TrotConfig, cadence: Cadence, previous: Cadence | None) -> Cadence:
    """`cadence` changed from `previous` by at most `max_d_change_m` in step length and
    `max_step_change_s` in duration: a sudden slow-down of the body's line, with nothing fed
    back, pitches the body forward over its front feet."""
    if previous is None:
        return cadence
    c = config
    d = float(
        np.clip(
            cadence.d_body_m,
            previous.d_body_m - c.max_d_change_m,
            previous.d_body_m + c.max_d_change_m,
        )
    )
    step = float(
        np.clip(
            cadence.step_s,
            previous.step_s - c.max_step_change_s,
            previous.step_s + c.max_step_change_s,
        )
    )
    return dataclasses.replace(cadence, d_body_m=d, step_s=step, swing_s=step * c.swing_fraction)


__all__ = ["Cadence", "choose", "ground_ahead", "limited", "roughness_m"]
