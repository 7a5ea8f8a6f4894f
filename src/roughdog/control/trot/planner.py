"""The trot's planning front: the walk's route and footstep cost, one pair step at a time.

A pair step (paper sec. 3.4): the cadence from the ground ahead (`cadence`), the greedy
one-step search for the diagonal pair with the learned cost
(`FootstepPlanner.plan_trot_pair`, its target centre the cadence's `d_body_m` ahead), an arc
for each foot, and the body's line from where the last step left it to the nominal pose over
the new stance (the step centre, raised and tilted as the planner assumes).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog.control.route_following import FollowsRoute
from roughdog.control.trot import cadence
from roughdog.control.trot.arcs import BodyLine, FootArc, arc_over
from roughdog.control.trot.config import TrotConfig
from roughdog.control.trot.state import TrotStep
from roughdog.conventions import TROT_PAIRS
from roughdog.planning.footstep_cost import CostWeights, load_weights
from roughdog.planning.footsteps import FootstepPlanner
from roughdog.planning.route import Route
from roughdog.planning.route_planner import RouteConfig, RoutePlanner
from roughdog.planning.stance import home_offsets_B
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.transforms import Rz
from roughdog.terrain import HeightMap

HOLD_S = 0.2  # stand this long before retrying when no pair step is feasible
SHORTER = (1.0, 0.5, 0.0)  # shares of the cadence's d_body_m tried in turn


class TrotPlanner(FollowsRoute):
    """Plans pair steps over one course; keeps the route it follows."""

    def __init__(
        self,
        course: HeightMap,
        config: TrotConfig,
        *,
        weights: CostWeights | None = None,
        params: LittleDogParams = LITTLEDOG,
    ):
        self.course, self.config, self.params = course, config, params
        if weights is None:
            weights = load_weights(config.costs) if config.costs else CostWeights()
        self.route_planner: RoutePlanner | None = None
        if config.route == "value":
            self.route_planner = RoutePlanner(
                course, weights, config=RouteConfig(replan_drift_m=config.route_replan_m)
            )
            route = self.route_planner.route_from(course.start[:2])
        else:
            route = Route.straight(course)
        self._route0 = self.route = route
        self.route_replans = 0
        self.footsteps = FootstepPlanner(
            course, route, config=config.footstep_config(), weights=weights, params=params
        )
        self._fs_config0 = self.footsteps.config
        self._home_xy = home_offsets_B(params)[:, :2]

    def reset(self) -> None:
        """Back to a new planner's state: a run depends on its course, config and seed only."""
        self.route = self.footsteps.route = self._route0
        self.footsteps.config = self._fs_config0
        self.route_replans = 0

    # ----- the ground -----
    def on_ground(self, p_W_foot: np.ndarray) -> np.ndarray:
        """A foothold at a measured xy, on the known terrain (pressed in by the preload)."""
        x, y = float(p_W_foot[0]), float(p_W_foot[1])
        return np.array([x, y, float(self.footsteps.foot_centre_z(x, y)) - self.config.preload_m])

    def pose_over(self, stance_W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The body pose over a stance that the footstep search assumes (route yaw)."""
        s0, _ = self.route.nearest(stance_W[:, :2].mean(axis=0))
        p, R = self.footsteps.body_poses(stance_W[None], self.route.heading_at(s0))
        return p[0], R[0]

    # ----- steps -----
    def pair_step(
        self,
        stance_W: np.ndarray,
        pair_index: int,
        body_from: tuple[np.ndarray, np.ndarray],
        ramp: float = 1.0,
        previous: cadence.Cadence | None = None,
    ) -> TrotStep | None:
        """The next pair step from `stance_W`, the body from `body_from`, its cadence changed
        gradually from `previous`; None if the search finds no feasible pair."""
        cfg = self.config
        self._follow_route(stance_W)
        rough, side = cadence.ground_ahead(
            self.course, self.route, stance_W, self._home_xy, max(cfg.d_body_m, 0.02)
        )
        cad = cadence.limited(cfg, cadence.choose(cfg, rough, ramp, side), previous)
        pair = TROT_PAIRS[pair_index % 2]
        for shorter in SHORTER:  # a shorter step, then one under the feet's centre
            d = shorter * cad.d_body_m
            self.footsteps.config = dataclasses.replace(self._fs_config0, trot_d_body_m=d)
            res = self.footsteps.plan_trot_pair(stance_W, pair)
            if res.ok:
                break
        else:
            return None
        cad = dataclasses.replace(cad, d_body_m=d)
        legs = tuple(int(g) for g in res.legs)
        targets = res.p_W_targets.copy()
        targets[:, 2] -= cfg.preload_m
        height_m = cfg.swing_height_m + (0.5 * rough if rough > cfg.smooth_height_m else 0)
        return self._pair(stance_W, legs, targets, body_from, cad, height_m)

    def square_step(
        self,
        stance_W: np.ndarray,
        legs: tuple[int, ...],
        body_from: tuple[np.ndarray, np.ndarray],
        cad: cadence.Cadence,
    ) -> TrotStep:
        """A pair step at `cad` that squares the stance: `legs` land at their home spots about
        the other pair's centre (route heading), so a trot coming to rest leaves the rectangle
        a walk starts from, not one pair half a stride ahead of the other."""
        others = [g for g in range(4) if g not in legs]
        centre = stance_W[others, :2].mean(axis=0)
        s0, _ = self.route.nearest(centre)
        rot = Rz(self.route.heading_at(s0))[:2, :2]
        targets = np.array([self.on_ground(centre + rot @ self._home_xy[g]) for g in legs])
        return self._pair(stance_W, legs, targets, body_from, cad, self.config.swing_height_m)

    def _pair(
        self,
        stance_W: np.ndarray,
        legs: tuple[int, ...],
        targets: np.ndarray,
        body_from: tuple[np.ndarray, np.ndarray],
        cad: cadence.Cadence,
        height_m: float,
    ) -> TrotStep:
        """The pair step that moves `legs` onto `targets` (foot centres, pressed in) at `cad`."""
        cfg = self.config
        reach = np.array([0.0, 0.0, cfg.reach_down_m])
        arcs = tuple(
            arc_over(
                self.course,
                stance_W[leg],
                target - reach,
                cad.swing_s,
                height_m=height_m,
                clearance_m=cfg.clearance_m,
                max_height_m=cfg.max_swing_height_m,
                foot_radius_m=self.params.foot_radius_m,
            )
            for leg, target in zip(legs, targets)
        )
        after = stance_W.copy()
        after[list(legs)] = targets
        p1, R1 = self.pose_over(after)
        body = BodyLine(*body_from, p1, R1, cad.step_s)
        return TrotStep(
            "trot", legs, stance_W.copy(), targets, arcs, body, cad.swing_s, cad.step_s, cad
        )

    def still(
        self,
        kind: str,
        stance_W: np.ndarray,
        body_from: tuple[np.ndarray, np.ndarray],
        duration_s: float,
        *,
        down: dict[int, np.ndarray] | None = None,
        v0: np.ndarray | None = None,
    ) -> TrotStep:
        """A step that moves no foot but the ones in `down` (leg -> where it is now), which it
        puts straight down onto the terrain below them: the body from `body_from` (moving at
        `v0`, if given) to rest in the nominal pose over the four feet then."""
        down = down or {}
        legs = tuple(sorted(down))
        targets = np.array([self.on_ground(down[g]) for g in legs]).reshape(-1, 3)
        feet = stance_W.copy()
        for g, p in down.items():
            feet[g] = p
        lower_s = 0.5 * duration_s
        arcs = tuple(FootArc(feet[g].copy(), t, lower_s, 0.0) for g, t in zip(legs, targets))
        after = feet.copy()
        after[list(legs)] = targets
        p1, R1 = self.pose_over(after)
        body = BodyLine(*body_from, p1, R1, duration_s, v0)
        return TrotStep(kind, legs, feet, targets, arcs, body, lower_s if legs else 0.0, duration_s)

    def hold(
        self,
        stance_W: np.ndarray,
        body_from: tuple[np.ndarray, np.ndarray],
        v0: np.ndarray | None = None,
    ) -> TrotStep:
        """Come to rest and stand a moment (no feasible pair step right now)."""
        return self.still("hold", stance_W, body_from, HOLD_S, v0=v0)


__all__ = ["HOLD_S", "TrotPlanner"]
