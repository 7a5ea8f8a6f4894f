"""The 500/100 Hz loop: placement, estimates, profiles, referee, determinism."""

import dataclasses

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.conventions import CONTROL_DT_S, GRAVITY_M_S2
from roughdog.robot.params import LITTLEDOG
from roughdog.robot.state import JointCommand
from roughdog.sim.profiles import PROFILES, get_profile
from roughdog.sim.simulator import Outcome, Simulator
from roughdog.terrain import make_course

FLAT = make_course("flat", height_m=0.05, seed=0)
HOME = JointCommand(LITTLEDOG.q_home_all)


def _hold(sim, n):
    est = sim.estimate()
    for _ in range(n):
        est = sim.cycle(HOME)
    return est


def test_robot_is_placed_at_the_start_standing_in_the_home_pose():
    sim = Simulator(FLAT)
    est = sim.estimate()
    np.testing.assert_allclose(est.p_WB[:2], FLAT.start[:2])
    np.testing.assert_allclose(est.q, LITTLEDOG.q_home_all)
    assert est.t_s == 0.0
    # Feet just above the ground, then it settles onto them.
    assert np.all(est.p_W_feet[:, 2] - LITTLEDOG.foot_radius_m > 0)
    est = _hold(sim, 100)
    assert np.all(est.contact)
    assert est.p_WB[2] > 0.13  # standing, not collapsed


def test_feet_carry_the_weight_and_the_estimate_matches_the_simulator_when_ideal():
    sim = Simulator(FLAT)
    est = _hold(sim, 150)
    weight = LITTLEDOG.total_mass_kg * GRAVITY_M_S2
    assert est.f_W_feet[:, 2].sum() == pytest.approx(weight, rel=0.01)
    np.testing.assert_allclose(est.f_W_feet[:, 2], weight / 4, rtol=0.05)  # symmetric stance
    ph = sim.physics
    np.testing.assert_allclose(est.p_WB, ph.body_position())
    np.testing.assert_allclose(est.q, ph.joint_angles())
    np.testing.assert_allclose(est.p_W_feet, ph.foot_positions_W(), atol=1e-5)


def test_physics_runs_at_500_hz_under_a_100_hz_controller():
    sim = Simulator(FLAT)
    assert sim.physics.model.opt.timestep == pytest.approx(0.002)
    sim.cycle(HOME)
    assert sim.physics.time_s == pytest.approx(CONTROL_DT_S)


def test_hw_profile_adds_noise_of_the_stated_size():
    sim = Simulator(FLAT, profile="hw", seed=4)
    _hold(sim, 100)
    ph = sim.physics
    err_p, err_q, err_att = [], [], []
    for _ in range(400):
        est = sim.estimate()
        err_p.append(est.p_WB - ph.body_position())
        err_q.append(est.q - ph.joint_angles())
        dR = ph.body_rotation().T @ est.R_WB
        err_att.append(np.arccos(np.clip((np.trace(dR) - 1) / 2, -1, 1)))
    assert np.std(err_p) == pytest.approx(0.002, rel=0.15)
    assert np.std(err_q) == pytest.approx(0.002, rel=0.15)
    # The angle of a 3-D Gaussian rotation vector has RMS sigma * sqrt(3).
    rms = np.sqrt(np.mean(np.square(err_att)))
    assert rms == pytest.approx(np.deg2rad(0.5) * np.sqrt(3), rel=0.15)


def test_hw_profile_draws_friction_per_patch_in_range():
    sim = Simulator(FLAT, profile="hw", seed=1)
    grid = sim.friction_grid
    assert grid.min() >= 0.6 and grid.max() <= 1.0 and grid.std() > 0.05
    mu = sim.physics.model.geom_friction[sim.physics.foot_geoms, 0]
    assert np.all((mu >= 0.6) & (mu <= 1.0))
    assert len(set(np.round(mu, 6))) > 1  # the four feet stand on different patches


def test_hw_latency_delays_commands_by_one_cycle():
    sim = Simulator(FLAT, profile="hw")
    other = JointCommand(LITTLEDOG.q_home_all + 0.1)
    sim.cycle(other)
    ctrl = sim.physics.data.ctrl[sim.physics.pd_adr]
    np.testing.assert_allclose(ctrl, LITTLEDOG.q_home_all)  # still the old set-point
    sim.cycle(HOME)
    np.testing.assert_allclose(sim.physics.data.ctrl[sim.physics.pd_adr], other.q_des)
    ideal = Simulator(FLAT)
    ideal.cycle(other)
    np.testing.assert_allclose(ideal.physics.data.ctrl[ideal.physics.pd_adr], other.q_des)


def test_same_seed_same_run_and_other_seed_other_run():
    def run(seed):
        sim = Simulator(make_course("rocks", height_m=0.064, seed=0), profile="hw", seed=seed)
        return np.array([sim.cycle(HOME).p_WB for _ in range(50)])

    np.testing.assert_array_equal(run(3), run(3))
    assert not np.array_equal(run(3), run(4))


class _Hold:
    done = False
    recoveries = 0

    def reset(self, estimate):
        pass

    def __call__(self, estimate):
        return HOME


def test_a_hard_side_push_tips_the_robot_over_and_is_refereed_as_a_fall():
    import dataclasses

    shove = dataclasses.replace(PROFILES["ideal"], name="shove", push=((0.3, 0.0, 60.0, 0.25),))
    rollout = Simulator(FLAT, profile=shove).run(_Hold(), time_limit_s=5.0)
    assert rollout.outcome is Outcome.FELL
    assert rollout.fall_reason
    assert rollout.time_s < 3.0


