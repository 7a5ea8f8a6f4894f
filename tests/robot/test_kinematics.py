"""Leg kinematics against the home-pose numbers, MuJoCo's own kinematics, and itself."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from roughdog.conventions import LEGS, Leg
from roughdog.robot import transforms as tf
from roughdog.robot.cog import cog_W
from roughdog.robot.kinematics import (
    feet_ik_B,
    feet_ik_W,
    feet_jacobians_B,
    feet_positions_B,
    feet_positions_W,
    foot_jacobian_B,
    foot_position_B,
    leg_constants,
    leg_ik_B,
    leg_ik_rows_B,
    lower_leg_rotations_B,
)
from roughdog.robot.params import LITTLEDOG as P


def _vec(v) -> str:
    return " ".join(f"{float(x):.17g}" for x in v)


def _inertial(link, leg: Leg) -> str:
    return (
        f'<inertial pos="{_vec(link.com_for(leg))}" mass="{link.mass_kg!r}" '
        f'diaginertia="{_vec(link.inertia_kg_m2)}"/>'
    )


def build_test_model() -> mujoco.MjModel:
    """Free-floating base with the four legs as chained hinge bodies, built from the params
    (independent of the production MJCF); a site at each foot centre."""
    legs = []
    for leg in LEGS:
        n = leg.name
        legs.append(f"""
      <body name="{n}_hip" pos="{_vec(P.p_B_hip(leg))}">
        <joint name="{n}_hip_rx" axis="1 0 0"/>{_inertial(P.hip_link, leg)}
        <body name="{n}_upper" pos="{_vec(P.hip_ry_offset(leg))}">
          <joint name="{n}_hip_ry" axis="0 1 0"/>{_inertial(P.upper_link, leg)}
          <body name="{n}_lower" pos="{_vec(P.knee_offset())}">
            <joint name="{n}_knee_ry" axis="0 1 0"/>{_inertial(P.lower_link, leg)}
            <site name="{n}_foot" pos="{_vec(P.foot_offset(leg))}"/>
          </body>
        </body>
      </body>""")
    body = P.body
    xml = f"""<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <body name="base">
      <freejoint/>
      <inertial pos="{_vec(body.com_m)}" mass="{body.mass_kg!r}" diaginertia="{_vec(body.inertia_kg_m2)}"/>
      {"".join(legs)}
    </body>
  </worldbody>
