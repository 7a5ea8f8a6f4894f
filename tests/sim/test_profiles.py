"""Disturbance profiles: random pushes and slippery patches mean what they say, leave the
other profiles' trials as they were, and every option a campaign may set is range-checked."""

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.robot.params import LITTLEDOG
from roughdog.robot.state import JointCommand
from roughdog.sim.profiles import PROFILES, RandomPushes, get_profile, profile_variant
from roughdog.sim.simulator import Simulator
from roughdog.terrain import make_course

FLAT = make_course("flat", height_m=0.05, seed=0)
ROCKS = make_course("rocks", height_m=0.064, seed=0)
HOME = JointCommand(LITTLEDOG.q_home_all)


def _com_velocity_W(sim) -> np.ndarray:
    """The whole robot's centre-of-mass velocity now (MuJoCo's, recomputed from qvel)."""
    ph = sim.physics
    mujoco.mj_forward(ph.model, ph.data)
    mujoco.mj_subtreeVel(ph.model, ph.data)
    return ph.data.subtree_linvel[ph.trunk_body].copy()


# ----- pushes -----
def test_a_push_changes_the_robots_velocity_by_force_times_duration_over_its_mass():
    """Floating without gravity, only the pushes act on the whole robot: at each drawn push
    its velocity jumps by F dt / m in the push's direction and stays put in between; the
    trunk's own velocity jumps by about as much."""
    f_n, m_kg = 6.0, LITTLEDOG.total_mass_kg
    profile = profile_variant({"base": "ideal", "push_force_n": f_n, "push_interval_s": 0.5})
    sim = Simulator(FLAT, profile=profile, seed=3)
    ph = sim.physics
    assert float(np.sum(ph.model.body_mass)) == pytest.approx(m_kg)
    ph.model.opt.gravity[:] = 0.0
    ph.place(ph.body_position() + [0.0, 0.0, 0.5], ph.body_quat_wxyz(), LITTLEDOG.q_home_all)
    t, v_com, v_trunk = [], [], []
    for _ in range(300):
        t.append(ph.time_s)
        sim.cycle(HOME)
        v_com.append(_com_velocity_W(sim))
        v_trunk.append(ph.body_velocity_W())
    t, v_com, v_trunk = np.array(t), np.array(v_com), np.array(v_trunk)
    pushes = [p for p in sim.random_pushes if p[0] + p[3] < t[-1] - 0.05]
    assert len(pushes) >= 3
    pushed = np.zeros(len(t), dtype=bool)
    for t0, fx, fy, dur in pushes:
        assert math.hypot(fx, fy) == pytest.approx(f_n) and dur == 0.1
        on = np.flatnonzero((t >= t0) & (t < t0 + dur))
        assert len(on) == 10  # ten 10 ms cycles
        pushed[on] = True
        before, after = on[0] - 1, on[-1]
        dv_expected = np.array([fx, fy, 0.0]) * dur / m_kg
        np.testing.assert_allclose(v_com[after] - v_com[before], dv_expected, atol=1e-5)
        dv_trunk = v_trunk[after + 3, :2] - v_trunk[before, :2]
        np.testing.assert_allclose(dv_trunk, dv_expected[:2], rtol=0.05, atol=0.002)
    quiet = ~pushed & (t > pushes[0][0]) & (t < pushes[-1][0])
    steps = np.linalg.norm(np.diff(v_com, axis=0), axis=1)[quiet[1:] & quiet[:-1]]
    assert steps.max() < 1e-5  # nothing else changes the robot's momentum


def test_on_the_ground_a_push_moves_the_trunk_its_way():
    profile = profile_variant({"base": "hw", "push_force_n": 8.0, "push_interval_s": 1.0})
    sim = Simulator(FLAT, profile=profile, seed=1)
    t, v = [], []
    for _ in range(300):
        t.append(sim.physics.time_s)
        v.append(sim.cycle(HOME).v_WB[:2])
    t, v = np.array(t), np.array(v)
    pushes = [p for p in sim.random_pushes if p[0] + 0.2 < t[-1]]
    assert pushes
    for t0, fx, fy, dur in pushes:
        on = np.flatnonzero((t >= t0) & (t < t0 + dur))
        u = np.array([fx, fy]) / 8.0
        dv = (v[on[-1]] - v[on[0] - 1]) @ u
        # The feet's friction takes part of the impulse; the trunk still goes the push's way.
        assert 0.2 * 8.0 * dur / LITTLEDOG.total_mass_kg < dv < 8.0 * dur / LITTLEDOG.total_mass_kg


def test_push_times_are_a_renewal_process_of_the_stated_mean_interval_and_random_directions():
    profile = dataclasses.replace(get_profile("ideal"), push_force_n=4.0, push_interval_s=0.5)
    pushes = np.array(RandomPushes(profile, np.random.default_rng(0)).drawn_until(2000.0))
    gaps = np.diff(pushes[:, 0])
    assert pushes[0, 0] >= 0.1 and gaps.min() >= 0.1  # never overlapping
    assert gaps.mean() == pytest.approx(0.5, rel=0.05)
    np.testing.assert_allclose(np.hypot(pushes[:, 1], pushes[:, 2]), 4.0)
    angle = np.arctan2(pushes[:, 2], pushes[:, 1])
    assert abs(np.mean(np.exp(1j * angle))) < 0.05  # no preferred direction
    assert np.all(pushes[:, 3] == 0.1)


