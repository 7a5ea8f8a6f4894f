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