</mujoco>"""
    return mujoco.MjModel.from_xml_string(xml)


def _mj_state(model, p_WB, quat_wxyz, q):
    data = mujoco.MjData(model)
    data.qpos[:3] = p_WB
    data.qpos[3:7] = quat_wxyz
    data.qpos[7:] = np.asarray(q).ravel()
    mujoco.mj_forward(model, data)
    feet = np.stack([data.site(f"{leg.name}_foot").xpos.copy() for leg in LEGS])
    return feet, data.subtree_com[model.body("base").id].copy()


def _random_q(rng, n):
    return rng.uniform(P.q_min_all, P.q_max_all, size=(n, 4, 3))


def _random_pose(rng):
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    return rng.uniform(-1.0, 1.0, size=3), quat


def test_home_pose_feet_match_littledog_numbers():
    p = feet_positions_B(P.q_home_all)
    for leg in LEGS:
        expected = np.array([leg.fore_sign * 0.0667, leg.side_sign * 0.0735, -0.1354])
        np.testing.assert_allclose(p[int(leg)], expected, atol=1e-4)
        np.testing.assert_allclose(foot_position_B(P.q_home(leg), leg), p[int(leg)], atol=1e-15)


def test_fk_matches_mujoco_sites_and_cog_matches_subtree_com():
    model = build_test_model()
    rng = np.random.default_rng(1)
    # Fixed base at the origin first, then random base poses.
    for k, q in enumerate(_random_q(rng, 40)):
        p_WB, quat = (np.zeros(3), np.array([1.0, 0, 0, 0])) if k < 20 else _random_pose(rng)
        R_WB = tf.quat_wxyz_to_R(quat)
        feet_mj, com_mj = _mj_state(model, p_WB, quat, q)
        np.testing.assert_allclose(feet_positions_W(p_WB, R_WB, q), feet_mj, atol=1e-6)
        np.testing.assert_allclose(cog_W(p_WB, R_WB, q), com_mj, atol=1e-9)
    assert abs(float(model.body_subtreemass[model.body("base").id]) - P.total_mass_kg) < 1e-12


def test_lower_leg_orientation_matches_mujoco_bodies():
    model = build_test_model()
    data = mujoco.MjData(model)
    rng = np.random.default_rng(4)
    for q in _random_q(rng, 20):
        data.qpos[3:7] = [1.0, 0.0, 0.0, 0.0]
        data.qpos[7:] = q.ravel()
        mujoco.mj_kinematics(model, data)
        R = lower_leg_rotations_B(q)
        for leg in LEGS:
            R_mj = data.body(f"{leg.name}_lower").xmat.reshape(3, 3)
            np.testing.assert_allclose(R[int(leg)], R_mj, atol=1e-12)


def _branch_samples(rng, n):
    """Joint angles in the home knee branch, within limits, with the foot below the hip."""
    c = leg_constants()
    qs = []
    while len(qs) < n:
        q = np.empty((4, 3))
        q[:, 0] = rng.uniform(c.q_min[:, 0], c.q_max[:, 0])
        q[:, 1] = P.q_home_all[:, 1] + rng.uniform(-1.0, 1.0, size=4)
        delta = rng.uniform(0.05, np.pi - 0.05, size=4) * c.branch  # knee bend, away from straight
        q[:, 2] = c.b - c.a1 - delta
        within = ((q >= c.q_min) & (q <= c.q_max)).all()
        r = feet_positions_B(q) - c.p_B_hip
        wz = np.array([(tf.Rx(q[i, 0]).T @ r[i])[2] for i in range(4)])  # leg-plane height
        if within and (wz < -0.01).all():
            qs.append(q)
    return np.array(qs)


def test_ik_inverts_fk_in_the_knee_branch():
    rng = np.random.default_rng(2)
    for q in _branch_samples(rng, 300):
        p = feet_positions_B(q)
        q_ik, ok = feet_ik_B(p)
        assert ok.all()
        np.testing.assert_allclose(feet_positions_B(q_ik), p, atol=1e-9)
        np.testing.assert_allclose(q_ik, q, atol=1e-9)  # unique: branch and wz < 0 fixed
        for leg in LEGS:
            res = leg_ik_B(p[int(leg)], leg)
            assert res.ok and res.reason == "ok"
            np.testing.assert_allclose(res.q, q_ik[int(leg)], atol=1e-12)


def test_many_rows_of_one_leg_solve_as_the_single_leg_ik():
    rng = np.random.default_rng(4)
    qs = _branch_samples(rng, 60)
    for leg in LEGS:
        i = int(leg)
        p = np.array([feet_positions_B(q)[i] for q in qs])
        p = np.vstack([p, P.p_B_hip(leg) + np.array([0.0, 0.02, -0.25])])  # one out of reach
        q_rows, ok = leg_ik_rows_B(p, i)
        for row, q_row, good in zip(p, q_rows, ok):
            res = leg_ik_B(row, leg)
            assert good == res.ok
            np.testing.assert_allclose(q_row, res.q, atol=1e-12)
        assert ok[:-1].all() and not ok[-1]


def test_ik_world_frame_and_home_branch():
    rng = np.random.default_rng(3)
    p_WB, quat = _random_pose(rng)
    R_WB = tf.quat_wxyz_to_R(quat)
    q, ok = feet_ik_W(p_WB, R_WB, feet_positions_W(p_WB, R_WB, P.q_home_all))
    assert ok.all()
    np.testing.assert_allclose(q, P.q_home_all, atol=1e-9)
    assert (q[:2, 2] < 0).all() and (q[2:, 2] > 0).all()  # front knees q2 < 0, hind q2 > 0


def test_ik_failures_report_reasons_and_stay_finite():
    far = leg_ik_B(P.p_B_hip(Leg.FL) + np.array([0.0, 0.02, -0.25]), Leg.FL)
    assert not far.ok and "out of reach" in far.reason and np.isfinite(far.q).all()
    lo, hi = P.q_limits(Leg.FL)
    assert ((far.q >= lo) & (far.q <= hi)).all()
    # Within reach, but the roll it needs is past the hip_rx limit.
    c = leg_constants()
    q_bad = np.array([0.9, 1.0, -1.55])
    p_bad = foot_position_B(q_bad, Leg.FR)
    res = leg_ik_B(p_bad, Leg.FR)
    assert not res.ok and "hip_rx" in res.reason and "out of reach" not in res.reason
    assert np.isfinite(res.q).all() and abs(res.q[0]) == pytest.approx(c.q_max[1, 0])
    inside_axis = leg_ik_B(P.p_B_hip(Leg.BR), Leg.BR)
    assert not inside_axis.ok and np.isfinite(inside_axis.q).all()
    q, ok = feet_ik_B(np.stack([P.p_B_hip(leg) + [0, 0, -0.3] for leg in LEGS]))
    assert not ok.any() and np.isfinite(q).all()


def test_jacobian_matches_central_differences():
    rng = np.random.default_rng(4)
    h = 1e-6
    for q in _random_q(rng, 30):
        J = feet_jacobians_B(q)
        for leg in LEGS:
            i = int(leg)
            J_fd = np.empty((3, 3))
            for j in range(3):
                dq = np.zeros(3)
                dq[j] = h
                J_fd[:, j] = (foot_position_B(q[i] + dq, leg) - foot_position_B(q[i] - dq, leg)) / (
                    2 * h
                )
            np.testing.assert_allclose(J[i], J_fd, atol=1e-9)
            np.testing.assert_allclose(foot_jacobian_B(q[i], leg), J[i], atol=1e-15)


def test_quaternion_and_rpy_round_trips():
    rng = np.random.default_rng(5)
    for _ in range(200):
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        quat *= np.sign(quat[0])
        R = tf.quat_wxyz_to_R(quat)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(tf.R_to_quat_wxyz(R), quat, atol=1e-12)
        mj = np.empty(9)
        mujoco.mju_quat2Mat(mj, quat)
        np.testing.assert_allclose(R, mj.reshape(3, 3), atol=1e-12)
        rpy = rng.uniform([-np.pi, -np.pi / 2 + 1e-3, -np.pi], [np.pi, np.pi / 2 - 1e-3, np.pi])
        R2 = tf.rpy_to_R(*rpy)
        np.testing.assert_allclose(R2, tf.Rz(rpy[2]) @ tf.Ry(rpy[1]) @ tf.Rx(rpy[0]), atol=1e-12)
        np.testing.assert_allclose(tf.R_to_rpy(R2), rpy, atol=1e-9)
        np.testing.assert_allclose(tf.quat_wxyz_to_rpy(tf.rpy_to_quat_wxyz(*rpy)), rpy, atol=1e-9)
    # Gimbal lock keeps R.
    R3 = tf.rpy_to_R(0.3, np.pi / 2, -0.2)
    np.testing.assert_allclose(tf.rpy_to_R(*tf.R_to_rpy(R3)), R3, atol=1e-12)


def test_pose_helpers_invert():
    rng = np.random.default_rng(6)
    p_WB, quat = _random_pose(rng)
    R_WB = tf.quat_wxyz_to_R(quat)
    pts = rng.normal(size=(5, 3))
    p_W = tf.transform_points(p_WB, R_WB, pts)
    np.testing.assert_allclose(tf.inverse_transform_points(p_WB, R_WB, p_W), pts, atol=1e-12)
    p_BW, R_BW = tf.invert_pose(p_WB, R_WB)
    np.testing.assert_allclose(tf.transform_points(p_BW, R_BW, p_W), pts, atol=1e-12)
    np.testing.assert_allclose(tf.transform_points(p_WB, R_WB, pts[0]), p_W[0], atol=1e-15)


def test_so3_exp_and_log_are_inverse_and_match_rodrigues_by_scipy():
    from scipy.spatial.transform import Rotation

    from roughdog.robot.transforms import exp_so3, log_so3

    rng = np.random.default_rng(3)
    for _ in range(50):
        axis = rng.normal(size=3)
        r = axis / np.linalg.norm(axis) * rng.uniform(0.0, 3.0)  # angles below pi
        R = exp_so3(r)
        np.testing.assert_allclose(R, Rotation.from_rotvec(r).as_matrix(), atol=1e-12)
        np.testing.assert_allclose(log_so3(R), r, atol=1e-9)


def test_batched_so3_log_matches_scipy_including_the_identity():
    from scipy.spatial.transform import Rotation

    from roughdog.robot.transforms import log_so3_batch

    rng = np.random.default_rng(5)
    axes = rng.normal(size=(40, 3))
    r = axes / np.linalg.norm(axes, axis=1, keepdims=True) * rng.uniform(0.0, 3.0, (40, 1))
    r[0] = 0.0
    np.testing.assert_allclose(log_so3_batch(Rotation.from_rotvec(r).as_matrix()), r, atol=1e-9)
