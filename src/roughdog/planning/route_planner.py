"""Route planner (paper sec. 3.1): values over the body cost map once, greedy descents after.

`RoutePlanner(course, weights)` builds the body cost map (`route_costs`) and solves the values
to the goal line once, before execution. `route_from(p)` is the greedy descent from any body
position, smoothed into a `Route` for the footstep planner; replanning after a drift is just
another descent on the stored values.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy import ndimage

from roughdog import RoughdogError
from roughdog.planning.footstep_cost import CostWeights
from roughdog.planning.route import Route
from roughdog.planning.route_costs import (
    COST_FLOOR,
    LATERAL_COST,
    ROUTE_RADIUS_M,
    RouteFeatures,
    route_features,
)
from roughdog.planning.value_function import ValueFunction, ValueStatus, solve_values
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.terrain.heightmap import HeightMap


@dataclasses.dataclass(frozen=True)
class RouteConfig:
    radius_m: float = ROUTE_RADIUS_M  # footstep features averaged this close to a foot spot
    cost_floor: float = COST_FLOOR  # cell costs (per m) are clipped below at this
    lateral_cost: float = LATERAL_COST  # a metre sideways costs this many of average ground
    smooth_m: float = 0.05  # Gaussian smoothing (sigma) of the descent: the 8-connected grid's
    # corners and jogs would otherwise turn the body by up to 45 degrees in one step
    past_goal_m: float = 0.25  # the route runs on past the goal line so walking doesn't stall
    replan_drift_m: float = 0.04  # the walker descends anew when its centre is this far off
    # The body keeps facing down the course and sidesteps along the route. Turning with it
    # would yaw the body by up to 45 degrees where the route bends round rough patches, which
    # the static walk's single-step stance changes do not survive.
    hold_heading: bool = True


class RoutePlanner:
    """The value function of one course under one weight vector."""

    def __init__(
        self,
        course: HeightMap,
        weights: CostWeights = CostWeights(),
        *,
        config: RouteConfig = RouteConfig(),
        features: RouteFeatures | None = None,
        params: LittleDogParams = LITTLEDOG,
    ):
        self.course, self.weights, self.config = course, weights, config
        self.features = features or route_features(course, radius_m=config.radius_m, params=params)
        self.cost = self.features.cost_map(weights, floor=config.cost_floor)
        goal = self.goal_cells()
        self.values: ValueFunction = solve_values(
            self.cost,
            goal,
            self.features.resolution,
            self.features.step_extra(weights, config.lateral_cost),
        )
        if self.values.status is not ValueStatus.OK:
            raise RoughdogError(
                f"route: no valid body position on or past the goal line of course {course.name!r}"
            )

    def goal_cells(self) -> np.ndarray:
        """Valid cells on or past the goal line (ny, nx)."""
        f = self.features
        j, i = np.indices(f.shape)
        return self.course.crossed_goal(f.centre_of(j, i)) & f.valid

    @property
    def solve_time_s(self) -> float:
        return self.values.solve_time_s

    def value_at(self, p_xy: np.ndarray) -> float:
        """V at the cell nearest to a body position (inf if unreachable or off the map)."""
        j, i = self.features.cell_of(np.asarray(p_xy, dtype=float)[:2])
        ny, nx = self.features.shape
        return float(self.values.values[j, i]) if 0 <= j < ny and 0 <= i < nx else np.inf

    def cells_from(self, p_xy: np.ndarray) -> np.ndarray:
        """World xy (K, 2) of the greedy descent's cell centres from the cell nearest to p."""
        j, i = self.features.cell_of(np.asarray(p_xy, dtype=float)[:2])
        cells = self.values.descend(int(j), int(i))
        if cells is None:
            x, y = np.asarray(p_xy, dtype=float)[:2]
            raise RoughdogError(
                f"route: the goal cannot be reached from ({x:.3f}, {y:.3f}) m "
                f"on course {self.course.name!r}"
            )
        return self.features.centre_of(cells[:, 0], cells[:, 1])

    def replanned(self, route: Route, stance_W: np.ndarray) -> Route | None:
        """A new descent from the feet's centre where it has drifted more than
        `replan_drift_m` off `route`; None while it is on it."""
        centre = stance_W[:, :2].mean(axis=0)
        _, nearest = route.nearest(centre)
        if np.linalg.norm(centre - nearest) > self.config.replan_drift_m:
            return self.route_from(centre)
        return None

    def route_from(self, p_xy: np.ndarray) -> Route:
        """The route from body position p: the descent, rounded, run on past the goal. The
        rounding is halved until it no longer cuts through a cell of infinite cost."""
        p = np.asarray(p_xy, dtype=float)[:2]
        cells = np.vstack([p, self.cells_from(p)[1:]])
        sigma = self.config.smooth_m / self.features.resolution
        pts = cells
        while sigma >= 0.5 and len(cells) > 2:
            pts = self._smoothed(cells, sigma)
            if self._enterable(pts):
                break
            sigma, pts = sigma / 2, cells
        end = pts[-1] + self.config.past_goal_m * self.course.direction
        d = self.course.direction
        heading = float(np.arctan2(d[1], d[0])) if self.config.hold_heading else None
        return Route(np.vstack([pts, end]), heading)

    def _smoothed(self, pts: np.ndarray, sigma_cells: float) -> np.ndarray:
        """Gaussian smoothing with straight lead-in and run-out along the course direction, so
        that the route leaves the start, and reaches the goal, heading down the course."""
        pad = int(np.ceil(3 * sigma_cells))
        steps = np.arange(1, pad + 1)[:, None] * self.features.resolution * self.course.direction
        ext = np.vstack([pts[0] - steps[::-1], pts, pts[-1] + steps])
        return ndimage.gaussian_filter1d(ext, sigma_cells, axis=0, mode="nearest")[pad:-pad]

    def _enterable(self, pts: np.ndarray) -> bool:
        """Every point of the polyline (sampled at half a cell) lies in a finite-cost cell."""
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        n = np.maximum(1, np.ceil(seg / (0.5 * self.features.resolution)).astype(int))
        t = np.concatenate([np.arange(k) / k for k in n])
        a = np.repeat(pts[:-1], n, axis=0)
        b = np.repeat(pts[1:], n, axis=0)
        j, i = self.features.cell_of(np.vstack([a + t[:, None] * (b - a), pts[-1:]]))
        ny, nx = self.features.shape
        inside = (j >= 0) & (j < ny) & (i >= 0) & (i < nx)
        return bool(inside.all() and np.isfinite(self.cost[j, i]).all())


__all__ = ["RouteConfig", "RoutePlanner"]
