"""Policy gradient with the signed derivative (PGSD; paper sec. 7, Algorithm 1).

A linear policy `u = theta^T phi(s)` is run for H steps; the gradient of the cost with
respect to each control is approximated from the cost gradients of the states after it
through a signed-derivative matrix S (the signs of the dominant entries of ds/du):
`grad_u_t J ~ sum_{t' > t} S^T grad_s C(s_t')`; then
`theta <- theta - alpha / H sum_t phi(s_t) (grad_u_t J)^T`. No model of the dynamics is needed,
only the direction in which each control moves the states. Trials come from a rollout
function handed in (this module imports no simulator), each from its own initial state.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from roughdog import RoughdogError


@dataclasses.dataclass(frozen=True, eq=False)
class Episode:
    """One run of the policy: the features at each control step (H, k), the cost gradient
    with respect to the state after each step (H, n), and how it went."""

    phi: np.ndarray  # (H, k) features phi(s_t), t = 0..H-1
    grad_s_cost: np.ndarray  # (H, n) grad_s C(s_t'), t' = 1..H
    success: bool
    cost: float
    info: dict = dataclasses.field(default_factory=dict)  # the rollout's own record


@dataclasses.dataclass(frozen=True)
class PgsdConfig:
    alpha: float = 0.005  # learning rate
    trials: int = 60  # trials to learn from

    def validate(self) -> None:
        if not (np.isfinite(self.alpha) and self.alpha > 0):
            raise RoughdogError(f"alpha must be a positive number, got {self.alpha!r}")
        if isinstance(self.trials, bool) or not isinstance(self.trials, int) or self.trials < 1:
            raise RoughdogError(f"trials must be a positive integer, got {self.trials!r}")


def control_gradients(S: np.ndarray, grad_s_cost: np.ndarray) -> np.ndarray:
    """grad_u_t J (H, m) for t = 0..H-1: each step's S^T grad_s C summed over the states
    after it (`grad_s_cost` row t is the state reached by control t)."""
    S = np.atleast_2d(np.asarray(S, dtype=float))  # (n, m)
    g = np.asarray(grad_s_cost, dtype=float) @ S  # (H, m): S^T grad_s C(s_{t+1}) per row
    return np.cumsum(g[::-1], axis=0)[::-1]  # sum over t' >= t + 1


def pgsd_update(theta: np.ndarray, episode: Episode, S: np.ndarray, alpha: float) -> np.ndarray:
    """One PGSD step on `theta` (k, m) or (k,) from one episode."""
    theta = np.asarray(theta, dtype=float)
    grad_u = control_gradients(S, episode.grad_s_cost)  # (H, m)
    H = len(grad_u)
    step = np.asarray(episode.phi, dtype=float).T @ grad_u / H  # (k, m)
    return theta - alpha * (step.reshape(theta.shape))


@dataclasses.dataclass(frozen=True, eq=False)
class LearningCurve:
    """Every trial of a learning run, in order, and the policy after it."""

    thetas: np.ndarray  # (T + 1, k): before the first trial, then after each
    episodes: tuple[Episode, ...]

    @property
    def successes(self) -> np.ndarray:
        return np.array([e.success for e in self.episodes], dtype=bool)

    @property
    def failures_before_first_success(self) -> int | None:
        hits = np.flatnonzero(self.successes)
        return int(hits[0]) if hits.size else None

    def failures_until_converged(self, window: int = 10, needed: int = 9) -> int | None:
        """Failures before the first trial that opens a run of `window` trials with at least
        `needed` successes (None: never)."""
        ok = self.successes
        for t in range(len(ok) - window + 1):
            if ok[t : t + window].sum() >= needed:
                return int((~ok[:t]).sum())
        return None


def learn(
    rollout: Callable[[np.ndarray, np.random.Generator], Episode],
    theta0: np.ndarray,
    S: np.ndarray,
    config: PgsdConfig,
    rng: np.random.Generator,
    *,
    on_trial: Callable[[int, Episode, np.ndarray], None] | None = None,
) -> LearningCurve:
    """Run `config.trials` trials of `rollout(theta, rng)` (it draws its own initial state
    from `rng`), updating theta by PGSD after each."""
    config.validate()
    theta = np.array(theta0, dtype=float)
    thetas, episodes = [theta.copy()], []
    for k in range(config.trials):
        episode = rollout(theta.copy(), rng)
        theta = pgsd_update(theta, episode, S, config.alpha)
        if not np.all(np.isfinite(theta)):
            raise RoughdogError(f"PGSD: the policy became non-finite after trial {k + 1}")
        thetas.append(theta.copy())
        episodes.append(episode)
        if on_trial is not None:
            on_trial(k, episode, theta)
    return LearningCurve(np.array(thetas), tuple(episodes))


__all__ = [
    "Episode",
    "LearningCurve",
    "PgsdConfig",
    "control_gradients",
    "learn",
    "pgsd_update",
]
