"""Shared timing helper for the benchmarks: medians over repeats, printed as a table row."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable


def median_time_s(fn: Callable[[], object], *, repeats: int, number: int = 1) -> float:
    """Median wall time (s) of one call of `fn`, over `repeats` batches of `number` calls."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return statistics.median(times)


def row(name: str, value: float, unit: str, note: str = "") -> None:
    print(f"{name:<52s} {value:>10.3f} {unit:<6s} {note}")