def test_trunk_on_the_ground_is_a_fall():
    sim = Simulator(FLAT)
    z_belly = LITTLEDOG.body_box_half_m[2]
    sim.physics.place(
        np.array([0.3, 0.0, z_belly - 0.002]), np.array([1.0, 0, 0, 0]), LITTLEDOG.q_home_all * 0
    )
    assert sim.fall_reason() == "trunk touched the terrain"


def test_goal_crossing_is_refereed():
    sim = Simulator(FLAT)
    assert not sim.crossed_goal()
    p = sim.physics.body_position()
    p[0] = FLAT.goal[0] + 0.01
    sim.physics.place(p, sim.physics.body_quat_wxyz(), LITTLEDOG.q_home_all)
    assert sim.crossed_goal()


def test_standing_still_times_out():
    rollout = Simulator(FLAT).run(_Hold(), time_limit_s=0.5)
    assert rollout.outcome is Outcome.TIMEOUT
    assert rollout.time_s == pytest.approx(0.5)
    assert rollout.qpos.shape == (50, Simulator(FLAT).physics.model.nq)


def test_a_run_accounts_for_its_physics_time_within_its_wall_time():
    sim = Simulator(FLAT)
    sim.run(_Hold(), time_limit_s=0.2)
    rollout = sim.run(_Hold(), time_limit_s=0.3)  # its own share, not the earlier run's
    assert 0.0 < rollout.physics_wall_s < rollout.wall_s
    assert rollout.physics_realtime_factor > rollout.realtime_factor


def test_push_profile_moves_the_robot():
    import dataclasses

    push = dataclasses.replace(PROFILES["ideal"], name="push", push=((0.2, 8.0, 0.0, 0.2),))
    sim = Simulator(FLAT, profile=push)
    x0 = sim.estimate().p_WB[0]
    est = _hold(sim, 60)
    assert est.p_WB[0] - x0 > 0.003


def test_unknown_profile_fails_listing_the_known():
    with pytest.raises(RoughdogError, match="ideal, hw"):
        get_profile("bumpy")


def test_servo_law_damps_the_velocity_error_when_a_desired_velocity_is_sent():
    """k (q_des - q) + b (qd_des - qd) + tau_ff, the SDK's PD law, within the torque limits."""
    import mujoco

    ph = Simulator(FLAT).physics
    rng = np.random.default_rng(3)
    qd = rng.uniform(-1.0, 1.0, (4, 3))
    ph.data.qvel[ph.qvel_adr] = qd
    q = ph.data.qpos[ph.qpos_adr].copy()
    q_des = q + rng.uniform(-0.02, 0.02, (4, 3))
    qd_des = rng.uniform(-1.0, 1.0, (4, 3))
    tau_ff = rng.uniform(-0.1, 0.1, (4, 3))
    kp, kd = np.array(LITTLEDOG.kp_nm_per_rad), np.array(LITTLEDOG.kd_nm_s_per_rad)
    for sent, expected_damping in ((None, -kd * qd), (qd_des, kd * (qd_des - qd))):
        ph.set_setpoints(q_des, tau_ff, sent)
        mujoco.mj_forward(ph.model, ph.data)
        applied = ph.data.actuator_force[ph.pd_adr] + ph.data.actuator_force[ph.ff_adr]
        np.testing.assert_allclose(applied, kp * (q_des - q) + expected_damping + tau_ff, atol=1e-9)


def _spike_by_fl_shin(above_bottom_m: float):
    """FLAT with a one-cell spike this far above FL's shin capsule's lowest point, as the
    robot stands at home (no shin touches the flat ground)."""
    ph = Simulator(FLAT).physics
    assert not ph.shin_contacts().any()
    g = ph.shin_geoms[0]
    axis = ph.data.geom_xmat[g].reshape(3, 3)[:, 2] * ph.model.geom_size[g, 1]
    end = ph.data.geom_xpos[g] - np.sign(axis[2]) * axis  # centre of the lower end cap
    bottom_z = end[2] - ph.model.geom_size[g, 0]
    X, Y = np.meshgrid(FLAT.x_m, FLAT.y_m)
    spike = (np.abs(X - end[0]) <= 0.0025) & (np.abs(Y - end[1]) <= 0.0025)
    return FLAT.with_heights(np.where(spike, bottom_z + above_bottom_m, 0.0))


@pytest.mark.parametrize("above_bottom_m, touches", [(0.003, True), (-0.003, False)])
def test_a_shin_touching_a_rock_is_logged(above_bottom_m, touches):
    sim = Simulator(_spike_by_fl_shin(above_bottom_m))
    np.testing.assert_array_equal(sim.physics.shin_contacts(), [touches, False, False, False])
    rollout = sim.run(_Hold(), time_limit_s=0.1)
    assert rollout.shin_contact.shape == (10, 4)
    assert rollout.shin_contact[:, 0].any() == touches and not rollout.shin_contact[:, 1:].any()


def test_without_shin_collisions_the_shins_pass_through_the_terrain_and_the_feet_do_not():
    course = _spike_by_fl_shin(0.003)
    profile = dataclasses.replace(get_profile("ideal"), shin_collisions=False)
    sim = Simulator(course, profile=profile)
    assert not sim.physics.shin_contacts().any()
    rollout = sim.run(_Hold(), time_limit_s=0.1)
    assert not rollout.shin_contact.any()
    assert rollout.contact[-5:].all()  # the four feet, settled, stand on the ground
    assert Simulator(course).physics.shin_contacts()[0]  # the world's own shins do touch
