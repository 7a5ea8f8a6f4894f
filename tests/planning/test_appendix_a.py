"""Paper Appendix A: the myopic footstep rule converges to a staggered gait, checked two ways.

(a) From the appendix's matrices. x (4,) are the feet's x positions in the order (FL, FR, BL,
    BR); Abar centres x; A_i sets foot i to the mean of the four; b_i adds d + (home offset).
    The walk cycle BR, FR, BL, FL is x -> Abar(A0 Abar(A2 Abar(A1 Abar(A3 Abar x + b3) + b1)
    + b2) + b0). The paper's "sigma_1(A*) ~ 0.2265" is the largest singular value of the
    *centred* cycle matrix A* = Abar A0 Abar A2 Abar A1 Abar A3 Abar: the worst-case one-cycle
    shrink factor of the deviation from x* (Euclidean norm). The asymptotic per-cycle rate is
    A*'s spectral radius, ~0.170 (smaller); the uncentred product A0 A2 A1 A3 has sigma_1 > 1
    (it also carries the common translation).
(b) By running the real FootstepPlanner on flat ground with a cost reduced to the distance
    from the nominal spot (the nominal spot is on the search grid, so the planner steps exactly
    to centre + d + home offset): the relative x positions reach x* and the one-cycle shrink
    from the worst-case start (A*'s top right singular vector) is 0.2265 (0.25 for trot pairs).
"""

import dataclasses

import numpy as np
import pytest

from roughdog.conventions import TROT_PAIRS, WALK_CYCLE
from roughdog.planning.footstep_cost import CostWeights
from roughdog.planning.footsteps import FootstepConfig, FootstepPlanner
from roughdog.planning.route import Route
from roughdog.planning.stance import home_feet_W, home_offsets_B
from roughdog.terrain import make_course

I4 = np.eye(4)
ABAR = I4 - 0.25


def set_to_mean(*rows: int) -> np.ndarray:
    A = I4.copy()
    A[list(rows)] = 0.25
    return A


def walk_cycle_map(d: float, x_h: float) -> tuple[np.ndarray, np.ndarray]:
    """(A*, b*) of one BR, FR, BL, FL cycle: x_next = A* x + b* (centred)."""
    home = np.array([x_h, x_h, -x_h, -x_h])
    A, b = ABAR, np.zeros(4)
    for leg in WALK_CYCLE:
        i = int(leg)
        bi = np.zeros(4)
        bi[i] = d + home[i]
        A, b = ABAR @ set_to_mean(i) @ A, ABAR @ (set_to_mean(i) @ b + bi)
    return A, b


def trot_cycle_map(d: float, x_h: float) -> tuple[np.ndarray, np.ndarray]:
    home = np.array([x_h, x_h, -x_h, -x_h])
    A, b = ABAR, np.zeros(4)
    for pair in TROT_PAIRS:
        rows = [int(leg) for leg in pair]
        bi = np.zeros(4)
        bi[rows] = d + home[rows]
        A, b = ABAR @ set_to_mean(*rows) @ A, ABAR @ (set_to_mean(*rows) @ b + bi)
    return A, b


def walk_fixed_point(d, x_h):
    return np.array([3 / 5 * d + x_h, -1 / 5 * d + x_h, 1 / 5 * d - x_h, -3 / 5 * d - x_h])


def trot_fixed_point(d, x_h):
    return np.array([-1 / 3 * d + x_h, 1 / 3 * d + x_h, 1 / 3 * d - x_h, -1 / 3 * d - x_h])


# ----------------------------------------------------------------------------- (a) matrices


@pytest.mark.parametrize("d, x_h", [(1.0, 0.0), (0.05, 0.0667), (0.08, 0.1)])
def test_walk_fixed_point_and_singular_value(d, x_h):
    A, b = walk_cycle_map(d, x_h)
    # The paper's form: A* = Abar A0 Abar A2 Abar A1 Abar A3 Abar.
    A0, A1, A2, A3 = (set_to_mean(i) for i in range(4))
    paper = ABAR @ A0 @ ABAR @ A2 @ ABAR @ A1 @ ABAR @ A3 @ ABAR
    np.testing.assert_allclose(A, paper, atol=1e-15)
    x_star = np.linalg.lstsq(I4 - A, b, rcond=None)[0]  # I - A* is singular along (1,1,1,1)
    x_star -= x_star.mean()
    np.testing.assert_allclose(x_star, walk_fixed_point(d, x_h), atol=1e-12)
    np.testing.assert_allclose(A @ x_star + b, x_star, atol=1e-12)
    sv = np.linalg.svd(A, compute_uv=False)
    assert sv[0] == pytest.approx(0.2265, abs=1e-4)
    assert max(abs(np.linalg.eigvals(A))) == pytest.approx(0.1703, abs=1e-4)  # asymptotic rate
    uncentred = set_to_mean(0) @ set_to_mean(2) @ set_to_mean(1) @ set_to_mean(3)
    assert np.linalg.svd(uncentred, compute_uv=False)[0] > 1.0


