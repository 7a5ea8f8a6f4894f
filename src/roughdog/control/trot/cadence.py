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
from roughdog.planning.gait_model import ground_squares, square_planes
from roughdog.planning.route import Route
from roughdog.terrain import HeightMap


@dataclasses.dataclass(frozen=True)
class Cadence:
    """One pair step's length and pace."""

    d_body_m: float  # target centre this far ahead along the route
    step_s: float  # the pair step's duration
    swing_s: float  # ... of which the pair is in the air
    roughness_m: float  # what they were chosen from
    side_slope: float = 0.0  # rise per metre across the route under the feet


def ground_ahead(
    course: HeightMap,
    route: Route,
    stance_W: np.ndarray,
    home_B_xy: np.ndarray,
    ahead_m: float,
) -> tuple[float, float]:
    """(roughness m, side slope) of the ground under the footholds (4, 3) and the home spots
    (offsets `home_B_xy` (4, 2)) of the next two pair steps (`planning.gait_model`): the
    largest peak-to-peak departure of a 4 cm square's terrain from that square's own best
    plane (a twisted blend or the crease of a V-ditch between the feet is not rough, a rock
    edge under a foot is), and the mean rise across the route per metre of the squares'
    planes."""
    _, z, yaw = ground_squares(course, route, stance_W, home_B_xy, ahead_m)
    coef, departures = square_planes(z)
    side = np.array([-np.sin(yaw), np.cos(yaw)])
    return float(np.ptp(departures, axis=1).max()), float(np.mean(np.abs(side @ coef[1:])))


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
