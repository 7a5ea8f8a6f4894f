"""Plan the next footstep in a background thread while the current step runs (paper 3.3.1).

`submit` queues the next plan from the stance the current step is assumed to reach; `result`
collects it. After a failed step the pending plan is stale: `replan_now` drops it and plans at
once, synchronously, with a one-step horizon.
"""

from __future__ import annotations

import concurrent.futures as cf

import numpy as np

from roughdog.conventions import Leg
from roughdog.planning.footsteps import FootstepPlanner, FootstepResult


class AsyncFootstepPlanner:
    """One background worker around a `FootstepPlanner` (use as a context manager or `close`)."""

    def __init__(self, planner: FootstepPlanner):
        self.planner = planner
        self._pool = cf.ThreadPoolExecutor(max_workers=1, thread_name_prefix="footsteps")
        self._future: cf.Future | None = None

    def submit(self, p_W_feet_assumed: np.ndarray, leg: Leg, *, horizon: int | None = None) -> None:
        """Start planning `leg`'s step from the assumed stance; replaces any pending plan."""
        self._drop()
        feet = np.array(p_W_feet_assumed, dtype=float)
        self._future = self._pool.submit(self.planner.plan, feet, leg, horizon=horizon)

    @property
    def pending(self) -> bool:
        """Whether a submitted plan has not been collected yet."""
        return self._future is not None

    def result(self, timeout: float | None = None) -> FootstepResult | None:
        """The submitted plan (waiting up to `timeout` s); None if nothing was submitted or it
        is not ready in time (it stays pending)."""
        if self._future is None:
            return None
        try:
            res = self._future.result(timeout=timeout)
        except cf.TimeoutError:
            return None
        self._future = None
        return res

    def replan_now(self, p_W_feet: np.ndarray, leg: Leg) -> FootstepResult:
        """Ignore the pending plan and plan `leg` synchronously with horizon 1."""
        self._drop()
        return self.planner.plan(p_W_feet, leg, horizon=1)

    def _drop(self) -> None:
        if self._future is not None:
            self._future.cancel()  # a plan already running finishes unseen
            self._future = None

    def close(self) -> None:
        self._drop()
        self._pool.shutdown(wait=True)

    def __enter__(self) -> AsyncFootstepPlanner:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


__all__ = ["AsyncFootstepPlanner"]
