"""Feed-forward load shares: they balance the weight at the COG, and a foot's weight scales
its share (the hand-over before a lift)."""

import numpy as np
import pytest

from roughdog.control.feedforward import vertical_force_shares

FEET = np.array([[0.1, 0.06], [0.1, -0.06], [-0.1, 0.06], [-0.1, -0.06]])  # FL FR BL BR
W_N = 29.0


def _moments(f, cog):
    return (f[:, None] * (FEET - cog)).sum(axis=0)


@pytest.mark.parametrize(
    "weights", [np.ones(4), np.array([1.0, 0.5, 1.0, 0.2]), np.array([1.0, 1.0, 1.0, 0.0])]
)
def test_shares_balance_the_weight_at_the_cog(weights):
    cog = np.array([0.015, 0.01])
    f = vertical_force_shares(FEET, weights, cog, W_N)
    assert f.sum() == pytest.approx(W_N)
    np.testing.assert_allclose(_moments(f, cog), 0.0, atol=1e-9)
    assert (f >= 0).all() and f[weights == 0].sum() == 0.0


def test_a_lighter_weight_takes_a_smaller_share():
    cog = np.array([0.02, 0.015])  # inside the triangle without BR
    shares = [
        vertical_force_shares(FEET, np.array([1.0, 1.0, 1.0, w]), cog, W_N)[3]
        for w in (1.0, 0.5, 0.2, 0.05)
    ]
    assert all(a > b for a, b in zip(shares, shares[1:]))
    mask = vertical_force_shares(FEET, np.array([True, True, True, True]), cog, W_N)
    np.testing.assert_allclose(mask, vertical_force_shares(FEET, np.ones(4), cog, W_N))


def test_a_resting_trunk_takes_its_share_and_the_feet_the_rest():
    """With the trunk bearing at two points ahead of the feet (a nose resting on a step),
    the feet's forces and the rest's balance the weight at the COG (oracle: the rest's force
    is what the feet leave, and its moment closes the balance)."""
    cog = np.array([0.13, 0.0])  # ahead of the front feet: the feet alone cannot hold it
    rest = np.array([[0.22, 0.03], [0.22, -0.03]])
    stance = np.array([1.0, 1.0, 1.0, 0.0])
    f = vertical_force_shares(FEET, stance, cog, W_N, rest)
    assert (f >= 0).all() and f[3] == 0.0
    left = W_N - f.sum()
    assert 0.0 < left < W_N
    # the rest's two forces: whatever closes both moments, shared by its two points
    m = _moments(f, cog)
    f_rest = np.linalg.lstsq((rest - cog).T, -m, rcond=None)[0]
    assert f_rest.sum() == pytest.approx(left, rel=1e-6)
    assert (f_rest > 0).all()
    np.testing.assert_allclose(
        vertical_force_shares(FEET, stance, cog, W_N),
        vertical_force_shares(FEET, stance, cog, W_N, None),
    )
