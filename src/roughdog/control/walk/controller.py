"""The walking controller's 100 Hz tick (paper section 4), on the walk's state (`state.py`).

Each cycle: check stability (the COG over the estimated support polygon) and recover if it
has left (`recovery.py`); take the desired body pose from the plan and stabilise it (blending
toward T_des^-1 T_cur); place the moving foot by IK from the current body pose; handle
touchdowns; advance the plan. Beyond the paper the load is handed from foot to foot
(`loads.py`), and a foot just down is held from the current body pose while it takes load.
"""

from __future__ import annotations

import numpy as np

from roughdog.control.base import Driven
from roughdog.control.feedforward import gravity_torques
from roughdog.control.support import polygon_margin_m, project_into_polygon
from roughdog.control.telemetry import CycleRecord, Telemetry, account
from roughdog.control.walk import loads, recovery
from roughdog.control.walk.config import WalkConfig
from roughdog.control.walk.filter import PoseFilter
from roughdog.control.walk.plan import StepPlan
from roughdog.control.walk.planner import WalkPlanner
from roughdog.control.walk.state import Phase, WalkState
from roughdog.conventions import CONTROL_DT_S, GRAVITY_M_S2, WALK_CYCLE, Leg
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_B
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import JointCommand, StateEstimate
from roughdog.robot.transforms import inverse_transform_points, transform_points
from roughdog.terrain import HeightMap


