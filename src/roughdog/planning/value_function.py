"""Values to the goal on an 8-connected grid of cell costs (the route planner's solver).

The paper runs value iteration on the body cost map. Its fixed point on this deterministic
grid is the shortest-path value V(x) = min over paths to the goal set of the path cost, moving
to one of the 8 neighbours at cost length * (c(a) + c(b)) / 2. Dijkstra's algorithm (scipy's,
compiled) reaches that fixed point exactly in one pass, so it is used instead of sweeps. The
predecessor tree it returns *is* the greedy policy on V (each cell's argmin neighbour), so a
descent from any cell afterwards is pointer chasing: no new solve.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import time

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

# (drow, dcol) of the 8 neighbours, and their lengths in cells.
NEIGHBOURS = np.array([(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)])
_STEP_CELLS = np.hypot(NEIGHBOURS[:, 0], NEIGHBOURS[:, 1])


class ValueStatus(enum.Enum):
    OK = "ok"
    NO_GOAL = "no_goal"  # no goal cell has a finite cost


@functools.lru_cache(maxsize=4)
def _graph_structure(shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """CSR (indices, indptr) of the 8-neighbour grid, built once per shape: every cell has 8
    entries in NEIGHBOURS order; an off-grid neighbour is the cell itself (at infinite cost)."""
    ny, nx = shape
    j, i = np.divmod(np.arange(ny * nx), nx)
    nj, ni = j[:, None] + NEIGHBOURS[:, 0], i[:, None] + NEIGHBOURS[:, 1]
    off = (nj < 0) | (nj >= ny) | (ni < 0) | (ni >= nx)
    indices = np.where(off, np.arange(ny * nx)[:, None], nj * nx + ni).astype(np.int32).ravel()
    indptr = np.arange(0, 8 * ny * nx + 1, 8, dtype=np.int32)
    for a in (indices, indptr):
        a.setflags(write=False)
    return indices, indptr


def edge_costs(cost: np.ndarray, cell_m: float, step_extra: np.ndarray | None = None) -> np.ndarray:
    """(ny, nx, 8): length * (c(a) + c(b)) / 2 to each neighbour, plus `step_extra` (8,) per
    direction of move (default 0); inf off the grid or where either cell is infinite."""
    extra = np.zeros(8) if step_extra is None else np.asarray(step_extra, dtype=float)
    ny, nx = cost.shape
    padded = np.pad(cost, 1, constant_values=np.inf)
    w = np.empty((8, ny, nx))  # one contiguous plane per direction, then cell-major
    for k, (dj, di) in enumerate(NEIGHBOURS):
        np.add(cost, padded[1 + dj : 1 + dj + ny, 1 + di : 1 + di + nx], out=w[k])
        w[k] *= 0.5 * _STEP_CELLS[k] * cell_m
        if extra[k]:
            w[k] += extra[k]
    return np.ascontiguousarray(w.transpose(1, 2, 0))


@dataclasses.dataclass(frozen=True, eq=False)
class ValueFunction:
    """V (ny, nx) in cost units (inf: the goal is unreachable), and the greedy successor of
    each cell (flat index; -1 at goal cells and unreachable ones)."""

    status: ValueStatus
    values: np.ndarray
    successor: np.ndarray
    solve_time_s: float

    def descend(self, j: int, i: int) -> np.ndarray | None:
        """The cells (K, 2) of (row, col) from (j, i) down to the goal; None if unreachable."""
        ny, nx = self.values.shape
        if not (0 <= j < ny and 0 <= i < nx) or not np.isfinite(self.values[j, i]):
            return None
        succ = self.successor
        k = int(j * nx + i)
        path = [k]
        for _ in range(ny * nx):
            k = int(succ[k])
            if k < 0:
                break
            path.append(k)
        return np.column_stack(np.divmod(np.array(path), nx))


def solve_values(
    cost: np.ndarray, goal: np.ndarray, cell_m: float = 1.0, step_extra: np.ndarray | None = None
) -> ValueFunction:
    """Shortest-path values from every cell to the `goal` cells (bool, same shape as `cost`).

    `cost` is per unit length, > 0 or inf (a cell never to enter); `cell_m` the grid spacing;
    `step_extra` (8,) is added to the cost of each direction of move, in NEIGHBOURS order (>= 0,
    and the same for a move and its reverse: the values rely on symmetric edges)."""
    t0 = time.perf_counter()
    c = np.asarray(cost, dtype=float)
    if c.ndim != 2 or goal.shape != c.shape:
        raise ValueError(f"cost and goal must be 2-D and alike, got {c.shape} and {goal.shape}")
    if np.any(c <= 0) or np.any(np.isnan(c)):
        raise ValueError("cell costs must be positive (or inf)")
    indices, indptr = _graph_structure(c.shape)
    n = c.size
    if step_extra is not None:
        e = np.asarray(step_extra, dtype=float)
        if e.shape != (8,) or not np.allclose(e, e[::-1]) or np.any(e < 0):
            raise ValueError("step_extra: 8 costs >= 0, a move's equal to its reverse's")
    graph = sp.csr_matrix(
        (edge_costs(c, cell_m, step_extra).ravel(), indices, indptr), shape=(n, n)
    )
    finite = np.isfinite(c.ravel())
    sources = np.flatnonzero(goal.ravel() & finite)
    if sources.size == 0:
        return ValueFunction(
            ValueStatus.NO_GOAL, np.full(c.shape, np.inf), np.full(n, -1), time.perf_counter() - t0
        )
    # Edge costs are symmetric, so the distance *from* the goal set is the value *to* it, and
    # each cell's predecessor on its shortest path from the goal is its successor towards it.
    dist, pred, _ = dijkstra(
        graph, directed=True, indices=sources, min_only=True, return_predecessors=True
    )
    pred = np.where(pred < 0, -1, pred)
    return ValueFunction(ValueStatus.OK, dist.reshape(c.shape), pred, time.perf_counter() - t0)


__all__ = ["NEIGHBOURS", "ValueFunction", "ValueStatus", "solve_values"]
