"""The one adapter that reads and writes MuJoCo arrays for the LittleDog.

Everything else in the project speaks (4, 3) leg-major arrays in the canonical leg order; this
class maps them to qpos/qvel/ctrl addresses and geom ids once, at construction.
"""

from __future__ import annotations

import mujoco
import numpy as np

from roughdog.conventions import LEGS
from roughdog.robot import mjcf

WARNING_NAMES = tuple(
    sorted(
        (
            n.removeprefix("mjWARN_")
            for n, w in mujoco.mjtWarning.__members__.items()
            if n.startswith("mjWARN_")
        ),
        key=lambda n: int(mujoco.mjtWarning.__members__["mjWARN_" + n]),
    )
)


class Physics:
    """MjModel + MjData with named, leg-ordered accessors."""

    def __init__(self, model: mujoco.MjModel):
        if model.opt.cone != mujoco.mjtCone.mjCONE_ELLIPTIC:
            raise ValueError("Physics reads contact forces from elliptic friction cones")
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
        self._kv = -self.model.actuator_biasprm[self.pd_adr, 2]  # (4, 3) the servos' damping
        self.foot_geoms = np.array([gid(f"{leg.name}_foot") for leg in LEGS])
        self.trunk_geom = gid("trunk_geom")
        self.terrain_geom = gid("terrain")
        self.trunk_body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "trunk")
        self._foot_of_geom = np.full(model.ngeom, -1, dtype=int)
        self._foot_of_geom[self.foot_geoms] = np.arange(4)
        self.shin_geoms = np.array([gid(f"{leg.name}_shin") for leg in LEGS])
        self._shin_of_geom = np.full(model.ngeom, -1, dtype=int)
        self._shin_of_geom[self.shin_geoms] = np.arange(4)
        self._shin_collision_bits = (
            model.geom_contype[self.shin_geoms].copy(),
            model.geom_conaffinity[self.shin_geoms].copy(),
        )

    # ----- time and stepping -----
    @property
    def time_s(self) -> float:
        return float(self.data.time)

    def step(self, n: int = 1) -> None:
        mujoco.mj_step(self.model, self.data, nstep=n)

    def forward(self) -> None:
        mujoco.mj_forward(self.model, self.data)

    def blow_up(self) -> str:
        """Why the state is no longer physics ("" if it is): a NaN or Inf in the state, or a
        warning MuJoCo raised (it resets a diverged state by itself, which would hide it)."""
        d = self.data
        raised = np.flatnonzero(d.warning.number[: len(WARNING_NAMES)])
        if raised.size:
            return f"MuJoCo warning {WARNING_NAMES[raised[0]]} at t = {d.time:.3f} s"
        if not (np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()):
            return f"NaN or Inf in the state at t = {d.time:.3f} s"
        return ""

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
    def set_setpoints(
        self, q_des: np.ndarray, tau_ff: np.ndarray | None = None, qd_des: np.ndarray | None = None
    ) -> None:
        """The PD servos' set-points. MuJoCo's position actuator damps the joint velocity
        itself; a desired velocity enters as b qd_des on the feed-forward actuator, which makes
        the law b (qd_des - qd)."""
        self.data.ctrl[self.pd_adr] = q_des
        ff = np.zeros(self.ff_adr.shape) if tau_ff is None else np.asarray(tau_ff, dtype=float)
        if qd_des is not None:
            ff = ff + self._kv * np.asarray(qd_des, dtype=float)
        self.data.ctrl[self.ff_adr] = ff

    def set_foot_friction(self, mu: np.ndarray) -> None:
        """Sliding friction of each foot geom (4,); the terrain's is zero, so the foot's rules."""
        self.model.geom_friction[self.foot_geoms, 0] = mu

    def set_shin_collisions(self, on: bool) -> None:
        """Whether the shin capsules collide with anything (off: a counterfactual world for
        diagnosis; the feet and trunk still collide)."""
        contype, conaffinity = self._shin_collision_bits
        self.model.geom_contype[self.shin_geoms] = contype if on else 0
        self.model.geom_conaffinity[self.shin_geoms] = conaffinity if on else 0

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

    def cog_W(self) -> np.ndarray:
        """Whole-robot centre of mass from MuJoCo (m), (3,)."""
        return self.data.subtree_com[self.trunk_body].copy()

    def foot_positions_W(self) -> np.ndarray:
        """Foot sphere centres from MuJoCo's kinematics (m), (4, 3)."""
        return self.data.geom_xpos[self.foot_geoms].copy()

    def foot_contacts(self) -> tuple[np.ndarray, np.ndarray]:
        """(touching (4,) bool, force on each foot from the terrain in W (4, 3) N)."""
        touching = np.zeros(4, dtype=bool)
        force_W = np.zeros((4, 3))
        idx, legs, foot_is_2 = self._on_terrain(self._foot_of_geom)
        if idx.size == 0:
            return touching, force_W
        f_C = self._contact_forces(idx)  # force on geom2 from geom1, contact frame
        frames = self.data.contact.frame[idx].reshape(-1, 3, 3)  # rows: normal, tangents
        f_W = np.einsum("kji,kj->ki", frames, f_C) * np.where(foot_is_2, 1.0, -1.0)[:, None]
        np.add.at(force_W, legs, f_W)
        touching[legs] = True
        return touching, force_W

    def _contact_forces(self, idx: np.ndarray) -> np.ndarray:
        """Contact-frame forces (k, 3) of condim-3 contacts: an elliptic cone's rows are the
        normal and the two tangential forces (the world's cones are elliptic)."""
        adr = self.data.contact.efc_address[idx]
        out = np.zeros((idx.size, 3))
        ok = adr >= 0
        out[ok] = self.data.efc_force[adr[ok, None] + np.arange(3)]
        return out

    def shin_contacts(self) -> np.ndarray:
        """(4,) bool: whether each lower leg (its shin capsule, not the foot) touches the
        terrain: a leg leaning on a rock, which the walk's plans keep a margin from."""
        out = np.zeros(4, dtype=bool)
        out[self._on_terrain(self._shin_of_geom)[1]] = True
        return out

    def _on_terrain(self, leg_of_geom: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The contacts between the terrain and a leg's geom (`leg_of_geom`: geom -> leg, -1
        for none): (their indices, their legs, whether the leg's geom is the contact's geom2)."""
        con = self.data.contact
        g1, g2 = con.geom1, con.geom2
        leg1, leg2 = leg_of_geom[g1], leg_of_geom[g2]
        is_2 = (leg2 >= 0) & (g1 == self.terrain_geom)
        idx = np.flatnonzero(is_2 | ((leg1 >= 0) & (g2 == self.terrain_geom)))
        return idx, np.where(is_2[idx], leg2[idx], leg1[idx]), is_2[idx]

    def trunk_touches_terrain(self) -> bool:
        if self.data.ncon == 0:
            return False
        g1, g2 = self.data.contact.geom1, self.data.contact.geom2
        t, r = self.trunk_geom, self.terrain_geom
        return bool(np.any(((g1 == t) & (g2 == r)) | ((g1 == r) & (g2 == t))))
