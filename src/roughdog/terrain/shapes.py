"""Board generators of other ground shapes, so that each terrain class has more than one.

A walker tuned on one generator's boards can learn that generator rather than the class; the
shapes here make the same classes differently (the paper's classes, `boards.py`, come first):
isolated boulders with floor between, flat-topped blocks, stepping stones over a sunken floor,
a thick barrier at a slant, a narrower gap at a slant, square timbers, stairs at a slant, a hill.
Each takes (grid, height_m, rng) like `boards` and keeps its contract: the board's highest
point is exactly `height_m` above the start platform, to grid rounding.
"""

from __future__ import annotations

import numpy as np

from roughdog.terrain.boards import GAP_FLOOR_Z_M, GAP_WIDTH_M
from roughdog.terrain.layout import CourseGrid, crest_modules, modules, scale_board_max

STONE_SIDE_M = 0.06  # stepping stones: 6 cm square tops
STONE_PITCH_M = (0.085, 0.105)  # centre to centre, jittered
SUNKEN_FLOOR_M = 0.05  # the floor between stepping stones lies this far below their tops


def _place_discs(
    rng: np.random.Generator,
    x0_m: float,
    x1_m: float,
    y_edge_m: float,
    radii_m: tuple[float, float],
    gap_m: float,
    tries: int = 4000,
) -> list[tuple[float, float, float]]:
    """Discs (x, y, r) inside [x0, x1] x [-y_edge, y_edge], at least `gap_m` of floor
    apart: random sequential placement, so floor shows between every two."""
    discs: list[tuple[float, float, float]] = []
    for _ in range(tries):
        r = rng.uniform(*radii_m)
        x, y = rng.uniform(x0_m + r, x1_m - r), rng.uniform(-y_edge_m + r, y_edge_m - r)
        if all(np.hypot(x - a, y - b) >= r + c + gap_m for a, b, c in discs):
            discs.append((x, y, r))
    return discs


def _boulder_field(grid: CourseGrid, rng: np.random.Generator, x0_m: float, x1_m: float):
    """Rounded boulders (radii 3-8 cm, 1-4 cm of floor between) with peaks in [0.3, 1] of
    one: (ny, nx) heights before scaling, floor at 0."""
    z = np.zeros(grid.X.shape)
    for x, y, r in _place_discs(rng, x0_m, x1_m, grid.y_edge_m, (0.03, 0.08), 0.01):
        gap = rng.uniform(0.0, 0.03)  # beyond the 1 cm minimum
        r_eff = max(r - gap, 0.02)
        d2 = ((grid.X - x) ** 2 + (grid.Y - y) ** 2) / r_eff**2
        peak = rng.uniform(0.3, 1.0)
        z = np.maximum(z, peak * np.sqrt(np.clip(1.0 - d2, 0.0, None)))  # a half-ellipsoid
    return z


