"""Footstep planner: batched stance checks against their scalar oracles, planning behaviour,
statuses, pairs, trot, the background planner, determinism and speed."""

import dataclasses
import time

import numpy as np
import pytest

from roughdog.conventions import LEGS, TROT_PAIRS, WALK_CYCLE, Leg
from roughdog.planning.feasibility import CollisionSpec, knees_B, stance_checker
from roughdog.planning.footstep_cost import CostWeights
from roughdog.planning.footsteps import (
    FootstepConfig,
    FootstepPlanner,
    FootstepStatus,
    box_offsets,
    next_leg,
    separated_best,
)
from roughdog.planning.route import Route
from roughdog.planning.stance import body_pose_over, body_poses_over, home_feet_W
from roughdog.robot.kinematics import feet_positions_B
from roughdog.robot.params import LITTLEDOG
from roughdog.robot.transforms import Rx, Ry
from roughdog.robot.workspace import leg_workspaces
from roughdog.terrain import make_course
from roughdog.terrain.features import foothold_slope

FLAT = make_course("flat", height_m=0.05, seed=0)
R_FOOT = LITTLEDOG.foot_radius_m


def stance_on(course, centre_xy=(0.4, 0.0)):
    feet = home_feet_W(np.array(centre_xy), 0.0, 0.0)
    feet[:, 2] = course.height(feet[:, 0], feet[:, 1]) + R_FOOT
    return feet


def post_on_flat(xy_W, top_m):
    """FLAT with an 8 mm square post of height `top_m` centred at `xy_W`."""
    X, Y = np.meshgrid(FLAT.x_m, FLAT.y_m)
    post = (np.abs(X - xy_W[0]) < 0.004) & (np.abs(Y - xy_W[1]) < 0.004)
    return FLAT.with_heights(np.where(post, top_m, 0.0))


# ----------------------------------------------------------------------------- feasibility


def test_body_poses_match_stance_module():
    rng = np.random.default_rng(0)
    feet = home_feet_W(np.array([1.0, 0.2]), 0.0, 0.4) + rng.normal(0.0, 0.03, (20, 4, 3))
    feet[0, :, 2] += np.array([0.5, 0.5, -0.5, -0.5])  # steep: tilt clipped
    p, R = body_poses_over(feet, 0.4)
    for k in range(len(feet)):
        p0, R0 = body_pose_over(feet[k], 0.4)
        np.testing.assert_allclose(p[k], p0, atol=1e-12)
        np.testing.assert_allclose(R[k], R0, atol=1e-12)


def test_knees_match_forward_kinematics():
    rng = np.random.default_rng(1)
    q = LITTLEDOG.q_home_all + rng.uniform(-0.3, 0.3, (10, 4, 3))
    feet = np.stack([feet_positions_B(qi) for qi in q])
    ref = np.array(
        [
            [
                LITTLEDOG.p_B_hip(leg)
                + Rx(qi[i, 0])
                @ (LITTLEDOG.hip_ry_offset(leg) + Ry(qi[i, 1]) @ LITTLEDOG.knee_offset())
                for i, leg in enumerate(LEGS)
            ]
            for qi in q
        ]
    )
    np.testing.assert_allclose(knees_B(feet), ref, atol=1e-9)


def test_workspace_check_matches_leg_workspaces():
    rng = np.random.default_rng(2)
    chk = stance_checker()
    ws = leg_workspaces()
    p_B = np.stack([w.p_B_home for w in ws]) + rng.normal(0.0, 0.04, (200, 4, 3))
    ok = chk.in_workspace_B(p_B)
    ref = np.stack([ws[k].contains(p_B[:, k]) for k in range(4)], axis=1)
    np.testing.assert_array_equal(ok, ref)
    assert 0.1 < ok.mean() < 0.9


def test_collision_of_default_pose():
    chk = stance_checker()
    feet = stance_on(FLAT)[None]
    p, R = body_poses_over(feet, 0.0)
    assert not chk.collides(FLAT, p, R, feet)[0]
    X, Y = np.meshgrid(FLAT.x_m, FLAT.y_m)
    # Posts under the trunk's bottom and under the low end of a shin capsule (the lowest
    # checked point of the leg): a post that reaches within the clearance collides, one 1 cm
    # lower does not.
    p_B = (feet[0] - p[0]) @ R[0]
    knee_B = knees_B(p_B[None])[0, 1]  # FR
    shin_B = knee_B + 0.6 * (p_B[1] - knee_B)
    trunk_z = p[0, 2] - LITTLEDOG.body_box_half_m[2]
    r = LITTLEDOG.shin_capsule_radius_m
    for xy_B, top_m in [
        ((0.0, 0.0), trunk_z - 0.005),
        (shin_B[:2], p[0, 2] + shin_B[2] - r - 0.005),
    ]:
        x, y = p[0, :2] + np.asarray(xy_B)
        post = (np.abs(X - x) < 0.004) & (np.abs(Y - y) < 0.004)
        assert chk.collides(FLAT.with_heights(np.where(post, top_m + 0.002, 0.0)), p, R, feet)[0]
        low = FLAT.with_heights(np.where(post, top_m - 0.01, 0.0))
        assert not chk.collides(low, p, R, feet)[0]


