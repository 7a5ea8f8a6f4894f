"""Course geometry shared by every board generator, and the shape primitives they compose.

A course runs along +x: a flat start platform at z = 0, the terrain board, a flat goal
platform. Its footprint is [0, 2.2] x [-0.4, 0.4] m (a longer board makes it longer; y = 0 is
the centre line); cell centres
sit half a cell inside. The body starts 0.25 m into the start platform facing +x; the goal
point is 0.25 m before the course's far end.
"""

from __future__ import annotations

import dataclasses
from functools import cached_property

import numpy as np
from scipy.spatial import cKDTree

from roughdog.terrain.heightmap import HeightMap

START_PLATFORM_LEN_M = 0.5
BOARD_LEN_M = 1.2
GOAL_PLATFORM_LEN_M = 0.5
COURSE_WIDTH_M = 0.8
BODY_START_X_M = 0.25  # body centre on the start platform
GOAL_BEFORE_END_M = 0.25  # goal point this far before the course's far end


@dataclasses.dataclass(frozen=True)
class CourseGrid:
    """Cell-centre coordinates of a course at `resolution_m`, and its board limits (m)."""

    resolution_m: float = 0.005
    board_len_m: float = BOARD_LEN_M  # longer for a course of several kinds of ground

    @property
    def length_m(self) -> float:
        return START_PLATFORM_LEN_M + self.board_len_m + GOAL_PLATFORM_LEN_M

    @property
    def board_x0_m(self) -> float:
        return START_PLATFORM_LEN_M

    @property
    def board_x1_m(self) -> float:
        return START_PLATFORM_LEN_M + self.board_len_m

    @cached_property
    def x_m(self) -> np.ndarray:
        nx = int(round(self.length_m / self.resolution_m))
        return (np.arange(nx) + 0.5) * self.resolution_m

    @cached_property
    def y_m(self) -> np.ndarray:
        ny = int(round(COURSE_WIDTH_M / self.resolution_m))
        return (np.arange(ny) + 0.5) * self.resolution_m - 0.5 * ny * self.resolution_m

    @cached_property
    def X(self) -> np.ndarray:
        """(ny, nx) x of every cell centre."""
        return np.broadcast_to(self.x_m[None, :], (self.y_m.size, self.x_m.size))

    @cached_property
    def Y(self) -> np.ndarray:
        """(ny, nx) y of every cell centre."""
        return np.broadcast_to(self.y_m[:, None], (self.y_m.size, self.x_m.size))

    @property
    def y_edge_m(self) -> float:
        """Largest |y| of a cell centre: where a full-width lateral profile peaks."""
        return float(self.y_m[-1])

    def on_board(self) -> np.ndarray:
        """(ny, nx) bool: cells on the terrain board (between the platforms)."""
        return (self.X >= self.board_x0_m) & (self.X < self.board_x1_m)

    def assemble(self, board_z: np.ndarray, goal_z_m: float = 0.0) -> np.ndarray:
        """Full height grid: start platform at 0, `board_z` on the board, goal platform at
        `goal_z_m`. Whatever `board_z` holds off the board is discarded."""
        z = np.where(self.X < self.board_x0_m, 0.0, board_z)
        return np.where(self.X >= self.board_x1_m, goal_z_m, z)

    def heightmap(self, heights: np.ndarray, *, terrain_id: str, name: str) -> HeightMap:
        x_end = self.x_m[-1] + 0.5 * self.resolution_m
        return HeightMap(
            heights=heights,
            resolution=self.resolution_m,
            origin=np.array([self.x_m[0], self.y_m[0]]),
            start=np.array([BODY_START_X_M, 0.0, 0.0]),
            goal=np.array([x_end - GOAL_BEFORE_END_M, 0.0]),
            terrain_id=terrain_id,
            name=name,
        )


def scale_board_max(grid: CourseGrid, board_z: np.ndarray, height_m: float) -> float:
    """Factor that makes the board's highest cell exactly `height_m` (z >= 0 boards)."""
    top = float(board_z[grid.on_board()].max())
    return height_m / top if top > 0 else 1.0