def test_trot_fixed_point_and_singular_value():
    d, x_h = 0.03, 0.0667
    A, b = trot_cycle_map(d, x_h)
    x_star = np.linalg.lstsq(I4 - A, b, rcond=None)[0]
    x_star -= x_star.mean()
    np.testing.assert_allclose(x_star, trot_fixed_point(d, x_h), atol=1e-12)
    assert np.linalg.svd(A, compute_uv=False)[0] == pytest.approx(0.25, abs=1e-12)


# ----------------------------------------------------------------------------- (b) the planner

COURSE = make_course("flat", height_m=0.05, seed=0)
X_H = float(home_offsets_B()[0, 0])
CONFIG = FootstepConfig(spacing_m=0.0025, horizon=1)


def planner(weights=CostWeights.only(dist_nominal_m=1.0), config=CONFIG):
    return FootstepPlanner(COURSE, Route.straight(COURSE), config=config, weights=weights)


def start_feet(x_rel: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    feet = home_feet_W([0.6, 0.0], 0.0, 0.0)
    feet[:, 0] = 0.6 + x_rel
    feet[:, 1] += rng.uniform(-0.005, 0.005, 4)
    feet[:, 2] = COURSE.height(feet[:, 0], feet[:, 1]) + 0.0103
    return feet


def rel_x(feet):
    return feet[:, 0] - feet[:, 0].mean()


def walk_cycles(pl, feet, n):
    """Relative x after each full BR, FR, BL, FL cycle, (n + 1, 4)."""
    out = [rel_x(feet)]
    for _ in range(n):
        for leg in WALK_CYCLE:
            res = pl.plan(feet, leg)
            assert res.ok, leg
            feet = feet.copy()
            feet[int(leg)] = res.p_W_target
        out.append(rel_x(feet))
    return np.array(out)


def test_planner_converges_to_walk_fixed_point_from_random_starts():
    rng = np.random.default_rng(7)
    pl = planner()
    x_star = walk_fixed_point(pl.config.d_body_m, X_H)
    for _ in range(5):
        x0 = np.array([X_H, X_H, -X_H, -X_H]) + rng.uniform(-0.015, 0.015, 4)
        xs = walk_cycles(pl, start_feet(x0 - x0.mean(), rng), 4)
        err = np.linalg.norm(xs - x_star, axis=1)
        assert np.abs(xs[3] - x_star).max() < 0.005
        assert np.all(err[1:] <= 0.2265 * err[:-1] + 1e-9)  # never worse than sigma_1


def test_planner_contraction_matches_sigma_1():
    pl = planner()
    A, _ = walk_cycle_map(pl.config.d_body_m, X_H)
    v1 = np.linalg.svd(A)[2][0]  # worst-case direction, orthogonal to (1, 1, 1, 1)
    x_star = walk_fixed_point(pl.config.d_body_m, X_H)
    xs = walk_cycles(pl, start_feet(x_star + 0.02 * v1, np.random.default_rng(0)), 1)
    ratio = np.linalg.norm(xs[1] - x_star) / np.linalg.norm(xs[0] - x_star)
    print(f"walk: observed one-cycle contraction {ratio:.4f} (paper 0.2265)")
    assert ratio == pytest.approx(0.2265, abs=5e-4)


def test_default_weights_on_flat_ground_reach_the_fixed_point():
    pl = planner(CostWeights(), dataclasses.replace(CONFIG, horizon=3))
    rng = np.random.default_rng(3)
    x0 = np.array([X_H, X_H, -X_H, -X_H]) + rng.uniform(-0.015, 0.015, 4)
    xs = walk_cycles(pl, start_feet(x0 - x0.mean(), rng), 3)
    assert np.abs(xs[-1] - walk_fixed_point(pl.config.d_body_m, X_H)).max() < 0.005


def test_planner_trot_pairs_converge_with_contraction_0_25():
    pl = planner()
    d = pl.config.trot_d_body_m
    A, _ = trot_cycle_map(d, X_H)
    v1 = np.linalg.svd(A)[2][0]
    x_star = trot_fixed_point(d, X_H)
    rng = np.random.default_rng(1)
    for x0, cycles in (
        (x_star + 0.02 * v1, 1),
        (np.array([X_H, X_H, -X_H, -X_H]) + rng.uniform(-0.01, 0.01, 4), 4),
    ):
        feet = start_feet(x0 - x0.mean(), rng)
        xs = [rel_x(feet)]
        for _ in range(cycles):
            for pair in TROT_PAIRS:
                res = pl.plan_trot_pair(feet, pair)
                assert res.ok
                feet = feet.copy()
                feet[[int(leg) for leg in pair]] = res.p_W_targets
            xs.append(rel_x(feet))
        err = np.linalg.norm(np.array(xs) - x_star, axis=1)
        if cycles == 1:
            print(f"trot: observed one-cycle contraction {err[1] / err[0]:.4f} (paper 0.25)")
            assert err[1] / err[0] == pytest.approx(0.25, abs=5e-4)
        else:
            assert np.abs(xs[-1] - x_star).max() < 0.005
            assert np.all(err[1:] <= 0.25 * err[:-1] + 1e-9)
