"""Fitting the gait selector's model (`planning.gait_model`) to where the trot failed:
L2-regularised logistic regression by Newton's method."""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog import RoughdogError
from roughdog.planning.gait_model import GaitModel


@dataclasses.dataclass(frozen=True)
class FitResult:
    model: GaitModel
    converged: bool
    iterations: int


def fit_gait_model(
    X: np.ndarray,
    failed: np.ndarray,
    *,
    l2: float = 1e-2,
    trained_on: str = "",
    max_iter: int = 50,
) -> FitResult:
    """L2-regularised logistic regression of `failed` (N,) on features X (N, 4) by Newton's
    method on standardised features."""
    X, y = np.asarray(X, dtype=float), np.asarray(failed, dtype=float)
    if len(X) < 2 or y.min() == y.max():
        raise RoughdogError("a gait model needs runs that failed and runs that did not")
    mean, scale = X.mean(axis=0), np.maximum(X.std(axis=0), 1e-6)
    U = np.column_stack([(X - mean) / scale, np.ones(len(X))])
    w = np.zeros(U.shape[1])
    reg = np.full(U.shape[1], l2 * len(X))
    reg[-1] = 0.0  # the bias is not shrunk
    converged, iterations = False, 0
    while iterations < max_iter:
        iterations += 1
        p = 1.0 / (1.0 + np.exp(-(U @ w)))
        grad = U.T @ (p - y) + reg * w
        H = (U * (p * (1 - p))[:, None]).T @ U + np.diag(reg)
        step = np.linalg.solve(H, grad)
        w -= step
        if np.abs(step).max() < 1e-8:
            converged = True
            break
    model = GaitModel(
        tuple(map(float, w[:-1])),
        float(w[-1]),
        tuple(map(float, mean)),
        tuple(map(float, scale)),
        trained_on,
    )
    return FitResult(model, converged, iterations)


__all__ = ["FitResult", "fit_gait_model"]
