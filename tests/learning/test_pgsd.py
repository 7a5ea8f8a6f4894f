"""PGSD (Algorithm 1): the signed-derivative gradient sums and the update rule, checked by
hand, and learning on a system whose only known fact is the sign of du -> state."""

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.learning.pgsd import Episode, PgsdConfig, control_gradients, learn, pgsd_update


def test_control_gradients_sum_the_states_after_each_control():
    S = np.array([[2.0], [0.0]])  # (n=2, m=1)
    grad_s = np.array([[1.0, 5.0], [-1.0, 7.0], [3.0, 0.0]])  # rows: s_1, s_2, s_3
    g = control_gradients(S, grad_s)
    # u_0 affects s_1..s_3: 2 * (1 - 1 + 3); u_1: s_2, s_3; u_2: s_3 only.
    np.testing.assert_allclose(g[:, 0], [6.0, 4.0, 6.0])


def test_update_matches_the_h1_rule():
    phi = np.array([0.5, 1.0])
    short = Episode(phi[None], np.array([[-1.0]]), False, 1.0)  # beta < beta*
    flipped = Episode(phi[None], np.array([[1.0]]), False, 1.0)
    landed = Episode(phi[None], np.array([[0.0]]), True, 0.0)
    theta = np.array([0.1, 0.2])
    np.testing.assert_allclose(pgsd_update(theta, short, [[1.0]], 0.1), theta + 0.1 * phi)
    np.testing.assert_allclose(pgsd_update(theta, flipped, [[1.0]], 0.1), theta - 0.1 * phi)
    np.testing.assert_allclose(pgsd_update(theta, landed, [[1.0]], 0.1), theta)


def test_learns_a_hidden_target_from_signs_alone():
    """A 'jump' succeeds when u lies within 0.05 of a target that depends on the state; the
    learner sees only whether it undershot or overshot."""
    w_true = np.array([0.3, -0.2, 1.0])

    def rollout(theta, rng):
        phi = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), 1.0])
        u, target = theta @ phi, w_true @ phi
        ok = abs(u - target) < 0.05
        grad = 0.0 if ok else float(np.sign(u - target))
        return Episode(phi[None], np.array([[grad]]), ok, abs(u - target))

    curve = learn(
        rollout, np.zeros(3), np.array([[1.0]]), PgsdConfig(0.02, 400), np.random.default_rng(0)
    )
    assert curve.successes[-100:].mean() > 0.8
    assert curve.failures_before_first_success is not None
    np.testing.assert_allclose(curve.thetas[-1], w_true, atol=0.1)


def test_learning_is_deterministic_for_a_seed():
    def rollout(theta, rng):
        phi = np.array([rng.normal(), 1.0])
        return Episode(phi[None], np.array([[np.sign(theta @ phi - 0.3)]]), False, 0.0)

    a = learn(rollout, np.zeros(2), [[1.0]], PgsdConfig(0.01, 20), np.random.default_rng(3))
    b = learn(rollout, np.zeros(2), [[1.0]], PgsdConfig(0.01, 20), np.random.default_rng(3))
    np.testing.assert_array_equal(a.thetas, b.thetas)


@pytest.mark.parametrize(
    "cfg", [PgsdConfig(alpha=0.0), PgsdConfig(trials=0), PgsdConfig(alpha=float("nan"))]
)
def test_bad_config_is_refused(cfg):
    with pytest.raises(RoughdogError):
        cfg.validate()
