"""What crosses the simulator/controller boundary: the state estimate and the joint command.

Plain numpy containers, so controllers are testable without a simulator. Shapes follow the
leg order FL, FR, BL, BR.
"""

from __future__ import annotations

import dataclasses
from typing import Protocol

import numpy as np


@dataclasses.dataclass(frozen=True)
class StateEstimate:
    """The robot's belief about itself at one 100 Hz control cycle (world frame W)."""

    t_s: float
    p_WB: np.ndarray  # (3,) body origin (centre of the hips), m
    R_WB: np.ndarray  # (3, 3) body orientation
    v_WB: np.ndarray  # (3,) body linear velocity in W, m/s
    w_B: np.ndarray  # (3,) body angular velocity in B, rad/s
    q: np.ndarray  # (4, 3) joint angles, rad
    qd: np.ndarray  # (4, 3) joint rates, rad/s
    p_W_feet: np.ndarray  # (4, 3) foot centres from the estimated pose and joint angles, m
    contact: np.ndarray  # (4,) bool, foot touching the terrain
    f_W_feet: np.ndarray  # (4, 3) contact force on each foot from the terrain, N

    @property
    def rpy(self) -> np.ndarray:
        """Roll, pitch, yaw (rad) of R_WB = Rz(yaw) Ry(pitch) Rx(roll)."""
        R = self.R_WB
        return np.array(
            [
                np.arctan2(R[2, 1], R[2, 2]),
                np.arcsin(np.clip(-R[2, 0], -1.0, 1.0)),
                np.arctan2(R[1, 0], R[0, 0]),
            ]
        )


@dataclasses.dataclass(frozen=True)
class JointCommand:
    """Set-points for the on-board PD servos; they hold until the next command.

    The servo law is the SDK's: k (q_des - q) + b (qd_des - qd) + tau_ff. `trunk_rest` says
    the behaviour means the trunk to rest on the terrain while this command holds (the static
    maneuvers balance partly on the body, as the paper's did): the referee then does not count
    the trunk's contact as a fall."""

    q_des: np.ndarray  # (4, 3) rad
    tau_ff: np.ndarray | None = None  # (4, 3) Nm feed-forward torque, added to the PD torque
    qd_des: np.ndarray | None = None  # (4, 3) rad/s desired joint velocities (None: zero)
    trunk_rest: bool = False


class Controller(Protocol):
    """What the simulator drives at 100 Hz: each cycle's state estimate in, joint set-points
    out. `done` says the behaviour has finished by itself (a stand sequence, say); walking
    controllers stay not-done and the referee ends the run at the goal line."""

    done: bool

    def reset(self, estimate: StateEstimate) -> None: ...

    def __call__(self, estimate: StateEstimate) -> JointCommand: ...
