"""Route planner: values against an independently built shortest-path oracle, descents that
respect infinite cells and spend exactly their value, the body features against a per-cell
brute force, routes that take the cheap lane, clear errors, and the walker's drift replan."""

import math

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.csgraph import shortest_path

from roughdog import RoughdogError
from roughdog.conventions import Leg
from roughdog.planning.footstep_cost import CostWeights, terrain_features
from roughdog.planning.route_costs import disc_kernel, route_features
from roughdog.planning.route_planner import RouteConfig, RoutePlanner
from roughdog.planning.stance import home_feet_W, home_offsets_B
from roughdog.planning.value_function import ValueStatus, solve_values
from roughdog.terrain import HeightMap, make_course
from roughdog.terrain.features import feature_maps


def oracle_values(cost, goal, cell_m):
    """Bellman-Ford on a graph built cell by cell with plain loops."""
    ny, nx = cost.shape
    n = ny * nx
    g = sp.lil_matrix((n, n))
    for j in range(ny):
        for i in range(nx):
            for dj in (-1, 0, 1):
                for di in (-1, 0, 1):
                    jj, ii = j + dj, i + di
                    if (dj or di) and 0 <= jj < ny and 0 <= ii < nx:
                        if np.isfinite(cost[j, i]) and np.isfinite(cost[jj, ii]):
                            g[j * nx + i, jj * nx + ii] = (
                                math.hypot(dj, di) * cell_m * (cost[j, i] + cost[jj, ii]) / 2
                            )
    sources = np.flatnonzero(goal & np.isfinite(cost))  # a blocked goal cell is no goal
    d = shortest_path(g.tocsr(), method="BF", directed=True, indices=sources)
    return d.min(axis=0).reshape(ny, nx)


def random_cost(rng, shape, p_blocked=0.15):
    cost = rng.uniform(0.5, 3.0, shape)
    cost[rng.random(shape) < p_blocked] = np.inf
    return cost