def test_a_clearance_radius_makes_the_trunk_check_see_posts_between_its_points():
    wide = stance_checker(spec=CollisionSpec(body_radius_m=0.035))
    exact = stance_checker(spec=CollisionSpec(body_radius_m=0.0))
    feet = stance_on(FLAT)[None]
    p, R = body_poses_over(feet, 0.0)
    trunk_z = p[0, 2] - LITTLEDOG.body_box_half_m[2]

    def post_at(xy_B, top_m):
        return post_on_flat(p[0, :2] + np.asarray(xy_B), top_m)

    assert not wide.collides(FLAT, p, R, feet)[0]
    between = post_at((0.09, 0.02), trunk_z - 0.005)  # 3 cm from the nearest checked point
    assert not exact.collides(between, p, R, feet)[0]
    assert wide.collides(between, p, R, feet)[0]
    # Within the margin only: a post this far below the trunk is clear either way.
    low = post_at((0.09, 0.02), trunk_z - wide.spec.margin_m - 0.002)
    assert not wide.collides(low, p, R, feet)[0]


# ----------------------------------------------------------------------------- planning


def test_box_and_helpers():
    box = box_offsets(0.04, 0.03, 0.005)
    assert box.shape == (221, 2) and np.any(np.all(box == 0.0, axis=1))
    assert [next_leg(leg) for leg in WALK_CYCLE] == [Leg.FR, Leg.BL, Leg.FL, Leg.BR]
    p = np.array([[0.0, 0.0], [0.01, 0.0], [0.05, 0.0], [0.02, 0.0], [0.1, 0.0]])
    assert separated_best(p, 3, 0.03) == [0, 2, 4]


@pytest.mark.parametrize("leg", list(Leg))
def test_flat_ground_steps_to_nominal(leg):
    pl = FootstepPlanner(FLAT, Route.straight(FLAT))
    feet = stance_on(FLAT)
    res = pl.plan(feet, leg, horizon=1)
    assert res.status is FootstepStatus.OK and res.ok
    expected = (
        feet[:, :2].mean(axis=0)
        + np.array([pl.config.d_body_m, 0.0])
        + (feet[int(leg), :2] - feet[:, :2].mean(axis=0))
    )
    np.testing.assert_allclose(res.p_W_nominal[:2], expected, atol=1e-12)
    assert np.linalg.norm(res.p_W_target[:2] - expected) <= 0.0075  # nominal or a neighbour
    assert res.p_W_target[2] == pytest.approx(R_FOOT)
    assert res.n_evaluated == 221 and res.phi.shape == (25,)
    assert res.branch_legs == (leg,)


def test_horizon_three_branch_follows_walk_cycle():
    c = make_course("rocks", height_m=0.08, seed=1)
    # Without the slope limit, every node of this board has `branching` separated picks.
    pl = FootstepPlanner(c, Route.straight(c), config=FootstepConfig(max_slope_deg=None))
    feet = stance_on(c, (0.9, 0.0))
    res = pl.plan(feet, Leg.FR)
    assert res.ok and res.branch_legs == (Leg.FR, Leg.BL, Leg.FL)
    assert res.branch_p_W.shape == (3, 3) and res.n_evaluated == 221 * (1 + 3 + 9)
    np.testing.assert_array_equal(res.branch_p_W[0], res.p_W_target)
    again = pl.plan(feet, Leg.FR)  # deterministic
    np.testing.assert_array_equal(again.p_W_target, res.p_W_target)
    assert again.cost == res.cost


@pytest.mark.parametrize("rise_m", [0.04, -0.04])
def test_foot_keeps_off_an_edge(rise_m):
    X, _ = np.meshgrid(FLAT.x_m, FLAT.y_m)
    edge = 0.4 - 0.0667 + 0.05  # BR's nominal x
    course = FLAT.with_heights(np.where(X > edge, rise_m, 0.0))
    res = FootstepPlanner(course, Route.straight(course)).plan(stance_on(course), Leg.BR)
    assert res.ok and abs(res.p_W_target[0] - edge) >= 0.015


def test_no_feasible_is_a_status():
    route = Route(np.array([[0.0, 0.5], [2.0, 0.5]]))  # 0.5 m to the side of the feet
    feet = stance_on(FLAT)
    res = FootstepPlanner(FLAT, route).plan(feet, Leg.BR)
    assert res.status is FootstepStatus.NO_FEASIBLE and not res.ok
    np.testing.assert_array_equal(res.p_W_target, feet[int(Leg.BR)])
    assert res.cost == np.inf and np.isnan(res.phi).all()


