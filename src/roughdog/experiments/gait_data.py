"""Training data for the learned gait selector: which patches of ground the trot crossed and
where it failed, from trot runs on development boards, and the command's whole fit.

Each run trots alone (never resuming after a stop) until it crosses, stops, falls or times out.
At every pair step's start the ground under the stance is described (`ground_features`) and
labelled failed when the trot stopped or fell before `horizon_steps` more pair steps began;
patches after a failure are not used.
"""

from __future__ import annotations

import dataclasses
import multiprocessing
from collections.abc import Sequence

import numpy as np

from roughdog.experiments.trial import TrialConfig, run_trial
from roughdog.learning.gait_fit import FitResult, fit_gait_model
from roughdog.planning.gait_model import ground_features
from roughdog.planning.route import Route
from roughdog.planning.stance import home_offsets_B
from roughdog.sim.simulator import Outcome
from roughdog.terrain import make_course

HORIZON_STEPS = 2  # a patch failed if the trot fails within this many pair steps of it
AHEAD_M = 0.1  # the strides read ahead, as the selector reads them (`GaitRules.ahead_m`)


@dataclasses.dataclass(frozen=True)
class Board:
    terrain: str
    height_m: float
    seed: int
    family: str = "A"


def trot_patches(board: Board, *, profile: str = "hw") -> tuple[np.ndarray, np.ndarray]:
    """(features (N, 4), failed (N,)) of the pair steps of one trot run over `board`."""
    course = make_course(
        board.terrain, height_m=board.height_m, seed=board.seed, family=board.family
    )
    config = TrialConfig("trot", "trot", profile, time_limit_s=30.0, options=(("resume_s", 0.0),))
    run = run_trial(course, seed=board.seed, config=config, record_cycles=True)
    cycles, rollout = run.cycles, run.rollout
    starts = [
        i
        for i in range(1, len(cycles))
        if cycles[i].phase == "swing" and cycles[i - 1].phase != "swing"
    ]
    stops = [i for i in range(1, len(cycles)) if cycles[i].recoveries > cycles[i - 1].recoveries]
    failure = stops[0] if stops else None
    if failure is None and rollout.outcome in (Outcome.FELL, Outcome.ERROR):
        failure = len(cycles) - 1
    route = (
        Route(run.telemetry.route_xy)
        if run.telemetry.route_xy is not None
        else Route.straight(course)
    )
    home = home_offsets_B()[:, :2]
    X, failed = [], []
    for k, i in enumerate(starts):
        if failure is not None and i >= failure:
            break
        later = starts[k + HORIZON_STEPS] if k + HORIZON_STEPS < len(starts) else None
        if failure is None and later is None and rollout.outcome is not Outcome.CROSSED:
            break  # the run ended (a time-out) before this patch's outcome was known
        X.append(ground_features(course, route, rollout.p_W_feet[i - 1], home, AHEAD_M))
        failed.append(failure is not None and (later is None or failure < later))
    return np.array(X).reshape(-1, 4), np.array(failed, dtype=bool)


def collect(boards: Sequence[Board], *, workers: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Every board's patches, stacked (run in `workers` processes)."""
    if workers > 1:
        with multiprocessing.get_context("spawn").Pool(workers) as pool:
            parts = pool.map(trot_patches, boards, chunksize=1)
    else:
        parts = [trot_patches(b) for b in boards]
    return np.vstack([p[0] for p in parts]), np.concatenate([p[1] for p in parts])


def boards_of(
    classes: Sequence[str], heights_m: Sequence[float], n_boards: int, family: str
) -> list[Board]:
    return [Board(c, h, s, family) for c in classes for h in heights_m for s in range(n_boards)]


@dataclasses.dataclass(frozen=True)
class Evaluation:
    n: int
    failed: int
    accuracy: float  # share of patches whose outcome the risk threshold calls right
    trot_share: float  # share of patches the model would trot over
    failed_trotted: int  # failed patches the model would still trot over


def evaluate(fit: FitResult, X: np.ndarray, failed: np.ndarray, max_risk: float) -> Evaluation:
    """How the model, trotting where its risk is at most `max_risk`, calls the patches."""
    trots = np.array([fit.model.p_fail(x) <= max_risk for x in X], dtype=bool)
    return Evaluation(
        len(X),
        int(failed.sum()),
        float(np.mean(trots != failed)) if len(X) else float("nan"),
        float(np.mean(trots)) if len(X) else float("nan"),
        int(np.sum(trots & failed)),
    )


def learn(
    classes: Sequence[str],
    heights_m: Sequence[float],
    n_boards: int,
    *,
    workers: int = 1,
    max_risk: float = 0.05,
) -> tuple[FitResult, Evaluation, Evaluation]:
    """Fit on family A boards, evaluate on as many family B boards (trotting where the risk
    is at most `max_risk`): (fit, on A, on B)."""
    X_a, y_a = collect(boards_of(classes, heights_m, n_boards, "A"), workers=workers)
    words = (
        f"trot runs on {n_boards} family-A board(s) each of {', '.join(classes)} at "
        + ", ".join(f"{100 * h:g}" for h in heights_m)
        + f" cm, hw; {len(y_a)} patches, {int(y_a.sum())} failed"
    )
    fit = fit_gait_model(X_a, y_a, trained_on=words)
    X_b, y_b = collect(boards_of(classes, heights_m, n_boards, "B"), workers=workers)
    return fit, evaluate(fit, X_a, y_a, max_risk), evaluate(fit, X_b, y_b, max_risk)


__all__ = ["Board", "Evaluation", "boards_of", "collect", "evaluate", "learn", "trot_patches"]
