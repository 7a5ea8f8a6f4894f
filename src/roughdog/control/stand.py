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

from roughdog.control.feedforward import gravity_torques
from roughdog.control.support import incenter, min_jerk
from roughdog.control.telemetry import Telemetry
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


class StandController:
    """Scripted COG shifts and foot lifts on four fixed footholds."""

    def __init__(self, config: StandConfig = StandConfig(), params: LittleDogParams = LITTLEDOG):
        self.config = config
        self.params = params
        self.done = False
        self.recoveries = 0
        self.lifted_leg: int | None = None  # for tests and logs

    def telemetry(self) -> Telemetry:
        return Telemetry(recoveries=self.recoveries)

    def reset(self, estimate: StateEstimate) -> None:
        self.done = False
        self._t = 0.0
        self.p_W_feet0 = estimate.p_W_feet.copy()
        yaw = float(estimate.rpy[2])
        self.R_WB = Rz(yaw)
        self.body_z = float(estimate.p_WB[2])
        centre = self.p_W_feet0[:, :2].mean(axis=0)
        self._cog_offset_xy = self._cog_offset(self.params.q_home_all)
        self.phases = self._plan(centre)

    def _cog_offset(self, q: np.ndarray) -> np.ndarray:
        """Horizontal offset of the whole-robot COG from the body origin, in W."""
        return (self.R_WB @ cog_B(q))[:2]

    def _plan(self, centre_xy: np.ndarray) -> list[_Phase]:
        c = self.config
        body0 = centre_xy.copy()
        phases = [_Phase(c.settle_s, body0, body0)]
        here = body0
        for leg in WALK_CYCLE:
            others = [i for i in range(4) if i != leg]
            target_cog = incenter(self.p_W_feet0[others, :2])
            there = target_cog - self._cog_offset_xy
            phases += [
                _Phase(c.shift_s, here, there),
                _Phase(c.lift_s, there, there, int(leg), 0.0, c.lift_height_m),
                _Phase(c.hold_s, there, there, int(leg), c.lift_height_m, c.lift_height_m),
                _Phase(c.lower_s, there, there, int(leg), c.lift_height_m, 0.0),
            ]
            here = there
        phases.append(_Phase(c.shift_s, here, body0))
        return phases

    def _phase_at(self, t: float) -> tuple[_Phase | None, float]:
        for ph in self.phases:
            if t < ph.duration_s:
                return ph, t / ph.duration_s
            t -= ph.duration_s
        return None, 1.0

    def __call__(self, estimate: StateEstimate) -> JointCommand:
        ph, s = self._phase_at(self._t)
        self._t += CONTROL_DT_S
        if ph is None:
            self.done = True
            ph, s = self.phases[-1], 1.0
        blend = min_jerk(s)
        body_xy = ph.body_from_xy + blend * (ph.body_to_xy - ph.body_from_xy)
        p_WB = np.array([body_xy[0], body_xy[1], self.body_z])
        feet = self.p_W_feet0.copy()
        stance = np.ones(4, dtype=bool)
        self.lifted_leg = ph.leg
        if ph.leg is not None:
            feet[ph.leg, 2] += ph.lift_from_m + blend * (ph.lift_to_m - ph.lift_from_m)
            stance[ph.leg] = False
        q, _ = feet_ik_W(p_WB, self.R_WB, feet)
        tau = None
        if self.config.feedforward:
            cog_W = p_WB + self.R_WB @ cog_B(q)
            tau = gravity_torques(q, self.R_WB, feet, stance, cog_W, self.params)
        return JointCommand(q_des=q, tau_ff=tau)