def test_reach_from_start_is_stricter():
    c = make_course("rocks", height_m=0.108, seed=0)
    # No fallbacks (to colliding or to the gentlest spots): they pick within what is left.
    exact = dataclasses.replace(FootstepConfig(), relax_collision=False, max_slope_deg=None)
    loose = FootstepPlanner(c, Route.straight(c), config=exact)
    strict = FootstepPlanner(
        c, Route.straight(c), config=dataclasses.replace(exact, reach_from_start=True)
    )
    feet = stance_on(c, (1.2, 0.0))
    for leg in LEGS:
        a, b = loose.evaluate(feet, leg).feasible, strict.evaluate(feet, leg).feasible
        assert np.all(a | ~b)


def test_plan_pair_plans_from_the_first_step():
    pl = FootstepPlanner(FLAT, Route.straight(FLAT))
    feet = stance_on(FLAT)
    first, second = pl.plan_pair(feet)
    assert (first.leg, second.leg) == (Leg.BR, Leg.FR)
    after = feet.copy()
    after[int(Leg.BR)] = first.p_W_target
    np.testing.assert_array_equal(second.p_W_target, pl.plan(after, Leg.FR).p_W_target)


@pytest.mark.parametrize("pair", TROT_PAIRS)
def test_trot_pair_on_flat_ground(pair):
    pl = FootstepPlanner(FLAT, Route.straight(FLAT), weights=CostWeights.only(dist_nominal_m=1.0))
    feet = stance_on(FLAT)
    res = pl.plan_trot_pair(feet, pair)
    assert res.ok and res.legs == pair and res.p_W_targets.shape == (2, 3)
    for k, leg in enumerate(pair):
        np.testing.assert_allclose(
            res.p_W_targets[k], pl.nominal_foot(feet, leg, trot=True), atol=1e-12
        )


@pytest.mark.parametrize("terrain, height_m", [("rocks", 0.08), ("steps", 0.08), ("logs", 0.08)])
def test_walks_a_board_kinematically(terrain, height_m):
    """Teleporting feet to the plans crosses the board without a failed plan."""
    c = make_course(terrain, height_m=height_m, seed=0)
    pl = FootstepPlanner(c, Route.straight(c))
    feet = stance_on(c, c.start[:2])
    for k in range(200):
        if c.crossed_goal(feet[:, :2].mean(axis=0)):
            break
        res = pl.plan(feet, WALK_CYCLE[k % 4])  # the default branching search
        assert res.ok, (k, feet)
        feet[int(res.leg)] = res.p_W_target
    assert c.crossed_goal(feet[:, :2].mean(axis=0))


def test_plan_times():
    c = make_course("rocks", height_m=0.108, seed=0)
    pl = FootstepPlanner(c, Route.straight(c))
    feet = stance_on(c, (1.0, 0.0))
    out = {}
    for h in (1, 3):
        pl.plan(feet, Leg.BR, horizon=h)
        ts = []
        for _ in range(7 if h == 3 else 31):
            t0 = time.perf_counter()
            pl.plan(feet, Leg.BR, horizon=h)
            ts.append(time.perf_counter() - t0)
        out[h] = float(np.median(ts))
    print(f"plan time: horizon 1 {1e3 * out[1]:.2f} ms, horizon 3 {1e3 * out[3]:.1f} ms")
    assert out[1] < 0.01 and out[3] < 0.2  # generous: shared CI machines


def _steepness(c, p_W):
    """Each spot's steepness (rad), from first principles: the steepest grid step near it."""
    slope = foothold_slope(c, FootstepConfig().slope_radius_m)[c.nearest_cell(p_W[:, 0], p_W[:, 1])]
    return np.arctan(slope)


def test_no_foothold_on_ground_steeper_than_the_limit():
    c = make_course("rocks", height_m=0.105, seed=2)
    feet = stance_on(c, (1.0, 0.0))
    cfg = FootstepConfig()
    free = FootstepPlanner(
        c, Route.straight(c), config=dataclasses.replace(cfg, max_slope_deg=None)
    )
    limited = FootstepPlanner(c, Route.straight(c), config=cfg)
    limit = np.radians(30.0)
    for leg in LEGS:
        every = free.evaluate(feet, leg)
        kept = limited.evaluate(feet, leg)
        s = _steepness(c, kept.p_W)
        assert not (kept.feasible & ~every.feasible).any()  # the limit only removes spots
        if (every.feasible & (s <= limit)).any():
            assert (s[kept.feasible] <= limit).all()
            assert (kept.feasible == (every.feasible & (s <= limit))).all()
        res = limited.plan(feet, leg, horizon=1)
        assert _steepness(c, res.p_W_target[None])[0] <= max(limit, s[every.feasible].min())
    # Nothing is that gentle: the gentlest reachable spots are left, not none.
    strict = FootstepPlanner(
        c, Route.straight(c), config=dataclasses.replace(cfg, max_slope_deg=0.01)
    )
    every = free.evaluate(feet, Leg.FL)
    kept = strict.evaluate(feet, Leg.FL)
    s = _steepness(c, kept.p_W)
    assert kept.feasible.any()
    np.testing.assert_allclose(s[kept.feasible], s[every.feasible].min())
