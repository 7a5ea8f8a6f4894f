"""The production MJCF agrees with the independent kinematics and the parameters."""

import mujoco
import numpy as np

from roughdog.robot.cog import cog_W
from roughdog.robot.kinematics import feet_positions_W
from roughdog.robot.params import LITTLEDOG
from roughdog.robot.transforms import quat_wxyz_to_R
from roughdog.sim.physics import Physics
from roughdog.sim.world import build_model
from roughdog.terrain import make_course


def test_model_matches_kinematics_cog_mass_and_limits():
    ph = Physics(build_model(make_course("flat", height_m=0.05, seed=0)))
    m = ph.model
    rng = np.random.default_rng(0)
    lo, hi = LITTLEDOG.q_min_all, LITTLEDOG.q_max_all
    for _ in range(20):
        q = LITTLEDOG.q_home_all + rng.uniform(-0.4, 0.4, (4, 3))
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        p = rng.uniform(-0.5, 0.5, 3)
        ph.place(p, quat, q)
        R = quat_wxyz_to_R(quat)
        np.testing.assert_allclose(ph.foot_positions_W(), feet_positions_W(p, R, q), atol=1e-9)
        np.testing.assert_allclose(ph.cog_W(), cog_W(p, R, q), atol=1e-9)
    trunk = ph.trunk_body
    assert abs(m.body_subtreemass[trunk] - LITTLEDOG.total_mass_kg) < 1e-9
    jr = m.jnt_range[m.dof_jntid[ph.qvel_adr]]
    np.testing.assert_allclose(jr[..., 0], lo)
    np.testing.assert_allclose(jr[..., 1], hi)
    limits = m.jnt_actfrcrange[m.dof_jntid[ph.qvel_adr]][..., 1]
    np.testing.assert_allclose(limits, np.tile(LITTLEDOG.torque_limit_nm, (4, 1)))


def test_pd_servo_torque_is_clamped_to_the_motor_limit():
    ph = Physics(build_model(make_course("flat", height_m=0.05, seed=0)))
    ph.place(np.array([0.3, 0, 1.0]), np.array([1.0, 0, 0, 0]), LITTLEDOG.q_home_all)
    ph.set_setpoints(LITTLEDOG.q_home_all + 1.0, tau_ff=np.full((4, 3), 1.0))  # far off
    ph.step(1)
    tau = ph.joint_torques()
    np.testing.assert_allclose(np.abs(tau), np.tile(LITTLEDOG.torque_limit_nm, (4, 1)), rtol=1e-6)


def test_pd_gains_are_the_hardware_example_gains():
    ph = Physics(build_model(make_course("flat", height_m=0.05, seed=0)))
    m = ph.model
    kp = m.actuator_gainprm[ph.pd_adr, 0]
    kv = -m.actuator_biasprm[ph.pd_adr, 2]
    np.testing.assert_allclose(kp, np.tile(LITTLEDOG.kp_nm_per_rad, (4, 1)))
    np.testing.assert_allclose(kv, np.tile(LITTLEDOG.kd_nm_s_per_rad, (4, 1)))
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