@pytest.mark.parametrize("seed", range(4))
def test_values_equal_independent_shortest_paths(seed):
    rng = np.random.default_rng(seed)
    cost = random_cost(rng, (9, 13))
    goal = np.zeros(cost.shape, dtype=bool)
    goal[:, -1] = True
    vf = solve_values(cost, goal, cell_m=0.01)
    assert vf.status is ValueStatus.OK
    expect = oracle_values(cost, goal, 0.01)
    assert np.array_equal(np.isinf(vf.values), np.isinf(expect))
    fin = np.isfinite(expect)
    np.testing.assert_allclose(vf.values[fin], expect[fin], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_descent_avoids_infinite_cells_and_spends_its_value(seed):
    rng = np.random.default_rng(10 + seed)
    cost = random_cost(rng, (30, 40), p_blocked=0.25)
    goal = np.zeros(cost.shape, dtype=bool)
    goal[:, -1] = True
    vf = solve_values(cost, goal)
    starts = np.argwhere(np.isfinite(vf.values) & ~goal)
    for j, i in starts[rng.choice(len(starts), 20, replace=False)]:
        cells = vf.descend(int(j), int(i))
        assert goal[tuple(cells[-1])]
        assert np.isfinite(cost[cells[:, 0], cells[:, 1]]).all()
        steps = np.diff(cells, axis=0)
        assert np.abs(steps).max() <= 1  # 8-connected moves only
        c = cost[cells[:, 0], cells[:, 1]]
        spent = (np.hypot(*steps.T) * (c[1:] + c[:-1]) / 2).sum()
        assert spent == pytest.approx(vf.values[j, i], rel=1e-12)
    blocked = np.argwhere(~np.isfinite(vf.values))
    if len(blocked):
        assert vf.descend(*map(int, blocked[0])) is None


def test_no_reachable_goal_is_a_status():
    cost = np.ones((5, 5))
    cost[:, -1] = np.inf
    goal = np.zeros_like(cost, dtype=bool)
    goal[:, -1] = True
    assert solve_values(cost, goal).status is ValueStatus.NO_GOAL


def test_route_features_match_a_per_cell_brute_force():
    course = make_course("rocks", height_m=0.08, seed=1)
    rf = route_features(course)
    fm = feature_maps(course)
    res = course.resolution
    ker = disc_kernel(0.03 / res)
    r = ker.shape[0] // 2
    offs = np.argwhere(ker > 0) - r  # (row, col) offsets of the disc
    home = home_offsets_B()[:, :2]
    w = CostWeights()
    for j, i in [(80, 150), (60, 220), (100, 300)]:
        centre = rf.centre_of(j, i)
        mean = np.zeros(20)
        for leg in Leg:
            spot = centre + np.rint(home[int(leg)] / res) * res
            pts = spot + offs[:, ::-1] * res
            mean += terrain_features(fm, leg, pts, 0.0).mean(axis=0) / 4
        np.testing.assert_allclose(rf.mu[j, i, :20], mean, atol=1e-12)
        assert rf.mu[j, i, -1] == 1.0 and np.all(rf.mu[j, i, 20:24] == 0.0)
        assert rf.cost_map(w)[j, i] == pytest.approx(max(rf.mu[j, i] @ w.to_vector(), 1e-3))
    assert not rf.valid[0].any() and not rf.valid[:, -1].any()  # feet off the map


def lane_course(lane_y_m=0.15):
    """Flat ground with bumps everywhere except a smooth lane at y = lane_y_m."""
    rng = np.random.default_rng(3)
    ny, nx, res = 160, 440, 0.005
    y = -0.3975 + np.arange(ny) * res
    h = np.repeat(rng.uniform(0.0, 0.06, (ny // 4, nx // 4)), 4, axis=0).repeat(4, axis=1)
    h[:, :100] = 0.0
    h[:, 380:] = 0.0
    h[np.abs(y - lane_y_m) < 0.13, :] = 0.0  # wider than the stance and its feature windows
    return HeightMap(
        h,
        res,
        np.array([0.0025, -0.3975]),
        np.array([0.25, 0.0, 0.0]),
        np.array([1.95, 0.0]),
        terrain_id="lane",
        name="lane",
    )


def test_route_takes_the_smooth_lane_and_reaches_the_goal():
    course = lane_course()
    rp = RoutePlanner(course)
    route = rp.route_from(course.start[:2])
    mid = np.array([route.point_at(s) for s in np.linspace(0.6, 1.3, 8)])
    x = route.waypoints_xy[:, 0]
    assert np.all(np.abs(mid[:, 1] - 0.15) < 0.04)
    assert course.crossed_goal(route.waypoints_xy[-1])
    assert np.all(np.diff(x) > -1e-9)  # never turns back on this course
    straight = RoutePlanner(course, CostWeights.only(const=1.0)).route_from(course.start[:2])
    # distance only: straight ahead, on the cell row nearest to the start (half a cell off)
    assert np.abs(straight.waypoints_xy[:, 1]).max() <= course.resolution / 2 + 1e-9


def test_feature_counts_price_the_descent_at_its_value():
    course = make_course("rocks", height_m=0.08, seed=2)
    rp = RoutePlanner(course)
    p = course.start[:2]
    cells = rp.cells_from(p)
    counts = rp.features.path_counts(cells)
    assert counts @ rp.weights.to_vector() == pytest.approx(rp.value_at(p), rel=1e-9)


def test_unreachable_positions_are_clear_errors():
    course = make_course("rocks", height_m=0.08, seed=2)
    rp = RoutePlanner(course)
    with pytest.raises(RoughdogError, match="cannot be reached"):
        rp.route_from(np.array([5.0, 5.0]))
    with pytest.raises(RoughdogError, match="leaves the course"):
        rp.features.path_counts(np.array([[0.3, 0.0], [0.3, 0.5]]))


def test_walker_descends_anew_after_drifting():
    from roughdog.control.walk.config import WalkConfig
    from roughdog.control.walk.planner import WalkPlanner

    course = make_course("flat", height_m=0.05, seed=0)  # a straight route along y = 0
    wp = WalkPlanner(course, WalkConfig.of(route_replan_m=0.04))
    try:
        assert wp.route_planner is not None
        stance = home_feet_W(np.array([0.3, 0.0]), 0.01, 0.0)
        stance[:, 1] += wp.route.point_ahead(np.array([0.3, 0.0]), 0.0)[1]
        wp._follow_route(stance)
        assert wp.route_replans == 0
        stance[:, 1] += 0.06
        wp._follow_route(stance)
        assert wp.route_replans == 1
        _, near = wp.route.nearest(stance[:, :2].mean(axis=0))
        assert np.linalg.norm(near - stance[:, :2].mean(axis=0)) < 0.01
        assert wp.footsteps.route is wp.route
    finally:
        wp.close()


def test_route_config_smoothing_keeps_turns_gentle():
    course = make_course("rocks", height_m=0.08, seed=0, family="B")
    route = RoutePlanner(course, config=RouteConfig()).route_from(course.start[:2])
    s = np.arange(0.0, route.length_m, 0.02)
    heading = np.unwrap([route.heading_at(v) for v in s])
    assert np.abs(heading).max() < math.radians(30)


def test_smoothed_routes_never_enter_infinite_cells():
    """A wall of blocked cells with a gap: the rounded route must keep out of the wall."""
    import dataclasses

    course = make_course("flat", height_m=0.05, seed=0)
    rf = route_features(course)
    valid = rf.valid.copy()
    x = rf.centre_of(*np.indices(valid.shape))
    wall = (np.abs(x[..., 0] - 1.0) < 0.03) & (x[..., 1] < 0.1)  # gap above y = 0.1
    valid &= ~wall
    blocked = dataclasses.replace(rf, mu=rf.mu.copy(), valid=valid)
    rp = RoutePlanner(course, features=blocked)
    for y0 in (-0.15, 0.0, 0.05):
        route = rp.route_from(np.array([0.3, y0]))
        assert rp._enterable(route.waypoints_xy[:-1])  # the run past the goal is not planned
        near_wall = np.abs(route.waypoints_xy[:, 0] - 1.0) < 0.03
        assert np.all(route.waypoints_xy[near_wall, 1] >= 0.1 - 1e-9)
