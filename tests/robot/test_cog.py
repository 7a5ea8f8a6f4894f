"""Centre of gravity: symmetry, link COM geometry, frames (MuJoCo's subtree COM is compared in
test_kinematics.py on the same test model as the foot sites)."""

from __future__ import annotations

import numpy as np

from roughdog.conventions import LEGS
from roughdog.robot import transforms as tf
from roughdog.robot.cog import cog_B, cog_W, link_coms_B
from roughdog.robot.kinematics import feet_positions_B
from roughdog.robot.params import LITTLEDOG as P


def test_home_cog_is_centred_and_below_the_hips():
    c = cog_B(P.q_home_all)
    assert abs(c[0]) < 1e-12 and abs(c[1]) < 1e-12  # mirrored legs
    # Legs hang down: COG below the body origin but far above the feet.
    assert -0.02 < c[2] < 0.0


def test_cog_is_mass_weighted_mean_of_link_coms():
    rng = np.random.default_rng(0)
    m = np.array([P.hip_link.mass_kg, P.upper_link.mass_kg, P.lower_link.mass_kg])
    for q in rng.uniform(P.q_min_all, P.q_max_all, size=(20, 4, 3)):
        coms = link_coms_B(q)
        expected = (
            np.einsum("l,klx->x", m, coms) + P.body.mass_kg * np.array(P.body.com_m)
        ) / P.total_mass_kg
        np.testing.assert_allclose(cog_B(q), expected, atol=1e-15)


def test_lower_link_com_lies_on_the_knee_to_shin_axis():
    """With the lower link's COM on its z axis, it sits on the line knee -> knee + R e_z."""
    q = P.q_home_all
    coms = link_coms_B(q)
    feet = feet_positions_B(q)
    for leg in LEGS:
        i = int(leg)
        R = tf.Rx(q[i, 0]) @ tf.Ry(q[i, 1])
        knee = P.p_B_hip(leg) + tf.Rx(q[i, 0]) @ P.hip_ry_offset(leg) + R @ P.knee_offset()
        R_low = R @ tf.Ry(q[i, 2])
        np.testing.assert_allclose(coms[i, 2], knee + R_low @ P.lower_link.com_for(leg), atol=1e-15)
        np.testing.assert_allclose(feet[i], knee + R_low @ P.foot_offset(leg), atol=1e-15)


def test_cog_moves_with_the_body_pose():
    rng = np.random.default_rng(1)
    q = rng.uniform(P.q_min_all, P.q_max_all)
    p_WB = rng.normal(size=3)
    R_WB = tf.rpy_to_R(*rng.uniform(-1, 1, size=3))
    np.testing.assert_allclose(cog_W(p_WB, R_WB, q), p_WB + R_WB @ cog_B(q), atol=1e-15)