class WalkController(Driven):
    """Static walk over a known height map, two steps per plan (back leg, then front leg)."""

    def __init__(
        self,
        config: WalkConfig,
        course: HeightMap,
        *,
        params: LittleDogParams = LITTLEDOG,
        planner: WalkPlanner | None = None,
    ):
        config.validate()
        self.config = config.effective()
        self.course = course
        self.params = params
        self.planner = planner or WalkPlanner(course, config, params=params)
        self.state: WalkState | None = None  # the run's state, from `start` (or `reset`)

    @property
    def done(self) -> bool:
        """The walk stopped short of the goal (`WalkState.stopped_for` says why)."""
        return self.state is not None and bool(self.state.stopped_for)

    def start(self, estimate: StateEstimate, *, lift_first: int | None = None) -> WalkState:
        """A new walk's state from a standing estimate: the feet held where they are, the
        first plan made from there, its first leg `lift_first` (default: the cycle's first,
        BR)."""
        pose_filter = PoseFilter(self.config.execution.pose_filter_s)
        pose_filter.reset(estimate.p_WB, estimate.R_WB)
        self._s = WalkState(
            stance_W=estimate.p_W_feet.copy(),
            q_prev=estimate.q.copy(),
            pose_filter=pose_filter,
            cycle_index=0 if lift_first is None else WALK_CYCLE.index(Leg(lift_first)),
        )
        self.planner.reset()
        p_WB, R_WB = estimate.p_WB.copy(), estimate.R_WB.copy()
        self._begin_new_plan(estimate, p_WB, R_WB, np.zeros(2), horizon=None)
        return self._s

    def step(self, state: WalkState, estimate: StateEstimate) -> tuple[WalkState, JointCommand]:
        """One control cycle: `state` updated in place (and returned) and the set-points."""
        self._s = state
        est = state.pose_filter.filtered(estimate)
        command = self._tick(est, check_stability=self.config.execution.recovery)
        return state, command

    def can_hand_over(self, state: WalkState, estimate: StateEstimate) -> bool:
        """At a step boundary on four feet: a plan just begun, no foot of it lifted yet, and
        every foot in contact in `estimate` (the one the next step would take)."""
        return (
            state.t_plan == 0.0
            and not state.touched
            and not state.held
            and bool(np.all(estimate.contact))
        )

    def telemetry_of(self, state: WalkState) -> Telemetry:
        return account(state, self.planner, recoveries=state.recoveries)

    def cycle_record(self, state: WalkState) -> CycleRecord:
        return CycleRecord(state.phase.value, state.t_plan, state.moving_leg, state.recoveries)

    def _begin_new_plan(
        self,
        estimate: StateEstimate,
        p_WB: np.ndarray,
        R_WB: np.ndarray,
        v_xy: np.ndarray,
        *,
        horizon: int | None,
    ) -> None:
        """Plan the next steps from here and begin them (a short hold if none is found)."""
        legs = self._s.next_legs()
        plan = self.planner.plan(
            self._s.stance_W,
            legs,
            p_WB=p_WB,
            R_WB=R_WB,
            v_body_xy=v_xy,
            q=estimate.q,
            horizon=horizon,
        )
        if plan is None:  # no feasible step: stand still for a moment, then try again
            self._s.begin(self.planner.hold(self._s.stance_W, p_WB, R_WB))
            return
        self._s.begin(plan)
        self._s.footholds_W.extend(plan.targets_W)
        if plan.kind == "walk":
            self.planner.prefetch(plan)  # plan the next steps in the background

    def _tick(self, est: StateEstimate, *, check_stability: bool) -> JointCommand:
        cfg = self.config
        plan = self._s.plan
        k, tau = plan.swing_at(self._s.t_plan)
        moving = plan.legs[k] if k is not None and plan.legs[k] not in self._s.touched else None
        stance = np.ones(4, dtype=bool)
        if moving is not None:
            stance[moving] = False

        loads.roll_stance_feet(self._s, est, stance, self.course, self.params.foot_radius_m)
        loads.press_unloaded_feet(self._s, est, stance, cfg, self.planner.on_ground)
        load_w = loads.load_weights(self._s, plan, stance, cfg)
        if self._s.cog_prev_B is None:  # the COG of the last command, in B
            self._s.cog_prev_B = cog_B(self._s.q_prev, self.params)
        cog_prev_B = self._s.cog_prev_B
        p_des, R_des = plan.body_pose(self._s.t_plan)
        if cfg.execution.load_gain_m_s_per_n > 0:
            weight_n = self.params.total_mass_kg * GRAVITY_M_S2
            cog_xy = (p_des + R_des @ cog_prev_B)[:2]
            loads.balance_loads(self._s, est, stance, load_w, cog_xy, cfg, weight_n)

        # 1. Stability detection and recovery: the COG over the support triangle of a swing.
        if check_stability and plan.kind in ("walk", "repair") and moving is not None:
            cog_W = est.p_WB + est.R_WB @ cog_B(est.q, self.params)
            support = est.p_W_feet[stance, :2]
            if polygon_margin_m(cog_W[:2], support) < -cfg.execution.recovery_margin_m:
                self._recover(est, moving)
                return self._tick(est, check_stability=False)

        # 2. Desired body pose; stabilisation projects it into the support polygon.
        if cfg.execution.stabilization:
            cog_des = p_des + R_des @ cog_prev_B
            support = self._s.stance_W[stance, :2]
            shifted = project_into_polygon(cog_des[:2], support, inset_m=0.005)
            p_des = p_des + np.r_[shifted - cog_des[:2], 0.0]

        # 3. Stance feet in the body frame, blended toward T_des^-1 T_cur (paper eq. 2).
        stance_cmd_W = self._s.stance_W - np.outer(
            self._s.press_m + self._s.level_m, [0.0, 0.0, 1.0]
        )
        feet_B = inverse_transform_points(p_des, R_des, stance_cmd_W)
        if cfg.execution.stabilization:
            moved = inverse_transform_points(
                p_des, R_des, transform_points(est.p_WB, est.R_WB, feet_B)
            )
            feet_B = (1.0 - cfg.execution.alpha) * feet_B + cfg.execution.alpha * moved

        # A foot that has just come down bears little weight yet: handed at once to the
        # desired-pose command it would be dragged by the body's pose error and slide off a
        # rock top, so its command starts from the current body pose and moves over.
        if cfg.execution.foot_feedback and self._s.settle_s.any():
            w = (self._s.settle_s / cfg.execution.settle_s)[stance, None]
            held = inverse_transform_points(est.p_WB, est.R_WB, stance_cmd_W)
            feet_B[stance] = w * held[stance] + (1.0 - w) * feet_B[stance]

        # 4. The moving foot, by IK from the current (closed loop) or desired body pose.
        if moving is not None:
            swing = plan.swings[k]
            t_cmd = min(tau + cfg.swing.swing_lead_s, swing.duration)  # ahead of the servo lag
            drop = np.array([0.0, 0.0, self._s.late_drop_m])
            p_plan = np.asarray(swing.position(tau), dtype=float) - drop
            p_swing = np.asarray(swing.position(t_cmd), dtype=float) - drop
            pose = (est.p_WB, est.R_WB) if cfg.execution.foot_feedback else (p_des, R_des)
            feet_B[moving] = inverse_transform_points(*pose, p_swing)
            self._s.err_sum += float(np.linalg.norm(est.p_W_feet[moving] - p_plan))
            self._s.err_n += 1

        q, _ = feet_ik_B(feet_B, self.params)
        cog_q_B = cog_B(q, self.params)
        tau_ff = None
        if cfg.execution.feedforward:
            tau_ff = gravity_torques(
                q,
                R_des,
                transform_points(p_des, R_des, feet_B),
                load_w,
                p_des + R_des @ cog_q_B,
                self.params,
            )
        self._s.q_prev, self._s.cog_prev_B = q, cog_q_B
        self._s.settle_s = np.maximum(self._s.settle_s - CONTROL_DT_S, 0.0)

        # 5. Touchdowns, then advance the plan clock.
        self._s.phase = self._advance(est, plan, k, tau, moving)
        self._s.moving_leg = moving
        self._s.time_s[self._s.phase.value] += CONTROL_DT_S
        return JointCommand(q_des=q, tau_ff=tau_ff)

    def _advance(
        self, est: StateEstimate, plan: StepPlan, k: int | None, tau: float, moving: int | None
    ) -> Phase:
        """Touchdowns, then the plan clock moves on or stands still; the phase this control
        cycle was spent in."""
        cfg = self.config
        dt = CONTROL_DT_S
        self._s.held = True  # until the clock moves on below
        if moving is not None:
            swing = plan.swings[k]
            force = float(est.f_W_feet[moving, 2])
            down = est.contact[moving] and force > cfg.swing.touchdown_force_n
            self._s.down_ticks = self._s.down_ticks + 1 if down else 0
            ending = tau + dt >= swing.duration
            if self._s.down_ticks >= 2 and tau >= cfg.swing.early_touchdown_after * swing.duration:
                self._touchdown(est, moving)
            elif ending:  # the swing ends without contact: keep lowering
                if self._s.late_drop_m < cfg.swing.late_touchdown_depth_m:
                    self._s.late_drop_m += cfg.swing.late_touchdown_speed_m_s * dt
                    return Phase.LATE_TOUCHDOWN  # hold the plan clock until the foot is down
                self._touchdown(est, moving)
        lifting = plan.lifting_at(self._s.t_plan, CONTROL_DT_S)
        missing = loads.unsupported(est, lifting)
        if missing:
            self._s.wait_s += dt
            if self._s.wait_s < cfg.execution.max_wait_s:
                return Phase.WAITING_FOR_SUPPORT  # hold the plan clock: a support foot is up
            recovery.replace_foot(self._s, self.planner, est, missing[0])  # step it again
            return Phase.WAITING_FOR_SUPPORT
        if loads.still_loaded(est, lifting, cfg) and self._s.wait_s < cfg.execution.max_wait_s:
            self._s.wait_s += dt
            return Phase.WAITING_FOR_UNLOAD  # hold the plan clock until the foot is unloaded
        self._s.wait_s = 0.0
        self._s.held = False
        if plan.kind != "walk":
            phase = Phase(plan.kind)
        else:
            phase = Phase.SWING if k is not None else Phase.SHIFT
        self._s.t_plan += dt
        if self._s.t_plan >= plan.duration_s - 1e-9:
            for leg in plan.legs:  # any foot not yet down is taken as planned
                if leg not in self._s.touched:
                    self._touchdown(est, leg)
            self._finish_plan(est)
        return phase

    def _touchdown(self, est: StateEstimate, leg: int) -> None:
        self._s.touched.add(leg)
        self._s.late_drop_m = 0.0
        self._s.down_ticks = 0
        if est.contact[leg]:
            self._s.stance_W[leg] = self.planner.on_ground(est.p_W_feet[leg])
        elif leg in self._s.plan.legs:  # never touched: take the plan's foothold
            self._s.stance_W[leg] = self._s.plan.targets_W[self._s.plan.legs.index(leg)]
        loads.restart_rolling(self._s, leg)
        self._s.touchdowns_W.append(self._s.stance_W[leg].copy())
        self._s.settle_s[leg] = self.config.execution.settle_s
        if self._s.plan.kind in ("walk", "repair"):
            self._s.steps += 1
        if self._s.plan.kind == "walk":
            self._s.cycle_index += 1

    def _finish_plan(self, est: StateEstimate) -> None:
        p_WB, R_WB = self._s.plan.body_pose(self._s.plan.duration_s)
        gap = self.planner.gap_ahead(self._s.stance_W)
        if gap is not None:  # stop short of it, on four feet: a maneuver must take over
            self._s.stopped_for = f"needs a maneuver: {gap.describe()}"
            self._s.begin(self.planner.hold(self._s.stance_W, p_WB, R_WB))
            return
        v_xy = self._s.plan.body.velocity_xy(self._s.plan.duration_s)
        self._begin_new_plan(est, p_WB, R_WB, v_xy, horizon=None)

    def _recover(self, est: StateEstimate, moving: int | None) -> None:
        """Recovery (paper sec. 4.1, `recovery.py`); on four feet, the same steps replanned."""
        self._s.recoveries += 1
        if moving is not None:
            recovery.put_down_and_reshift(self._s, self.planner, self.config, est, moving)
            return
        self._s.stance_W = np.where(est.contact[:, None], est.p_W_feet, self._s.stance_W)
        loads.restart_rolling(self._s, slice(None))
        self._begin_new_plan(est, est.p_WB, est.R_WB, est.v_WB[:2], horizon=1)
