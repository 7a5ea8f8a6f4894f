"""The one adapter that reads and writes MuJoCo arrays for the LittleDog.

Everything else in the project speaks (4, 3) leg-major arrays in the canonical leg order; this
class maps them to qpos/qvel/ctrl addresses and geom ids once, at construction.
"""

from __future__ import annotations

import mujoco
import numpy as np

from roughdog.conventions import LEGS
from roughdog.robot import mjcf


class Physics:
    """MjModel + MjData with named, leg-ordered accessors."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.data = mujoco.MjData(model)
        jid = lambda n: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)  # noqa: E731
        gid = lambda n: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, n)  # noqa: E731
        aid = lambda n: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n)  # noqa: E731
        names = [mjcf.joint_names(leg) for leg in LEGS]
        self.qpos_adr = np.array([[model.jnt_qposadr[jid(n)] for n in row] for row in names])
        self.qvel_adr = np.array([[model.jnt_dofadr[jid(n)] for n in row] for row in names])
        self.pd_adr = np.array([[aid(f"{n}_pd") for n in row] for row in names])
        self.ff_adr = np.array([[aid(f"{n}_ff") for n in row] for row in names])
        self.foot_geoms = np.array([gid(f"{leg.name}_foot") for leg in LEGS])
        self.trunk_geom = gid("trunk_geom")
        self.terrain_geom = gid("terrain")
        self.trunk_body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "trunk")
        self._geom_to_foot = {int(g): i for i, g in enumerate(self.foot_geoms)}
        self._wrench = np.zeros(6)

    # ----- time and stepping -----
    @property
    def time_s(self) -> float:
        return float(self.data.time)

    def step(self, n: int = 1) -> None:
        mujoco.mj_step(self.model, self.data, nstep=n)

    def forward(self) -> None:
        mujoco.mj_forward(self.model, self.data)

    # ----- placement (only before a trial starts) -----
    def place(self, p_WB: np.ndarray, quat_wxyz: np.ndarray, q: np.ndarray) -> None:
        self.data.qpos[:3] = p_WB
        self.data.qpos[3:7] = quat_wxyz
        self.data.qpos[self.qpos_adr] = q
        self.data.qvel[:] = 0.0
        self.data.ctrl[self.pd_adr] = q
        self.data.ctrl[self.ff_adr] = 0.0
        self.forward()

    # ----- commands -----
    def set_setpoints(self, q_des: np.ndarray, tau_ff: np.ndarray | None = None) -> None:
        self.data.ctrl[self.pd_adr] = q_des
        self.data.ctrl[self.ff_adr] = 0.0 if tau_ff is None else tau_ff

    def set_foot_friction(self, mu: np.ndarray) -> None:
        """Sliding friction of each foot geom (4,); the terrain's is zero, so the foot's rules."""
        self.model.geom_friction[self.foot_geoms, 0] = mu

    def push_body(self, f_W: np.ndarray) -> None:
        self.data.xfrc_applied[self.trunk_body, :3] = f_W

    # ----- true state (for the estimator and the referee, never for controllers) -----
    def body_position(self) -> np.ndarray:
        return self.data.qpos[:3].copy()

    def body_quat_wxyz(self) -> np.ndarray:
        return self.data.qpos[3:7].copy()

    def body_rotation(self) -> np.ndarray:
        return self.data.xmat[self.trunk_body].reshape(3, 3).copy()

    def body_velocity_W(self) -> np.ndarray:
        return self.data.qvel[:3].copy()

    def body_angular_velocity_B(self) -> np.ndarray:
        return self.data.qvel[3:6].copy()

    def joint_angles(self) -> np.ndarray:
        return self.data.qpos[self.qpos_adr].copy()

    def joint_rates(self) -> np.ndarray:
        return self.data.qvel[self.qvel_adr].copy()

    def joint_torques(self) -> np.ndarray:
        """Total actuator torque on each joint after the torque limit (Nm), (4, 3)."""
        return self.data.qfrc_actuator[self.qvel_adr].copy()

    def foot_positions_W(self) -> np.ndarray:
        """Foot sphere centres from MuJoCo's kinematics (m), (4, 3)."""
        return self.data.geom_xpos[self.foot_geoms].copy()

    def foot_contacts(self) -> tuple[np.ndarray, np.ndarray]:
        """(touching (4,) bool, force on each foot from the terrain in W (4, 3) N)."""
        touching = np.zeros(4, dtype=bool)
        force_W = np.zeros((4, 3))
        d = self.data
        for k in range(d.ncon):
            c = d.contact[k]
            g1, g2 = int(c.geom1), int(c.geom2)
            leg = self._geom_to_foot.get(g1, self._geom_to_foot.get(g2))
            if leg is None or self.terrain_geom not in (g1, g2):
                continue
            mujoco.mj_contactForce(self.model, d, k, self._wrench)
            frame = c.frame.reshape(3, 3)  # rows: normal, tangent1, tangent2 (contact frame)
            f = frame.T @ self._wrench[:3]  # force on geom2 from geom1, in W... sign below
            sign = 1.0 if g2 == int(self.foot_geoms[leg]) else -1.0
            force_W[leg] += sign * f
            touching[leg] = True
        return touching, force_W

    def trunk_touches_terrain(self) -> bool:
        d = self.data
        for k in range(d.ncon):
            c = d.contact[k]
            if {int(c.geom1), int(c.geom2)} == {self.trunk_geom, self.terrain_geom}:
                return True
        return False
