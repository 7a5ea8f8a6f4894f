"""A cached OSQP instance per problem structure, and the status every motion plan carries.

The motion QPs are rebuilt every plan with the same sparsity (same number of waypoints) and new
numbers (knot times, footholds, terrain). `StructuredQp` is set up once for a fixed pattern
of P (upper triangle) and A, then each solve takes the dense matrices, gathers the pattern's
values, updates OSQP's data in place and starts from the previous solution (warm start). Rows
of A are normalised to unit max-norm first, so eps_abs reads as metres / m/s on every row.
"""

from __future__ import annotations

import dataclasses
import enum
import weakref

import numpy as np
import osqp
import scipy.sparse as sp


class PlanStatus(enum.Enum):
    """Outcome of a motion plan; only SOLVED and SOLVED_INACCURATE carry a trajectory."""

    SOLVED = "solved"
    SOLVED_INACCURATE = "solved_inaccurate"
    INFEASIBLE = "infeasible"
    MAX_ITER = "max_iter"
    FAILED = "failed"

    @property
    def usable(self) -> bool:
        return self in (PlanStatus.SOLVED, PlanStatus.SOLVED_INACCURATE)


_OSQP_STATUS = {
    1: PlanStatus.SOLVED,
    2: PlanStatus.SOLVED_INACCURATE,
    3: PlanStatus.INFEASIBLE,
    4: PlanStatus.INFEASIBLE,
    7: PlanStatus.MAX_ITER,
}


@dataclasses.dataclass(frozen=True)
class QpSettings:
    """OSQP settings for the real-time motion QPs (see OSQP's documentation for each)."""

    eps_abs: float = 1e-4
    eps_rel: float = 1e-4
    eps_prim_inf: float = 1e-4
    eps_dual_inf: float = 1e-4
    max_iter: int = 4000
    polishing: bool = True
    rho: float = 0.1
    adaptive_rho: bool = True
    check_termination: int = 10
    scaling: int = 0  # rows are normalised here; Ruiz scaling slowed these QPs ~10x
    # A solution violating a (normalised) row by more than this is refined: solved on, warm,
    # at eps `refine_eps` (ADMM's stopping test lets a few solutions through at ~1e-3).
    max_violation: float = 2e-4
    refine_eps: float = 1e-6

    def as_kwargs(self) -> dict:
        kw = dataclasses.asdict(self)
        del kw["max_violation"], kw["refine_eps"]
        return dict(kw, verbose=False, warm_starting=True)


@dataclasses.dataclass(frozen=True, eq=False)
class QpResult:
    status: PlanStatus
    x: np.ndarray | None  # (n,) primal solution when usable
    objective: float  # 1/2 x'Px + q'x (nan when not usable)
    iterations: int
    osqp_time_s: float  # OSQP's own run time (update + solve + polish)


def _pattern(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rows, cols, indptr) of a dense boolean mask in CSC (column-major) order."""
    cols, rows = np.nonzero(mask.T)
    indptr = np.r_[0, np.cumsum(np.bincount(cols, minlength=mask.shape[1]))]
    return rows, cols, indptr


_LIVE: weakref.WeakSet = weakref.WeakSet()


def reset_warm_starts() -> None:
    """Forget every cached solver's warm start and adapted step size, so that what a run
    plans does not depend on what was solved before it in the same process."""
    for qp in list(_LIVE):
        qp.reset()


class StructuredQp:
    """min 1/2 x'Px + q'x s.t. l <= Ax <= u for a fixed sparsity pattern, warm-started."""

    def __init__(self, P_mask: np.ndarray, A_mask: np.ndarray, settings: QpSettings) -> None:
        self._P = _pattern(np.triu(P_mask | P_mask.T))
        self._A = _pattern(A_mask)
        rows = self._A[0]
        if np.any(np.bincount(rows, minlength=A_mask.shape[0]) == 0):
            raise ValueError("StructuredQp: every constraint row needs an entry")
        self._by_row = np.argsort(rows, kind="stable")  # pattern entries in row order
        self._row_start = np.searchsorted(rows[self._by_row], np.arange(A_mask.shape[0]))
        self.shape = A_mask.shape
        self._settings = settings
        self._solver: osqp.OSQP | None = None
        self._cold = False  # after a failure, restart from x0 / zero duals
        _LIVE.add(self)

    def reset(self) -> None:
        """Drop the solver: the next solve sets it up afresh, as if it were the first."""
        self._solver, self._cold = None, False

    def solve(
        self,
        P: np.ndarray,
        q: np.ndarray,
        A: np.ndarray,
        l: np.ndarray,
        u: np.ndarray,
        x0: np.ndarray | None = None,
    ) -> QpResult:
        """Solve with dense P (n, n), A (m, n); entries outside the pattern are ignored."""
        Pr, Pc, _ = self._P
        Ar, Ac, _ = self._A
        Px = P[Pr, Pc]
        Ax = A[Ar, Ac]
        row_max = np.maximum.reduceat(np.abs(Ax[self._by_row]), self._row_start)
        scale = 1.0 / np.maximum(row_max, 1e-12)
        Ax *= scale[Ar]
        l, u = l * scale, u * scale
        if self._solver is None:
            m, n = self.shape
            self._solver = osqp.OSQP()
            self._solver.setup(
                sp.csc_matrix((Px, Pr, self._P[2]), shape=(n, n)),
                q,
                sp.csc_matrix((Ax, Ar, self._A[2]), shape=(m, n)),
                l,
                u,
                **self._settings.as_kwargs(),
            )
        else:
            self._solver.update(q=q, l=l, u=u, Px=Px, Ax=Ax)
        if self._cold:
            self._solver.warm_start(
                x=np.zeros(self.shape[1]) if x0 is None else x0, y=np.zeros(self.shape[0])
            )
        elif x0 is not None:
            self._solver.warm_start(x=x0)
        res = self._solver.solve(raise_error=False)
        status = _OSQP_STATUS.get(res.info.status_val, PlanStatus.FAILED)
        run_time, iters = res.info.run_time, res.info.iter
        if status.usable and self._violation(Ax, res.x, l, u) > self._settings.max_violation:
            eps = self._settings.refine_eps
            self._solver.update_settings(eps_abs=eps, eps_rel=eps)
            res = self._solver.solve(raise_error=False)
            self._solver.update_settings(
                eps_abs=self._settings.eps_abs, eps_rel=self._settings.eps_rel
            )
            status = _OSQP_STATUS.get(res.info.status_val, PlanStatus.FAILED)
            run_time, iters = run_time + res.info.run_time, iters + res.info.iter
        self._cold = not status.usable
        x = np.array(res.x) if status.usable else None
        obj = float(res.info.obj_val) if status.usable else float("nan")
        return QpResult(status, x, obj, int(iters), float(run_time))

    def _violation(self, Ax: np.ndarray, x: np.ndarray, l: np.ndarray, u: np.ndarray) -> float:
        """Largest bound violation of the normalised rows at x."""
        Ar, Ac, _ = self._A
        r = np.bincount(Ar, weights=Ax * x[Ac], minlength=len(l))
        return float(max((l - r).max(), (r - u).max(), 0.0))


__all__ = ["PlanStatus", "QpResult", "QpSettings", "StructuredQp", "reset_warm_starts"]