def rock_mosaic(
    grid: CourseGrid,
    rng: np.random.Generator,
    x0_m: float,
    x1_m: float,
    rock_lo_m: float,
    rock_hi_m: float,
    spacing_m: float = 0.06,
    rim_fraction: float = 0.5,
) -> np.ndarray:
    """(ny, nx) irregular rock blocks over x in [x0, x1) (0 elsewhere).

    Rock centres are a jittered grid of `spacing_m` (cells of roughly 4-8 cm, like the
    fist-sized rocks of the LittleDog boards); each cell of the grid belongs to the nearest
    centre (Voronoi). Each rock's peak lies in [rock_lo, rock_hi], alike among neighbours
    (a smooth random field over ~18 cm patches plus scatter), and the rock is a
    rounded boulder: a flat-topped dome that falls to `rim_fraction` of its peak at the
    nominal rim, so
    neighbouring rocks meet in a step of a few centimetres between sloped sides (real rocks
    set in a board) rather than in cliffs as tall as the rocks themselves.
    """
    xs = np.arange(x0_m + 0.5 * spacing_m, x1_m, spacing_m)
    ys = np.arange(grid.y_m[0] + 0.5 * spacing_m, grid.y_m[-1] + spacing_m, spacing_m)
    cx, cy = np.meshgrid(xs, ys)
    centres = np.stack([cx.ravel(), cy.ravel()], axis=1)
    centres += rng.uniform(-0.4, 0.4, centres.shape) * spacing_m
    # Neighbouring rocks are alike (a board rises and falls in patches), with some scatter.
    patch = rng.uniform(0.0, 1.0, (len(ys) // 3 + 3, len(xs) // 3 + 3))
    pj = (centres[:, 1] - ys[0]) / (3 * spacing_m)
    pi = (centres[:, 0] - xs[0]) / (3 * spacing_m)
    from scipy.ndimage import map_coordinates

    smooth = map_coordinates(patch, [pj + 1, pi + 1], order=1, mode="nearest")
    mix = np.clip(0.65 * smooth + 0.35 * rng.uniform(0.0, 1.0, len(centres)), 0.0, 1.0)
    peaks = rock_lo_m + (rock_hi_m - rock_lo_m) * mix
    inside = (grid.X >= x0_m) & (grid.X < x1_m)
    pts = np.stack([grid.X[inside], grid.Y[inside]], axis=1)
    dist, idx = cKDTree(centres).query(pts)
    rim_drop = (1.0 - rim_fraction) * peaks[idx]
    dome = np.minimum(dist / (0.5 * spacing_m), 1.0) ** 4  # flat top, rounded shoulders
    z = np.zeros(grid.X.shape)
    z[inside] = np.maximum(peaks[idx] - rim_drop * dome, 0.0)
    return z


def log_profile(
    grid: CourseGrid, x_axis_m: float, yaw_rad: float, radius_m: float, top_z_m: float
) -> np.ndarray:
    """(ny, nx) surface of a round log lying across the path (-inf where it is absent).

    The axis passes through (x_axis, 0) at `yaw_rad` from the y axis; the log's crest is at
    `top_z_m`, so a base below `top_z_m - 2 r` leaves it floating (callers keep
    radius >= height above base / 2; radius == height gives a half-cylinder).
    """
    d = (grid.X - x_axis_m) * np.cos(yaw_rad) + grid.Y * np.sin(yaw_rad)
    inside = np.abs(d) < radius_m
    z = np.full(grid.X.shape, -np.inf)
    z[inside] = top_z_m - radius_m + np.sqrt(radius_m**2 - d[inside] ** 2)
    return z


def blend_in_out(grid: CourseGrid, ramp_in_m: float, ramp_out_m: float) -> np.ndarray:
    """(ny, nx) weight rising linearly 0 -> 1 over the board's first `ramp_in_m`, 1 in the
    middle, and back to 0 over its last `ramp_out_m`: lets tilted boards meet the flat
    platforms without a step."""
    rise = (grid.X - grid.board_x0_m) / ramp_in_m
    fall = (grid.board_x1_m - grid.X) / ramp_out_m
    return np.clip(np.minimum(rise, fall), 0.0, 1.0)


def modules(rng: np.random.Generator, x0_m: float, x1_m: float, n: int) -> np.ndarray:
    """(n + 1,) x boundaries of `n` consecutive modules of jittered (+-15 %) lengths."""
    lengths = rng.uniform(0.85, 1.15, n)
    lengths *= (x1_m - x0_m) / lengths.sum()
    return x0_m + np.concatenate([[0.0], np.cumsum(lengths)])


def crest_modules(
    grid: CourseGrid, height_m: float, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Three modules across the board, each with a crest across it: (module bounds (4,),
    base heights in [0, 0.4 H] (3,), crests' rises above their bases (3,), 0.5-1.0 of the
    height left), the highest crest exactly H."""
    bounds = modules(rng, grid.board_x0_m, grid.board_x1_m, 3)
    bases = rng.uniform(0.0, 0.4, 3) * height_m
    rises = rng.uniform(0.5, 1.0, 3) * (height_m - bases)
    k_top = int(np.argmax(bases + rises))
    rises[k_top] = height_m - bases[k_top]
    return bounds, bases, rises
