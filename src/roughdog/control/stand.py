"""`stand`: the first behaviour, proving model and simulator.

Holds the home pose, then for each leg in the walk cycle (BR, FR, BL, FL): shifts the COG over
the incentre of the other three feet's support triangle, lifts the free foot, holds it up,
puts it back down; finally returns the body to the centre of the four feet. Stance feet stay
where they started; joint set-points come from IK of the desired body pose to those feet.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from roughdog.control.base import Driven
from roughdog.control.feedforward import gravity_torques
from roughdog.control.support import incenter, min_jerk
from roughdog.control.telemetry import CycleRecord, Telemetry
from roughdog.conventions import CONTROL_DT_S, WALK_CYCLE
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_W
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import JointCommand, StateEstimate
from roughdog.robot.transforms import Rz


@dataclasses.dataclass(frozen=True)
class StandConfig:
    settle_s: float = 0.5  # hold the home pose first
    shift_s: float = 1.0  # move the COG into the next support triangle
    lift_s: float = 0.3
    hold_s: float = 1.0  # free foot held up
    lower_s: float = 0.3
    lift_height_m: float = 0.03
    feedforward: bool = True  # gravity torques on the stance legs

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {  # inclusive, checked on options
        "settle_s": (0.0, 10.0),
        "shift_s": (0.01, 10.0),
        "lift_s": (0.01, 10.0),
        "hold_s": (0.0, 10.0),
        "lower_s": (0.01, 10.0),
        "lift_height_m": (0.0, 0.1),
    }


@dataclasses.dataclass(frozen=True)
class _Phase:
    duration_s: float
    body_from_xy: np.ndarray
    body_to_xy: np.ndarray
    leg: int | None = None  # the free leg
    lift_from_m: float = 0.0
    lift_to_m: float = 0.0


@dataclasses.dataclass(eq=False)
class StandState:
    """A stand sequence's state: where the feet stand, the scripted phases, the clock."""

    p_W_feet0: np.ndarray  # (4, 3) the four fixed footholds
    R_WB: np.ndarray  # the body's heading (yaw only), held throughout
    body_z: float  # the body's height, held throughout
    phases: list  # the scripted `_Phase`s
    t_s: float = 0.0
    lifted_leg: int | None = None  # the free leg this cycle (for tests and logs)
    done: bool = False


class StandController(Driven):
    """Scripted COG shifts and foot lifts on four fixed footholds."""

    def __init__(self, config: StandConfig = StandConfig(), params: LittleDogParams = LITTLEDOG):
        self.config = config
        self.params = params
        self.state: StandState | None = None

    # ----- the behaviour interface -----
    def start(self, estimate: StateEstimate) -> StandState:
        p_W_feet0 = estimate.p_W_feet.copy()
        R_WB = Rz(float(estimate.rpy[2]))
        offset_xy = (R_WB @ cog_B(self.params.q_home_all))[:2]  # COG from the body origin
        phases = self._plan(p_W_feet0, p_W_feet0[:, :2].mean(axis=0), offset_xy)
        return StandState(p_W_feet0, R_WB, float(estimate.p_WB[2]), phases)

    def step(self, state: StandState, estimate: StateEstimate) -> tuple[StandState, JointCommand]:
        ph, s = self._phase_at(state.phases, state.t_s)
        state.t_s += CONTROL_DT_S
        if ph is None:
            state.done = True
            ph, s = state.phases[-1], 1.0
        blend = min_jerk(s)
        body_xy = ph.body_from_xy + blend * (ph.body_to_xy - ph.body_from_xy)
        p_WB = np.array([body_xy[0], body_xy[1], state.body_z])
        feet = state.p_W_feet0.copy()
        stance = np.ones(4, dtype=bool)
        state.lifted_leg = ph.leg
        if ph.leg is not None:
            feet[ph.leg, 2] += ph.lift_from_m + blend * (ph.lift_to_m - ph.lift_from_m)
            stance[ph.leg] = False
        q, _ = feet_ik_W(p_WB, state.R_WB, feet)
        tau = None
        if self.config.feedforward:
            cog_W = p_WB + state.R_WB @ cog_B(q)
            tau = gravity_torques(q, state.R_WB, feet, stance, cog_W, self.params)
        return state, JointCommand(q_des=q, tau_ff=tau)

    def can_hand_over(self, state: StandState, estimate: StateEstimate) -> bool:
        """Between the scripted lifts, every foot in contact."""
        ph, _ = self._phase_at(state.phases, state.t_s)
        return (ph is None or ph.leg is None) and bool(np.all(estimate.contact))

    def telemetry_of(self, state: StandState) -> Telemetry:
        return Telemetry()

    def cycle_record(self, state: StandState) -> CycleRecord:
        lifted = state.lifted_leg
        return CycleRecord("hold" if lifted is None else "swing", state.t_s, lifted, 0)

    # ----- the Controller protocol the simulator drives: the state kept here -----
    @property
    def done(self) -> bool:
        return self.state is not None and self.state.done

    # ----- the script -----
    def _plan(
        self, p_W_feet0: np.ndarray, centre_xy: np.ndarray, cog_offset_xy: np.ndarray
    ) -> list[_Phase]:
        c = self.config
        body0 = centre_xy.copy()
        phases = [_Phase(c.settle_s, body0, body0)]
        here = body0
        for leg in WALK_CYCLE:
            others = [i for i in range(4) if i != leg]
            there = incenter(p_W_feet0[others, :2]) - cog_offset_xy
            phases += [
                _Phase(c.shift_s, here, there),
                _Phase(c.lift_s, there, there, int(leg), 0.0, c.lift_height_m),
                _Phase(c.hold_s, there, there, int(leg), c.lift_height_m, c.lift_height_m),
                _Phase(c.lower_s, there, there, int(leg), c.lift_height_m, 0.0),
            ]
            here = there
        phases.append(_Phase(c.shift_s, here, body0))
        return phases

    @staticmethod
    def _phase_at(phases: list[_Phase], t: float) -> tuple[_Phase | None, float]:
        for ph in phases:
            if t < ph.duration_s:
                return ph, t / ph.duration_s
            t -= ph.duration_s
        return None, 1.0