def boulders(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Rocks as isolated boulders rising from the floor: rounded, radii 3-8 cm, peaks
    30-100 % of H with the tallest exactly H, floor showing between them; goal at 0."""
    z = _boulder_field(grid, rng, grid.board_x0_m, grid.board_x1_m)
    return grid.assemble(z * scale_board_max(grid, z, height_m))


def _block_field(grid: CourseGrid, rng: np.random.Generator, x0_m: float, x1_m: float):
    """Flat-topped rectangular blocks (sides 5-12 cm, yawed up to 0.4 rad, 0-3 cm apart)
    with tops in [0.3, 1] of one: (ny, nx) heights before scaling, floor at 0."""
    z = np.zeros(grid.X.shape)
    for x, y, r in _place_discs(rng, x0_m, x1_m, grid.y_edge_m, (0.035, 0.085), 0.0):
        a, b = rng.uniform(0.6, 1.0, 2) * r / np.sqrt(2.0)  # half sides inside the disc
        yaw = rng.uniform(-0.4, 0.4)
        c, s = np.cos(yaw), np.sin(yaw)
        u = c * (grid.X - x) + s * (grid.Y - y)
        v = -s * (grid.X - x) + c * (grid.Y - y)
        z = np.where((np.abs(u) <= a) & (np.abs(v) <= b), np.maximum(z, rng.uniform(0.3, 1.0)), z)
    return z


def blocks(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Rocks as flat-topped blocks: sides 5-12 cm, yawed, tops 30-100 % of H (the tallest
    exactly H), floor between some; goal at 0."""
    z = _block_field(grid, rng, grid.board_x0_m, grid.board_x1_m)
    return grid.assemble(z * scale_board_max(grid, z, height_m))


def stones(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Stepping stones: 6 cm square tops on a jittered 8.5-10.5 cm grid, at H minus 0-1.5 cm
    (the tallest exactly H), over a floor 5 cm below the highest stone (or at 0 if H is
    lower); a few stones missing. Goal at 0."""
    floor = max(height_m - SUNKEN_FLOOR_M, 0.0)
    z = np.full(grid.X.shape, floor)
    pitch_x, pitch_y = rng.uniform(*STONE_PITCH_M, 2)
    half = 0.5 * STONE_SIDE_M
    xs = np.arange(grid.board_x0_m + half + 0.01, grid.board_x1_m - half, pitch_x)
    ys = np.arange(-grid.y_edge_m + half, grid.y_edge_m - half, pitch_y)
    ys += 0.5 * (grid.y_edge_m - half - ys[-1])  # centre the rows on the path
    tops: list[tuple[np.ndarray, float]] = []
    for x in xs:
        for y in ys:
            if rng.uniform() < 0.08:
                continue  # a missing stone
            cx, cy = x + rng.uniform(-0.01, 0.01), y + rng.uniform(-0.01, 0.01)
            on = (np.abs(grid.X - cx) <= half) & (np.abs(grid.Y - cy) <= half)
            tops.append((on, height_m - rng.uniform(0.0, 0.015)))
    k_top = int(np.argmax([t for _, t in tops]))
    for k, (on, t) in enumerate(tops):
        z[on] = height_m if k == k_top else t
    return grid.assemble(z)


def modular_boulders(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Three modules (~40 cm) at base heights in [0, 0.5 H], each with boulders rising
    up to 0.5 H above its base; rescaled so the board's top is exactly H; goal at 0."""
    return _modular(grid, height_m, rng, _boulder_field)


def modular_blocks(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Three modules (~40 cm) at base heights in [0, 0.5 H], each with flat-topped blocks
    rising up to 0.5 H above its base; rescaled so the board's top is exactly H; goal at 0."""
    return _modular(grid, height_m, rng, _block_field)


def _modular(grid: CourseGrid, height_m: float, rng: np.random.Generator, field) -> np.ndarray:
    bounds = modules(rng, grid.board_x0_m, grid.board_x1_m, 3)
    z = np.zeros(grid.X.shape)
    for k in range(3):
        base = rng.uniform(0.0, 0.5)
        patch = 0.5 * field(grid, rng, bounds[k], bounds[k + 1])
        on = (grid.X >= bounds[k]) & (grid.X < bounds[k + 1])
        z[on] = base + patch[on]
    return grid.assemble(z * scale_board_max(grid, z, height_m))


def _across(grid: CourseGrid, x_m: float, yaw_rad: float) -> np.ndarray:
    """(ny, nx) signed distance (m) along the path's direction from a line across it through
    (x_m, 0), turned by `yaw_rad` from straight across."""
    return (grid.X - x_m) * np.cos(yaw_rad) + grid.Y * np.sin(yaw_rad)


def slanted_barrier(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """A barrier of height H, 5-9 cm thick (a beam rather than a wall), slanted up to
    0.35 rad from straight across, in the board's middle 0.4 m; goal at 0."""
    thick = rng.uniform(0.05, 0.09)
    d = _across(grid, grid.board_x0_m + 0.6 + rng.uniform(-0.15, 0.15), rng.uniform(-0.35, 0.35))
    return grid.assemble(np.where(np.abs(d) <= 0.5 * thick, height_m, 0.0))


def slanted_gap(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """A gap 10-14.5 cm wide (along the path), slanted up to 0.25 rad from straight across,
    0.2 m deep, after 35-70 cm of board; the far side and goal raised by H."""
    width = rng.uniform(0.10, GAP_WIDTH_M)
    x_gap = rng.uniform(grid.board_x0_m + 0.4, grid.board_x1_m - 0.5 - width)
    d = _across(grid, x_gap, rng.uniform(-0.25, 0.25))
    z = np.where(d < 0.0, 0.0, height_m)
    z[(d >= 0.0) & (d < width)] = GAP_FLOOR_Z_M
    return grid.assemble(z, goal_z_m=height_m)


def timbers(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Three modules (~40 cm) at base heights in [0, 0.4 H], each with a square timber
    (6-10 cm wide, flat-topped, yawed up to 0.1 rad) across it; the highest top exactly H."""
    bounds, bases, rises = crest_modules(grid, height_m, rng)
    z = np.zeros(grid.X.shape)
    for k in range(3):
        on = (grid.X >= bounds[k]) & (grid.X < bounds[k + 1])
        mid = 0.5 * (bounds[k] + bounds[k + 1]) + rng.uniform(-0.04, 0.04)
        d = _across(grid, mid, rng.uniform(-0.1, 0.1))
        timber = np.where(np.abs(d) <= 0.5 * rng.uniform(0.06, 0.10), bases[k] + rises[k], 0.0)
        z[on] = np.maximum(bases[k], timber[on])
    return grid.assemble(z)


def slanted_stairs(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Three risers (about H/3 each, summing to H) slanted up to 0.3 rad from straight
    across, with 30-36 cm treads; goal platform at H."""
    risers = rng.dirichlet([8.0, 8.0, 8.0]) * height_m
    yaw = rng.uniform(-0.3, 0.3)
    x_riser = (
        grid.board_x0_m
        + rng.uniform(0.15, 0.2)
        + np.concatenate([[0.0], np.cumsum(rng.uniform(0.30, 0.36, 2))])
    )
    z = np.zeros(grid.X.shape)
    for x_r, dz in zip(x_riser, risers):
        z += np.where(_across(grid, x_r, yaw) >= 0.0, dz, 0.0)
    z[z >= height_m - 1e-12] = height_m  # the top tread exactly H
    return grid.assemble(z, goal_z_m=height_m)


def hill(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """A smooth hill across the path: up to H over 35-50 cm (a cosine profile, so the
    steepest part is steeper than a plane ramp's), a short top, and down to 0 again."""
    up, top = rng.uniform(0.35, 0.50), rng.uniform(0.05, 0.15)
    x0 = grid.board_x0_m + rng.uniform(0.0, grid.board_x1_m - grid.board_x0_m - 2 * up - top)
    s = np.clip((grid.X - x0) / up, 0.0, 1.0)
    s = np.minimum(s, np.clip((x0 + 2 * up + top - grid.X) / up, 0.0, 1.0))
    return grid.assemble(height_m * 0.5 * (1.0 - np.cos(np.pi * s)))