def test_pushes_are_the_same_for_a_seed_and_differ_between_seeds():
    profile = profile_variant({"base": "hw", "push_force_n": 6, "push_interval_s": 0.3})

    def run(seed):
        sim = Simulator(ROCKS, profile=profile, seed=seed)
        p = np.array([sim.cycle(HOME).p_WB for _ in range(100)])
        return p, list(sim.random_pushes)

    (p3, pushes3), (p3_again, pushes3_again), (p4, pushes4) = run(3), run(3), run(4)
    np.testing.assert_array_equal(p3, p3_again)
    assert pushes3 == pushes3_again and pushes3 != pushes4
    assert not np.array_equal(p3, p4)


def test_an_interval_no_longer_than_the_push_is_refused():
    profile = dataclasses.replace(get_profile("ideal"), push_force_n=4.0, push_interval_s=0.1)
    with pytest.raises(RoughdogError, match="push_interval_s"):
        Simulator(FLAT, profile=profile)
    with pytest.raises(RoughdogError, match="push_interval_s .* must exceed push_duration_s"):
        profile_variant({"push_force_n": 4, "push_duration_s": 0.5, "push_interval_s": 0.5})


# ----- slippery patches -----
def _foot_friction(sim) -> np.ndarray:
    return sim.physics.model.geom_friction[sim.physics.foot_geoms, 0].copy()


@pytest.mark.parametrize("base", ["hw", "ideal"])
def test_when_every_patch_is_slippery_every_foot_has_friction_0_3(base):
    sim = Simulator(ROCKS, profile=profile_variant({"base": base, "slip_fraction": 1}), seed=2)
    assert np.all(sim.friction_grid == 0.3)
    np.testing.assert_array_equal(_foot_friction(sim), 0.3)
    for _ in range(50):
        sim.cycle(HOME)
        np.testing.assert_array_equal(_foot_friction(sim), 0.3)


def test_slippery_patches_are_the_stated_share_and_leave_the_other_patches_as_hw_drew_them():
    hw = Simulator(ROCKS, profile="hw", seed=5)._friction_grid
    slip = Simulator(
        ROCKS,
        profile=profile_variant({"base": "hw", "slip_fraction": 0.25, "slip_friction": 0.2}),
        seed=5,
    )._friction_grid
    slippery = slip != hw
    assert slippery.sum() == round(0.25 * hw.size)
    assert np.all(slip[slippery] == 0.2)
    # On the robot's own friction (ideal), the other patches have the robot's friction.
    own = Simulator(ROCKS, profile=profile_variant({"slip_fraction": 0.25}), seed=5)._friction_grid
    np.testing.assert_array_equal(own, np.where(slippery, 0.3, LITTLEDOG.foot_friction))
    other_seed = Simulator(ROCKS, profile=profile_variant({"slip_fraction": 0.25}), seed=6)
    assert not np.array_equal(other_seed._friction_grid, own)


# ----- the profiles that were there before are unchanged -----
def test_hw_friction_is_the_trials_first_draw_and_ideal_keeps_the_robots_own():
    sim = Simulator(ROCKS, profile="hw", seed=7)
    grid = sim.friction_grid
    np.testing.assert_array_equal(grid, np.random.default_rng(7).uniform(0.6, 1.0, grid.shape))
    ideal = Simulator(ROCKS, profile="ideal")
    assert ideal._friction_grid is None and ideal._random_pushes is None
    np.testing.assert_array_equal(_foot_friction(ideal), LITTLEDOG.foot_friction)


def test_the_faults_leave_the_trials_other_draws_as_they_were():
    """hw with pushes runs exactly as hw until the first push; with slippery patches, the
    state-estimate noise is drawn exactly as under hw."""

    def estimates(profile, n):
        sim = Simulator(ROCKS, profile=profile, seed=3)
        out = [sim.estimate()] + [sim.cycle(HOME) for _ in range(n)]
        return sim, np.array([np.concatenate([e.p_WB, e.q.ravel()]) for e in out])

    _, hw = estimates("hw", 100)
    pushed, with_pushes = estimates(
        profile_variant({"base": "hw", "push_force_n": 8, "push_interval_s": 0.5}), 100
    )
    first = pushed._random_pushes.pushes[0][0]
    k = int(np.ceil(first / 0.01))  # estimates before the first pushed cycle's end
    assert 1 < k < 100
    np.testing.assert_array_equal(with_pushes[: k + 1], hw[: k + 1])
    assert not np.array_equal(with_pushes, hw)
    zero = profile_variant({"base": "hw", "push_force_n": 0, "slip_fraction": 0})
    np.testing.assert_array_equal(estimates(zero, 100)[1], hw)
    # The noise comes from the same stream: the estimate minus the truth is the same at t = 0.
    noise = []
    for profile in ("hw", profile_variant({"base": "hw", "slip_fraction": 0.5})):
        sim = Simulator(ROCKS, profile=profile, seed=3)
        noise.append(sim.estimate().p_WB - sim.physics.body_position())
    np.testing.assert_array_equal(noise[0], noise[1])


