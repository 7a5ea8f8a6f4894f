"""HeightMap: a terrain surface sampled on a regular grid, with the course's start and goal.

The grid stores z (m, world frame W) at cell centres: row j is y, column i is x, and cell
[j, i] is centred at `origin + (i, j) * resolution`. Between centres the surface is the
bilinear interpolant; outside the grid it is clamped to the edge value. The map is a frozen
model: arrays are read-only copies, variants come from `with_heights` / `dataclasses.replace`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog import RoughdogError

RESOLUTION_MIN_M = 0.0005
RESOLUTION_MAX_M = 0.2
MAX_CELLS = 500_000  # 5 m x 2.5 m at the paper's 5 mm; a course's planning takes about
# 1.3 kB a cell, so this keeps any map, accepted or refused, under 1 GiB
MAX_ABS_HEIGHT_M = 10.0
MAX_ABS_YAW_RAD = 2.0 * np.pi


def _float_array(value: object, key: str) -> np.ndarray:
    """`value` as a float64 array; refuses non-numeric input naming `key`."""
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError) as exc:  # ragged nested lists, say
        raise RoughdogError(f"{key}: not an array ({str(exc)[:80]})") from None
    if arr.dtype.kind not in "biuf":
        raise RoughdogError(f"{key}: expected a real numeric array, got dtype {arr.dtype}")
    return arr.astype(np.float64)


def _vector(value: object, key: str, size: int) -> np.ndarray:
    """A float64 vector of exactly `size` finite entries."""
    arr = _float_array(value, key)
    if arr.shape != (size,):
        raise RoughdogError(f"{key}: expected shape ({size},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise RoughdogError(f"{key}: contains NaN or infinite values")
    return arr


def _read_only(arr: np.ndarray) -> np.ndarray:
    out = np.array(arr, dtype=np.float64, copy=True)
    out.setflags(write=False)
    return out


@dataclasses.dataclass(frozen=True)
class HeightMap:
    """Terrain heights (m) on a grid, plus the body start pose and the goal point (world W).

    heights: (ny, nx) terrain z; resolution: m per cell; origin: (x, y) of cell [0, 0]'s
    centre; start: body (x, y, yaw); goal: (x, y). A trial succeeds when the body centre
    crosses the line through `goal` perpendicular to start->goal (see `crossed_goal`).
    """

    heights: np.ndarray
    resolution: float
    origin: np.ndarray
    start: np.ndarray
    goal: np.ndarray
    terrain_id: str = ""
    name: str = ""

    def __post_init__(self) -> None:
        heights = _float_array(self.heights, "heights")
        if heights.ndim != 2 or heights.shape[0] < 2 or heights.shape[1] < 2:
            raise RoughdogError(
                "heights: expected a 2-D array (ny, nx) with ny, nx >= 2, "
                f"got shape {heights.shape}"
            )
        if heights.size > MAX_CELLS:
            raise RoughdogError(
                f"heights: {heights.shape[0]} x {heights.shape[1]} cells, at most "
                f"{MAX_CELLS} in all"
            )
        if not np.all(np.isfinite(heights)):
            raise RoughdogError("heights: contains NaN or infinite values")
        extreme = float(np.abs(heights).max())
        if extreme > MAX_ABS_HEIGHT_M:
            raise RoughdogError(
                f"heights: {extreme:.4g} m from zero, at most "
                f"{MAX_ABS_HEIGHT_M:g} (heights are in metres)"
            )
        res = _float_array(self.resolution, "resolution")
        if res.size != 1:
            raise RoughdogError(f"resolution: expected a scalar, got shape {res.shape}")
        resolution = float(res.reshape(()))
        if not (RESOLUTION_MIN_M <= resolution <= RESOLUTION_MAX_M):
            raise RoughdogError(
                f"resolution: {resolution!r} m per cell is outside "
                f"[{RESOLUTION_MIN_M}, {RESOLUTION_MAX_M}]"
            )
        origin = _vector(self.origin, "origin", 2)
        start = _vector(self.start, "start", 3)
        goal = _vector(self.goal, "goal", 2)
        if abs(start[2]) > MAX_ABS_YAW_RAD:
            raise RoughdogError(f"start: yaw {start[2]:.4g} rad is outside [-2 pi, 2 pi]")
        for key, value in (("terrain_id", self.terrain_id), ("name", self.name)):
            if not isinstance(value, str):
                raise RoughdogError(f"{key}: expected a string, got {type(value).__name__}")
        set_ = object.__setattr__
        set_(self, "heights", _read_only(heights))
        set_(self, "resolution", resolution)
        set_(self, "origin", _read_only(origin))
        set_(self, "start", _read_only(start))
        set_(self, "goal", _read_only(goal))
        x_min, x_max, y_min, y_max = self.extent_m
        for key, xy in (("start", start[:2]), ("goal", goal)):
            if not self.contains(xy[0], xy[1]):
                raise RoughdogError(
                    f"{key}: ({xy[0]:.4g}, {xy[1]:.4g}) m is off the map "
                    f"x [{x_min:.4g}, {x_max:.4g}], y [{y_min:.4g}, {y_max:.4g}]"
                )
        if np.linalg.norm(goal - start[:2]) < resolution:
            raise RoughdogError("goal: coincides with the start position")

    # Grid geometry.
    @property
    def nx(self) -> int:
        return int(self.heights.shape[1])

    @property
    def ny(self) -> int:
        return int(self.heights.shape[0])

    @property
    def x_m(self) -> np.ndarray:
        """Cell-centre x coordinates (nx,), world frame."""
        return self.origin[0] + self.resolution * np.arange(self.nx)

    @property
    def y_m(self) -> np.ndarray:
        """Cell-centre y coordinates (ny,), world frame."""
        return self.origin[1] + self.resolution * np.arange(self.ny)

    @property
    def extent_m(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the cell centres: where the interpolant is defined."""
        x0, y0 = (float(v) for v in self.origin)
        return (
            x0,
            x0 + (self.nx - 1) * self.resolution,
            y0,
            y0 + (self.ny - 1) * self.resolution,
        )

    def contains(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """True where (x, y) lies inside the closed cell-centre extent (vectorised)."""
        x_min, x_max, y_min, y_max = self.extent_m
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        return (x >= x_min) & (x <= x_max) & (y >= y_min) & (y <= y_max)

    def nearest_cell(
        self, x: np.ndarray | float, y: np.ndarray | float
    ) -> tuple[np.ndarray, np.ndarray]:
        """(row j, column i) of the cell centre nearest each (x, y), clamped to the grid."""
        u = (np.asarray(x, dtype=float) - self.origin[0]) / self.resolution
        v = (np.asarray(y, dtype=float) - self.origin[1]) / self.resolution
        return (
            np.clip(np.rint(v).astype(np.intp), 0, self.ny - 1),
            np.clip(np.rint(u).astype(np.intp), 0, self.nx - 1),
        )

    # Surface queries.
    def _cell(self, x: np.ndarray | float, y: np.ndarray | float):
        """Lower-left cell indices, fractions in it, and in-range masks for (x, y)."""
        u = (np.asarray(x, dtype=float) - self.origin[0]) / self.resolution
        v = (np.asarray(y, dtype=float) - self.origin[1]) / self.resolution
        u, v = np.broadcast_arrays(u, v)
        in_u = (u >= 0) & (u <= self.nx - 1)
        in_v = (v >= 0) & (v <= self.ny - 1)
        u = np.clip(u, 0, self.nx - 1)
        v = np.clip(v, 0, self.ny - 1)
        i0 = np.clip(np.floor(u).astype(int), 0, self.nx - 2)
        j0 = np.clip(np.floor(v).astype(int), 0, self.ny - 2)
        return i0, j0, u - i0, v - j0, in_u, in_v

    def _corners(self, i0: np.ndarray, j0: np.ndarray):
        h = self.heights
        return h[j0, i0], h[j0, i0 + 1], h[j0 + 1, i0], h[j0 + 1, i0 + 1]

    def height(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """Terrain z (m) at world (x, y): bilinear on cell centres, clamped outside the grid."""
        i0, j0, fx, fy, _, _ = self._cell(x, y)
        h00, h10, h01, h11 = self._corners(i0, j0)
        return (1 - fy) * ((1 - fx) * h00 + fx * h10) + fy * ((1 - fx) * h01 + fx * h11)

    def gradient(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """(..., 2) array of (dz/dx, dz/dy) of the bilinear interpolant; 0 across a clamp."""
        i0, j0, fx, fy, in_u, in_v = self._cell(x, y)
        h00, h10, h01, h11 = self._corners(i0, j0)
        dz_dx = ((1 - fy) * (h10 - h00) + fy * (h11 - h01)) / self.resolution
        dz_dy = ((1 - fx) * (h01 - h00) + fx * (h11 - h10)) / self.resolution
        return np.stack([np.where(in_u, dz_dx, 0.0), np.where(in_v, dz_dy, 0.0)], axis=-1)

    def normal(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """(..., 3) unit upward surface normals (-dz/dx, -dz/dy, 1) / norm."""
        g = self.gradient(x, y)
        n = np.concatenate([-g, np.ones(g.shape[:-1] + (1,))], axis=-1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    @property
    def start_height_m(self) -> float:
        """Terrain z under the body start position."""
        return float(self.height(self.start[0], self.start[1]))

    @property
    def max_height_m(self) -> float:
        """Height of the highest terrain point above the start: max(heights) - z(start)."""
        return float(self.heights.max()) - self.start_height_m

    # Course geometry.
    @property
    def direction(self) -> np.ndarray:
        """Unit (2,) vector from the start position to the goal point."""
        d = self.goal - self.start[:2]
        return d / np.linalg.norm(d)

    def crossed_goal(self, p_xy: np.ndarray) -> np.ndarray | bool:
        """True where point(s) (..., 2) are on or past the goal line (perpendicular to
        start->goal through `goal`)."""
        p_xy = np.asarray(p_xy, dtype=float)
        past = (p_xy - self.goal) @ self.direction >= 0.0
        return bool(past) if np.ndim(past) == 0 else past

    # Variants.
    def with_heights(self, heights: np.ndarray) -> HeightMap:
        """The same course with a new height grid (validated like any other)."""
        return dataclasses.replace(self, heights=heights)

    def downsampled(self, factor: int) -> HeightMap:
        """A coarser map (block means of factor x factor cells) covering the same cell
        footprint, for rendering. Edges are padded by replication when factor does not
        divide the grid; the new cell [0, 0] is centred on the old block's centre."""
        if int(factor) != factor or factor < 1:
            raise RoughdogError(f"factor: expected a positive integer, got {factor!r}")
        f = int(factor)
        if f == 1:
            return self
        ny2, nx2 = -(-self.ny // f), -(-self.nx // f)
        if ny2 < 2 or nx2 < 2:
            raise RoughdogError(f"factor: {f} leaves fewer than 2 cells along an axis")
        padded = np.pad(self.heights, ((0, ny2 * f - self.ny), (0, nx2 * f - self.nx)), mode="edge")
        coarse = padded.reshape(ny2, f, nx2, f).mean(axis=(1, 3))
        return dataclasses.replace(
            self,
            heights=coarse,
            resolution=self.resolution * f,
            origin=self.origin + 0.5 * (f - 1) * self.resolution,
        )
