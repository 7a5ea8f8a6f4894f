"""The trot's 100 Hz tick (paper sec. 3.4), on the trot's state (`state.py`).

Each cycle: check for failure (the body tilted too far from the plan); take the desired body
pose from the step's line; put the feet in the air on their arcs and the others on their
footholds; joint set-points by IK from the desired body pose, nothing fed back (the paper's
plain PD: extra feedback hurt its trot), with the IK's joint rates as velocity set-points and
the stance legs' static gravity torques; touchdowns; the step clock. On a failure (a tilt, a
foot that never came down) it puts every foot down, comes to rest on four feet and asks to
hand over (`TrotState.handover_wanted`), then trots on after `resume_s` unless another
behaviour took over (or, with `resume_s = 0`, stays stopped: `done`).
"""

from __future__ import annotations

import math

import numpy as np

from roughdog.control.base import Driven
from roughdog.control.feedforward import gravity_torques
from roughdog.control.telemetry import CycleRecord, Telemetry, account
from roughdog.control.trot.config import TrotConfig
from roughdog.control.trot.planner import TrotPlanner
from roughdog.control.trot.state import TrotPhase, TrotState
from roughdog.conventions import CONTROL_DT_S, TROT_PAIRS
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_W
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import JointCommand, StateEstimate
from roughdog.terrain import HeightMap

TOUCHDOWN_FORCE_N = 1.0  # contact force that counts as a touchdown ...
TOUCHDOWN_AFTER = 0.6  # ... once this share of the swing is over
STOPPED_TICK_S = 0.1  # a stopped trot stands in holds this long
SQUARING_STEPS = 2  # pair steps that square the stance: each pair onto its home spots about
# the other's centre (after one, the pair that stood may still stand 2-3 cm long or short)
_PHASE_OF_KIND = {
    "start": TrotPhase.START,
    "stop": TrotPhase.STOP,
    "stopped": TrotPhase.STOPPED,
    "hold": TrotPhase.HOLD,
}


