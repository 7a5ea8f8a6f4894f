"""The walker's planning front: footsteps (in the background), swing QPs, the COG QP.

It turns "the next legs from this stance" into an executable `StepPlan`. The footstep search
for the next plan runs in a background thread while the current one executes, from the stance
that plan is expected to reach; if the feet end up elsewhere the search is redone at once with
a one-step horizon (paper section 3.3.1).
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses

import numpy as np

from roughdog.control.route_following import FollowsRoute
from roughdog.control.walk.config import WalkConfig
from roughdog.control.walk.plan import CogBody, MinJerkLine, ShiftedBody, StepPlan, Trajectory
from roughdog.conventions import Leg
from roughdog.planning.footstep_cost import CostWeights, load_weights
from roughdog.planning.footsteps import FootstepPlanner
from roughdog.planning.gaps import Gap, GapConfig, find_gaps, gap_within
from roughdog.planning.motion import (
    BoxConfig,
    CogConfig,
    CogProblem,
    SwingConfig,
    motion_planner,
    plan_swing,
)
from roughdog.planning.motion.qp import reset_warm_starts
from roughdog.planning.route import Route
from roughdog.planning.route_planner import RouteConfig, RoutePlanner
from roughdog.robot.cog import cog_B
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.terrain import HeightMap

HOLD_S = 0.2  # stand still this long before retrying after a failed plan
BOX_SHIFT_S = 0.8  # the older method moves the COG in a straight line, stopping at the end:
# given the cubic spline plan's 0.45 s it overshoots and tips; this is its slower pace


class WalkPlanner(FollowsRoute):
    def __init__(
        self,
        course: HeightMap,
        config: WalkConfig,
        *,
        route: Route | None = None,
        weights: CostWeights | None = None,
        params: LittleDogParams = LITTLEDOG,
    ):
        self.course = course
        self.config = config
        self.params = params
        if weights is None:
            weights = (
                load_weights(config.footsteps.costs) if config.footsteps.costs else CostWeights()
            )
        self.route_planner: RoutePlanner | None = None
        if route is None and config.footsteps.route == "value":
            self.route_planner = RoutePlanner(
                course, weights, config=RouteConfig(replan_drift_m=config.footsteps.route_replan_m)
            )
            route = self.route_planner.route_from(course.start[:2])
        self.route = route or Route.straight(course)
        self.route_replans = 0
        self.footsteps = FootstepPlanner(
            course, self.route, config=config.footstep_config(), weights=weights, params=params
        )
        self.motion = motion_planner(config.body.motion_planner)
        if config.body.motion_planner == "box":
            box = BoxConfig()
            self.swing_config, self.cog_config = box, box
            self.margin_m = box.cog.margin_m
            self.shift_s = max(config.body.shift_s, BOX_SHIFT_S)
        else:
            self.swing_config = dataclasses.replace(
                SwingConfig(),
                speed_m_s=config.swing.swing_speed_m_s,
                ramp_cone_m=config.swing.swing_ramp_cone_m,
            )
            self.cog_config = dataclasses.replace(
                CogConfig(),
                margin_m=config.body.cog_margin_m,
                stance=self.footsteps.config.stance,
                shift_speed_m_s=config.body.shift_speed_m_s,
            )
            self.margin_m = config.body.cog_margin_m
            self.shift_s = config.body.shift_s
        self._pool = cf.ThreadPoolExecutor(max_workers=1, thread_name_prefix="footsteps")
        self._pending: tuple[np.ndarray, tuple[int, ...], cf.Future] | None = None
        self._route0 = self.route
        self._gaps = self._gaps0 = self._wide_gaps()

    def _wide_gaps(self) -> list[Gap]:
        """The gaps across the route wider than the walk's longest step over one."""
        limit = self.config.footsteps.max_gap_m
        return [g for g in find_gaps(self.course, self.route, GapConfig()) if g.width_m > limit]

    def gap_ahead(self, stance_W: np.ndarray) -> Gap | None:
        """The first gap the walk cannot step over, if its next steps would reach the edge."""
        f = self.config.footsteps
        reach = f.d_body_m + self.footsteps.home_front_m + self.footsteps.config.half_fore_m
        centre = stance_W[:, :2].mean(axis=0)
        return gap_within(self._gaps, self.route, centre, reach + f.gap_stop_margin_m)

    def reset(self) -> None:
        """Back to a new planner's state, solvers included: a run depends on its course,
        configuration and seed only, not on what ran before it in the process."""
        self._settle()
        self._pending = None
        self.route = self.footsteps.route = self._route0
        self._gaps = self._gaps0
        self.route_replans = 0
        reset_warm_starts()

    def _settle(self) -> None:
        """Let a background search finish before the foreground plans: both use the route and
        the footstep planner's scratch state, and a run must not depend on thread timing."""
        if self._pending is not None:
            self._pending[2].result()  # a finished search keeps its result for `_footholds`

    # ----- footsteps -----
    def _search(
        self, feet: np.ndarray, legs: tuple[int, ...], horizon: int | None, in_place: bool = False
    ) -> list:
        """Footholds for `legs` in turn, each falling back on shorter steps if need be;
        `in_place`: a step under the feet's present centre first."""
        feet = feet.copy()
        targets = []
        for leg in legs:
            res = self.footsteps.plan(feet, Leg(leg), horizon=1, d_body_m=0.0) if in_place else None
            if res is None or not res.ok:
                res = self.footsteps.plan_or_shorter(feet, Leg(leg), horizon=horizon)
            if not res.ok:
                break
            targets.append(res.p_W_target)
            feet[leg] = res.p_W_target
        return targets

    def prefetch(self, plan: StepPlan) -> None:
        """Start the footstep search for the plan after `plan`, assuming it succeeds."""
        from roughdog.conventions import WALK_CYCLE

        last = plan.legs[-1]
        i = WALK_CYCLE.index(Leg(last))
        a, b = int(WALK_CYCLE[(i + 1) % 4]), int(WALK_CYCLE[(i + 2) % 4])
        legs = (a, b) if not Leg(a).is_front else (a,)
        feet = plan.feet_end_W
        self._pending = (feet, legs, self._pool.submit(self._search, feet, legs, None))

    def _footholds(
        self,
        stance_W: np.ndarray,
        legs: tuple[int, ...],
        horizon: int | None,
        fresh: bool = False,
        in_place: bool = False,
    ) -> list:
        pending, self._pending = self._pending, None
        if fresh and pending is not None:  # an out-of-turn step: keep the pending search
            self._pending = pending
            return self._search(stance_W, legs, horizon, in_place)
        if pending is not None:
            feet, plegs, future = pending
            if (
                plegs == legs
                and np.abs(feet - stance_W).max() <= self.config.execution.replan_tolerance_m
            ):
                return future.result()
            horizon = 1  # the step did not go as assumed: replan now, one step deep
        return self._search(stance_W, legs, horizon, in_place)

    # ----- a plan -----
    def plan(
        self,
        stance_W: np.ndarray,
        legs: tuple[int, ...],
        *,
        p_WB: np.ndarray,
        R_WB: np.ndarray,
        v_body_xy: np.ndarray,
        q: np.ndarray,
        horizon: int | None,
        fresh: bool = False,
        in_place: bool = False,
    ) -> StepPlan | None:
        """Footholds, swings and the body trajectory for `legs`; None if nothing is feasible.
        `fresh`: an out-of-turn step, searched now, leaving any background search alone;
        `in_place`: a step to the leg's spot under the feet's present centre if one is
        feasible, not one `d_body_m` ahead."""
        self._settle()
        if self._follow_route(stance_W):
            self._gaps = self._wide_gaps()
        targets = self._footholds(stance_W, legs, horizon, fresh, in_place)
        legs = legs[: len(targets)]
        if not legs:
            return None
        swings: list[Trajectory] = []
        for leg, target in zip(legs, targets):
            sw = self.motion.plan_swing(
                stance_W[leg], target, self.course, config=self.swing_config
            )
            if not sw.status.usable:
                break
            swings.append(sw.spline)
        legs, targets = legs[: len(swings)], np.array(targets[: len(swings)])
        if not legs:
            return None
        cog_xy = (p_WB + R_WB @ cog_B(q, self.params))[:2]
        s0, _ = self.route.nearest(stance_W[:, :2].mean(axis=0))
        yaw = self.route.heading_at(s0)
        problem = CogProblem(
            p_W_feet=stance_W.copy(),
            legs=tuple(Leg(g) for g in legs),
            p_W_targets=targets,
            p_W_cog_xy=cog_xy,
            v_W_cog_xy=np.asarray(v_body_xy, dtype=float)[:2],
            yaw_rad=yaw,
            shift_s=self.shift_s,
            swing_s=tuple(sw.duration for sw in swings),
            swings=tuple(swings),
            R_W_body0=np.asarray(R_WB, dtype=float),
            z_body0_m=float(p_WB[2]),
            z_body1_m=self.footsteps.body_height_after(stance_W, legs, targets, yaw),
        )
        cog = self.motion.plan_cog(problem, config=self.cog_config)
        if not cog.status.usable and len(legs) > 1:
            problem = dataclasses.replace(
                problem.single_step(),
                z_body1_m=self.footsteps.body_height_after(stance_W, legs[:1], targets[:1], yaw),
            )
            cog = self.motion.plan_cog(problem, config=self.cog_config)
        if not cog.status.usable:
            return None
        n = cog.n_moves
        shift_s = float(cog.knots[2])  # the COG planner may lengthen a long shift
        starts = tuple(shift_s + sum(sw.duration for sw in swings[:k]) for k in range(n))
        return StepPlan(
            legs=tuple(legs[:n]),
            feet_start_W=stance_W.copy(),
            targets_W=targets[:n],
            swing_start_s=starts,
            swings=tuple(swings[:n]),
            body=CogBody(cog),
            duration_s=float(cog.knots[-1]),
        )

    def on_ground(self, p_W_foot: np.ndarray) -> np.ndarray:
        """A foothold at a measured xy, on the known terrain (the estimate's z is noisy)."""
        x, y = float(p_W_foot[0]), float(p_W_foot[1])
        z = float(self.footsteps.foot_centre_z(x, y)) - self.config.execution.preload_m
        return np.array([x, y, min(z, float(p_W_foot[2]))])

    def hold(self, stance_W: np.ndarray, p_WB: np.ndarray, R_WB: np.ndarray) -> StepPlan:
        """Stand where the body is for a moment (no feasible step right now)."""
        return StepPlan(
            (),
            stance_W.copy(),
            np.zeros((0, 3)),
            (),
            (),
            ShiftedBody(p_WB, p_WB, R_WB, HOLD_S),
            HOLD_S,
            kind="hold",
        )

    def put_down(self, p_from_W: np.ndarray, p_to_W: np.ndarray, duration_s: float) -> Trajectory:
        """A quick swing onto a foothold, clearing the terrain; a straight line if the swing
        planner finds nothing in that time."""
        sw = plan_swing(p_from_W, p_to_W, self.course, duration_s=duration_s)
        if sw.status.usable:
            return sw.spline
        return MinJerkLine(
            np.asarray(p_from_W, dtype=float), np.asarray(p_to_W, dtype=float), duration_s
        )

    def close(self) -> None:
        self._pool.shutdown(wait=False, cancel_futures=True)