# ----- validation of campaign variants -----
def test_a_variant_takes_every_option_and_names_itself_after_them():
    p = profile_variant(
        {
            "base": "hw",
            "push_force_n": 6,
            "push_duration_s": 0.2,
            "push_interval_s": 3,
            "slip_fraction": 0.1,
            "slip_friction": 0.25,
        }
    )
    assert dataclasses.replace(p, name="hw") == dataclasses.replace(
        PROFILES["hw"],
        push_force_n=6.0,
        push_duration_s=0.2,
        push_interval_s=3.0,
        slip_fraction=0.1,
        slip_friction=0.25,
    )
    assert isinstance(p.push_force_n, float)
    assert p.name == (
        "hw,push_duration_s=0.2,push_force_n=6,push_interval_s=3,"
        "slip_fraction=0.1,slip_friction=0.25"
    )


@pytest.mark.parametrize(
    "key, value",
    [
        ("friction_patch_m", 0.01),
        ("friction_patch_m", 10),
        ("friction_range", [5, 5]),
        ("friction_range", [0.01, 0.02]),
        ("friction_range", []),
        ("noise_position_m", 0.05),
        ("noise_attitude_rad", 0.2),
        ("noise_joint_rad", 0),
        ("latency_cycles", 50),
        ("push_force_n", 100),
        ("push_force_n", 0),
        ("push_duration_s", 2),
        ("push_interval_s", 1000),
        ("slip_fraction", 0),
        ("slip_fraction", 1.0),
        ("slip_friction", 5),
        ("shin_collisions", False),
    ],
)
def test_values_at_the_ends_of_their_ranges_are_taken(key, value):
    profile_variant({"base": "hw", key: value})


@pytest.mark.parametrize(
    "key, value",
    [
        ("friction_patch_m", 1e-9),
        ("friction_patch_m", 0),
        ("friction_patch_m", -0.1),
        ("friction_patch_m", 10.5),
        ("friction_patch_m", math.nan),
        ("friction_patch_m", math.inf),
        ("friction_patch_m", True),
        ("friction_patch_m", "0.1"),
        ("friction_range", [1e300, 1e300]),
        ("friction_range", [0, 1]),
        ("friction_range", [0.9, 0.5]),
        ("friction_range", [0.5, math.inf]),
        ("friction_range", [math.nan, 1]),
        ("friction_range", [True, 1]),
        ("friction_range", [0.9]),
        ("friction_range", 0.9),
        ("friction_range", [0.5, 5.5]),
        ("noise_position_m", 0.06),
        ("noise_position_m", -0.001),
        ("noise_position_m", math.nan),
        ("noise_attitude_rad", 0.3),
        ("noise_attitude_rad", math.inf),
        ("noise_joint_rad", 0.21),
        ("noise_joint_rad", False),
        ("latency_cycles", 51),
        ("latency_cycles", -1),
        ("latency_cycles", 0.5),
        ("latency_cycles", True),
        ("latency_cycles", 10**9),
        ("push_force_n", 101),
        ("push_force_n", -1),
        ("push_force_n", math.nan),
        ("push_force_n", math.inf),
        ("push_force_n", True),
        ("push_force_n", [6]),
        ("push_duration_s", 0),
        ("push_duration_s", -0.1),
        ("push_duration_s", 3),
        ("push_duration_s", math.nan),
        ("push_interval_s", 0),
        ("push_interval_s", 1e4),
        ("push_interval_s", math.inf),
        ("slip_fraction", 1.1),
        ("slip_fraction", -0.1),
        ("slip_fraction", math.nan),
        ("slip_fraction", True),
        ("slip_friction", 0),
        ("slip_friction", 6),
        ("slip_friction", math.nan),
        ("shin_collisions", 0),
        ("shin_collisions", "yes"),
    ],
)
def test_out_of_range_wrongly_typed_or_not_finite_values_are_refused_naming_the_key(key, value):
    with pytest.raises(RoughdogError, match=f"profile: {key} must be") as info:
        profile_variant({"base": "hw", key: value})
    assert "\n" not in str(info.value)


def test_unknown_keys_are_listed_with_the_known():
    with pytest.raises(
        RoughdogError, match="unknown keys 'lag', 'wind'; known: base, friction_range"
    ) as info:
        profile_variant({"base": "hw", "lag": 1, "wind": 2, "latency_cycles": 0})
    assert "slip_fraction" in str(info.value)
    with pytest.raises(RoughdogError, match="unknown profile"):
        profile_variant({"base": "mars"})