class TrotController(Driven):
    """Trot over a known height map: diagonal pairs (FL, BR), (FR, BL), one greedy pair step
    at a time."""

    def __init__(
        self,
        config: TrotConfig = TrotConfig(),
        course: HeightMap | None = None,
        *,
        params: LittleDogParams = LITTLEDOG,
        planner: TrotPlanner | None = None,
    ):
        config.validate()
        if course is None and planner is None:
            raise ValueError("a trot needs a course (or a planner made for one)")
        self.config, self.params = config, params
        self.planner = planner or TrotPlanner(course, config, params=params)
        self.course = self.planner.course
        self.state: TrotState | None = None

    @property
    def done(self) -> bool:
        """Stopped after a failure, for good (`resume_s = 0`)."""
        s = self.state
        return s is not None and s.phase is TrotPhase.STOPPED and self.config.resume_s <= 0.0

    # ----- the behaviour interface -----
    def start(self, estimate: StateEstimate) -> TrotState:
        """A new trot from any four-foot stance: the feet held where they stand, the body
        moved to the trot's pose over them, then the first pair."""
        self.planner.reset()
        stance = np.array([self.planner.on_ground(p) for p in estimate.p_W_feet])
        s = TrotState(stance_W=stance, q_prev=estimate.q.copy())
        pose = (estimate.p_WB.copy(), estimate.R_WB.copy())
        s.begin(self.planner.still("start", stance, pose, self.config.start_s))
        s.phase = TrotPhase.START
        return s

    def step(self, state: TrotState, estimate: StateEstimate) -> tuple[TrotState, JointCommand]:
        """One control cycle: `state` updated in place (and returned) and the set-points."""
        s, cfg = state, self.config
        if s.step.kind not in ("stop", "stopped"):
            p_des, R_des = s.step.body.pose(s.t_step)
            tilt = math.degrees(math.acos(min(1.0, float(R_des[:, 2] @ estimate.R_WB[:, 2]))))
            if tilt > cfg.max_tilt_deg:
                self._stop(s, estimate, f"body tilted {tilt:.0f} deg from the plan")
        command, moving = self._command(s, s.t_step)
        if s.step.kind == "trot":
            for leg in moving:
                arc = s.step.arcs[s.step.legs.index(leg)]
                s.err_sum += float(np.linalg.norm(estimate.p_W_feet[leg] - arc.position(s.t_step)))
                s.err_n += 1
        s.moving_legs = tuple(moving)
        s.phase = self._advance(s, estimate, moving)
        s.time_s[s.phase.value] += CONTROL_DT_S
        return s, command

    def can_hand_over(self, state: TrotState, estimate: StateEstimate) -> bool:
        """At a pair boundary (a step just begun, no foot of it lifted) or stopped, with every
        foot in contact in `estimate`."""
        boundary = state.t_step == 0.0 or state.phase is TrotPhase.STOPPED
        return boundary and not state.touched and bool(np.all(estimate.contact))

    def telemetry_of(self, state: TrotState) -> Telemetry:
        return account(state, self.planner, recoveries=state.stops)

    def cycle_record(self, state: TrotState) -> CycleRecord:
        leg = state.moving_legs[0] if state.moving_legs else None
        return CycleRecord(state.phase.value, state.t_step, leg, state.stops)

    # ----- set-points -----
    def _targets(self, s: TrotState, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, list]:
        """(body position, R_WB, feet (4, 3), legs in the air) at step time t."""
        st, cfg = s.step, self.config
        p, R = st.body.pose(t)
        feet, moving = s.stance_W.copy(), []
        for arc, leg in zip(st.arcs, st.legs):
            if leg in s.touched:
                continue
            moving.append(leg)
            if t < arc.duration:
                feet[leg] = arc.position(min(t + cfg.swing_lead_s, arc.duration))
            else:
                feet[leg] = arc.p1 - np.array([0.0, 0.0, s.late_drop_m[leg]])
        return p, R, feet, moving

    def _command(self, s: TrotState, t: float) -> tuple[JointCommand, list]:
        cfg = self.config
        p, R, feet, moving = self._targets(s, t)
        q, _ = feet_ik_W(p, R, feet, self.params)
        qd = None
        if cfg.velocity_setpoints:
            p1, R1, feet1, _ = self._targets(s, t + CONTROL_DT_S)
            q1, _ = feet_ik_W(p1, R1, feet1, self.params)
            qd = (q1 - q) / CONTROL_DT_S
        tau = None
        if cfg.feedforward > 0:
            stance = np.ones(4, dtype=bool)
            stance[moving] = False
            cog_W = p + R @ cog_B(q, self.params)
            tau = cfg.feedforward * gravity_torques(q, R, feet, stance, cog_W, self.params)
        s.q_prev = q
        return JointCommand(q_des=q, tau_ff=tau, qd_des=qd), moving

    # ----- touchdowns and the step clock -----
    def _advance(self, s: TrotState, est: StateEstimate, moving: list) -> TrotPhase:
        cfg, st, dt = self.config, s.step, CONTROL_DT_S
        for leg in moving:
            arc = st.arcs[st.legs.index(leg)]
            down = est.contact[leg] and est.f_W_feet[leg, 2] > TOUCHDOWN_FORCE_N
            if down and s.t_step >= TOUCHDOWN_AFTER * arc.duration:
                self._touchdown(s, est, leg)
            elif s.t_step >= arc.duration:  # its arc is over: keep lowering it
                s.late_drop_m[leg] = min(
                    s.late_drop_m[leg] + cfg.late_touchdown_speed_m_s * dt,
                    cfg.late_touchdown_depth_m,
                )
        late = [g for g in moving if g not in s.touched]
        if s.t_step + dt >= st.duration_s - 1e-9 and late:
            s.late_s += dt
            if s.late_s <= cfg.max_late_s:
                return TrotPhase.LATE_TOUCHDOWN  # the clock waits for the foot
            if st.kind == "trot":
                names = ", ".join(("FL", "FR", "BL", "BR")[g] for g in late)
                self._stop(s, est, f"missed touchdown ({names})")
                return TrotPhase.STOP
            for leg in late:  # a stop's or hold's foot: taken as down where planned
                self._touchdown(s, est, leg)
        phase = self._phase_of(s, moving)
        s.t_step += dt
        if s.t_step >= st.duration_s - 1e-9:
            self._finish_step(s, est)
        return phase

    @staticmethod
    def _phase_of(s: TrotState, moving: list) -> TrotPhase:
        kind = s.step.kind
        if kind == "trot":
            return TrotPhase.SWING if moving else TrotPhase.DOUBLE
        return _PHASE_OF_KIND[kind]

    def _touchdown(self, s: TrotState, est: StateEstimate, leg: int) -> None:
        """The foot is down: held where it landed, or, on ground level across the route, where
        it was meant to land if that is within `foothold_tolerance_m` (the feet land a little
        short of the plan as the body lags its set-points; planning on from there shortens
        and unevens the steps, but on a side slope the errors add up and tip the body)."""
        s.touched.add(leg)
        planned = s.step.targets_W[s.step.legs.index(leg)]
        landed = self.planner.on_ground(est.p_W_feet[leg]) if est.contact[leg] else planned
        off = float(np.linalg.norm(landed[:2] - planned[:2]))
        cad, cfg = s.step.cadence, self.config
        level = cad is None or cad.side_slope <= cfg.level_side_slope
        s.stance_W[leg] = planned if level and off <= cfg.foothold_tolerance_m else landed
        s.touchdowns_W.append(landed.copy())
        if s.step.kind == "trot":
            s.steps += 1

    def _finish_step(self, s: TrotState, est: StateEstimate) -> None:
        st, cfg = s.step, self.config
        end_pose = st.body.pose(st.duration_s)
        v0 = st.body.velocity() if st.kind == "trot" else None
        if st.kind == "trot":
            s.pair_index += 1
            s.pair_steps += 1
            s.ramp_k += 1
            if s.squaring_left:  # squaring the stance: the other pair, then come to rest
                s.squaring_left -= 1
                if s.squaring_left:
                    pair = tuple(int(g) for g in TROT_PAIRS[s.pair_index % 2])
                    s.begin(self.planner.square_step(s.stance_W, pair, end_pose, st.cadence))
                    s.footholds_W.extend(s.step.targets_W)
                else:
                    s.squared = True
                    s.begin(self.planner.still("stop", s.stance_W, end_pose, cfg.stop_s, v0=v0))
                return
        if st.kind in ("stop", "stopped"):
            s.stopped_s += st.duration_s if st.kind == "stopped" else 0.0
            if cfg.resume_s <= 0.0 or s.stopped_s < cfg.resume_s:
                s.begin(self.planner.still("stopped", s.stance_W, end_pose, STOPPED_TICK_S))
                return
            s.handover_wanted, s.stopped_for, s.stopped_s, s.ramp_k = False, "", 0.0, 0
        self._begin_pair(s, end_pose, v0)

    def _begin_pair(
        self, s: TrotState, body_from: tuple[np.ndarray, np.ndarray], v0: np.ndarray | None
    ) -> None:
        s.squared = False
        n = self.config.ramp_steps
        ramp = 1.0 if s.ramp_k >= n else (s.ramp_k + 1) / (n + 1)
        previous = s.cadences[-1] if s.ramp_k > 0 and s.cadences else None
        nxt = self.planner.pair_step(s.stance_W, s.pair_index, body_from, ramp, previous)
        if nxt is None:
            s.begin(self.planner.hold(s.stance_W, body_from, v0))
            s.ramp_k = 0
            return
        s.begin(nxt)
        s.footholds_W.extend(nxt.targets_W)
        s.cadences.append(nxt.cadence)

    def come_to_rest(self, state: TrotState, estimate: StateEstimate) -> None:
        """Stop on four feet, not for a failure (none is counted, no hand-over is asked for),
        so that a gait selector hands the next gait a square stance (`can_hand_over` once it
        stands): at a pair step's start the pair lands on its home spots about the other
        pair's centre (`TrotPlanner.square_step`), then the other pair about its, then the
        body comes to rest; mid-step the feet in the air are put down where they are."""
        st = state.step
        if st.kind in ("stop", "stopped") or state.squaring_left:
            return
        if st.kind == "trot" and state.t_step == 0.0 and not state.touched:
            square = self.planner.square_step(
                state.stance_W, st.legs, st.body.pose(0.0), st.cadence
            )
            state.footholds_W[len(state.footholds_W) - len(st.legs) :] = list(square.targets_W)
            state.begin(square)
            state.squaring_left = SQUARING_STEPS
            return
        self._rest(state, estimate)

    def at_rest(self, state: TrotState) -> bool:
        """Standing on four feet after a stop."""
        return state.phase is TrotPhase.STOPPED

    def _stop(self, s: TrotState, est: StateEstimate, reason: str) -> None:
        """Come to rest after a failure, and ask to hand over."""
        s.stops += 1
        s.handover_wanted, s.stopped_for = True, f"trot stopped: {reason}"
        self._rest(s, est)

    def _rest(self, s: TrotState, est: StateEstimate) -> None:
        """Put the feet in the air down below where they are, and come to rest on four feet."""
        s.stopped_s = 0.0
        down = {g: est.p_W_feet[g].copy() for g in s.step.legs if g not in s.touched}
        pose = (est.p_WB.copy(), est.R_WB.copy())
        v0 = est.v_WB.copy()
        s.begin(self.planner.still("stop", s.stance_W, pose, self.config.stop_s, down=down, v0=v0))


__all__ = ["TrotController"]
