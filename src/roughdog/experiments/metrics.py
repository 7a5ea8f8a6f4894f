"""Pure metric functions over trial results (no simulator)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import stats


def mean_ci95(values: Sequence[float]) -> tuple[float, float]:
    """(mean, half-width of the two-sided 95 % Student-t interval); NaN when empty."""
    x = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if x.size == 0:
        return float("nan"), float("nan")
    if x.size == 1:
        return float(x[0]), float("nan")
    half = stats.t.ppf(0.975, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size)
    return float(x.mean()), float(half)


def rate(flags: Sequence[bool]) -> float:
    """Fraction true, in percent; NaN when empty."""
    return 100.0 * float(np.mean(flags)) if len(flags) else float("nan")


def mcnemar_p(gained: int, lost: int) -> float:
    """Exact two-sided McNemar p-value of paired outcomes: of the pairs whose outcome changed,
    `gained` went one way and `lost` the other; the chance of a split at least this uneven
    if either way were equally likely (1 when nothing changed)."""
    n = gained + lost
    return 1.0 if n == 0 else float(stats.binomtest(min(gained, lost), n, 0.5).pvalue)


def progress_m(p_start_xy: np.ndarray, p_end_xy: np.ndarray, direction_xy: np.ndarray) -> float:
    """Distance travelled along the course direction (m)."""
    return float(np.dot(np.asarray(p_end_xy) - np.asarray(p_start_xy), direction_xy))


def stance_sinks(
    t_s: np.ndarray,
    contact: np.ndarray,
    p_W_feet: np.ndarray,
    *,
    min_stance_s: float = 0.2,
    gap_s: float = 0.1,
    end_s: float = math.inf,
) -> list[tuple[int, np.ndarray, float]]:
    """(leg, touchdown xy (2,), sink m) of every stance of every foot starting before `end_s`:
    a run of contact (T, 4) lasting at least `min_stance_s`, gaps shorter than `gap_s` bridged
    (a slipping foot loses the ground for moments); the sink is how far the foot's centre
    went below where it came down."""
    dt = float(np.median(np.diff(t_s)))
    out = []
    for leg in range(contact.shape[1]):
        c = np.asarray(contact[:, leg], dtype=int).copy()
        edges = np.flatnonzero(np.diff(np.r_[0, c, 0]))
        for end, start in zip(edges[1:-1:2], edges[2::2]):  # each gap between two runs
            if (start - end) * dt < gap_s:
                c[end:start] = 1
        edges = np.flatnonzero(np.diff(np.r_[0, c, 0]))
        for a, b in zip(edges[::2], edges[1::2]):
            if t_s[b - 1] - t_s[a] < min_stance_s or t_s[a] > end_s:
                continue
            z = p_W_feet[a:b, leg, 2]
            out.append((leg, np.asarray(p_W_feet[a, leg, :2]), float(z[0] - z.min())))
    return out


def tilt_deg(rpy: np.ndarray) -> np.ndarray:
    """(T,) the trunk's tilt from upright (deg) for roll, pitch, yaw rows (T, 3) in rad."""
    r = np.asarray(rpy, dtype=float)
    return np.degrees(np.arccos(np.clip(np.cos(r[:, 0]) * np.cos(r[:, 1]), -1.0, 1.0)))


def fall_onset_index(tilt: np.ndarray, threshold_deg: float = 10.0) -> int | None:
    """Index of the first sample of the final run of tilt at or over `threshold_deg` (where a
    fall began), or None if the last sample is under it or the run never was."""
    under = np.flatnonzero(np.asarray(tilt) < threshold_deg)
    if under.size == 0 or under[-1] == len(tilt) - 1:
        return None
    return int(under[-1] + 1)


def feet_slid_between(
    t_s: np.ndarray, contact: np.ndarray, p_W_feet: np.ndarray, i0: int, i1: int, slid_m: float
) -> set[int]:
    """The legs whose stance (`stance_sinks`) first sank more than `slid_m` below where it
    came down in samples [i0, i1): measured on the run up to i1, and not yet up to i0."""
    before = (
        {(leg, *xy): sink for leg, xy, sink in stance_sinks(t_s[:i0], contact[:i0], p_W_feet[:i0])}
        if i0 > 1
        else {}
    )
    return {
        leg
        for leg, xy, sink in stance_sinks(t_s[:i1], contact[:i1], p_W_feet[:i1])
        if sink > slid_m and before.get((leg, *xy), 0.0) <= slid_m
    }
