"""Board generators: one function per terrain class of the paper's Tables 1, 7 and 8.

Each takes (grid, height_m, rng) and returns the full (ny, nx) height grid with the start
platform at z = 0. `height_m` is the paper's "max height": the highest board point above the
start platform, exact to grid rounding (for every class but flat). Sizes are chosen for the
LittleDog (2.7 kg, ~0.2 m between fore and hind hips, 15 cm legs, body 14 cm above ground):
treads and modules are longer than its stance, vertical faces are one-cell sharp.
"""

from __future__ import annotations

import numpy as np

from roughdog.terrain.layout import (
    CourseGrid,
    blend_in_out,
    crest_modules,
    log_profile,
    modules,
    rock_mosaic,
    scale_board_max,
)

GAP_WIDTH_M = 0.145
GAP_FLOOR_Z_M = -0.2  # deeper than a leg: nothing to stand on in the gap
BARRIER_THICKNESS_M = 0.03


def flat(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Level floor everywhere (height_m is ignored): the baseline for gait speed."""
    return np.zeros(grid.X.shape)


def rocks(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Mosaic of 4-8 cm rock blocks with peaks in [0.1 H, H], rescaled so the tallest is H
    (the paper's rocks boards: 6.4, 8.0, 10.5, 11.7 cm); goal platform at 0."""
    z = rock_mosaic(grid, rng, grid.board_x0_m, grid.board_x1_m, 0.1 * height_m, height_m)
    return grid.assemble(z * scale_board_max(grid, z, height_m))


def slope(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """A plane ramp (0.8-1.1 m long, so 4-8 deg at the paper's heights) up to H, then flat
    at H through the goal platform."""
    ramp_len = rng.uniform(0.8, 1.1)
    x_ramp = grid.board_x0_m + rng.uniform(0.0, grid.board_x1_m - grid.board_x0_m - ramp_len)
    z = height_m * np.clip((grid.X - x_ramp) / ramp_len, 0.0, 1.0)
    return grid.assemble(z, goal_z_m=height_m)


def steps(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Staircase of three risers (each about H/3, jittered, summing to H) with 30-36 cm
    treads, longer than the stance so all four feet fit on one; goal platform at H."""
    risers = rng.dirichlet([8.0, 8.0, 8.0]) * height_m
    x_riser = (
        grid.board_x0_m
        + rng.uniform(0.1, 0.2)
        + np.concatenate([[0.0], np.cumsum(rng.uniform(0.30, 0.36, 2))])
    )
    z = np.zeros(grid.X.shape)
    for x_r, dz in zip(x_riser, risers):
        z += np.where(grid.X >= x_r, dz, 0.0)
    z[grid.X >= x_riser[-1]] = height_m  # the top tread is exactly H, free of round-off
    return grid.assemble(z, goal_z_m=height_m)


def scaled_steps(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Three separate blocks of growing height (~H/3, ~2H/3, H), 20-25 cm long with 10-13 cm
    of floor before each: a step up and a step down at each scale; goal platform at 0."""
    tops = np.array([rng.uniform(0.25, 0.4), rng.uniform(0.55, 0.75), 1.0]) * height_m
    z = np.zeros(grid.X.shape)
    x = grid.board_x0_m
    for top in tops:
        x += rng.uniform(0.10, 0.13)
        length = rng.uniform(0.20, 0.25)
        z[(grid.X >= x) & (grid.X < x + length)] = top
        x += length
    return grid.assemble(z)


def barrier(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """A 3 cm thick wall of height H across the whole path, somewhere in the board's middle
    0.4 m (the robot must step over it, or use the barrier-cross maneuver); goal at 0."""
    x_wall = rng.uniform(grid.board_x0_m + 0.4, grid.board_x1_m - 0.4 - BARRIER_THICKNESS_M)
    z = np.where((grid.X >= x_wall) & (grid.X < x_wall + BARRIER_THICKNESS_M), height_m, 0.0)
    return grid.assemble(z)


def _log_radius(rng: np.random.Generator, rise_m: float, cap_m: float) -> float:
    """A log radius near its rise above the base (~half-cylinder), never so small that it
    would float (r >= rise / 2), capped to keep neighbouring logs apart."""
    r_min = max(0.5 * rise_m, 0.02)
    return float(np.clip(rise_m * rng.uniform(0.9, 1.3), r_min, max(cap_m, r_min)))


def logs(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Three or four round logs across the path (yawed up to +-0.15 rad), crests in
    [0.6 H, H] with the tallest exactly H, roughly half-cylinders; goal platform at 0."""
    n = int(rng.integers(3, 5))
    pitch = (grid.board_x1_m - grid.board_x0_m) / n
    rises = rng.uniform(0.6, 1.0, n) * height_m
    rises[rng.integers(n)] = height_m
    z = np.zeros(grid.X.shape)
    for k, rise in enumerate(rises):
        x_axis = grid.board_x0_m + (k + 0.5) * pitch + rng.uniform(-0.03, 0.03)
        r = _log_radius(rng, rise, 0.4 * pitch)
        z = np.maximum(z, log_profile(grid, x_axis, rng.uniform(-0.15, 0.15), r, rise))
    return grid.assemble(z)


def modular_logs(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Three modules (~40 cm) at base heights in [0, 0.4 H], each with one log across it
    (crest 0.5-1.0 of the remaining height); the highest crest is exactly H. Module edges
    are sharp steps; goal platform at 0."""
    bounds, bases, rises = crest_modules(grid, height_m, rng)
    z = np.zeros(grid.X.shape)
    for k in range(3):
        on = (grid.X >= bounds[k]) & (grid.X < bounds[k + 1])
        x_axis = 0.5 * (bounds[k] + bounds[k + 1]) + rng.uniform(-0.04, 0.04)
        r = _log_radius(rng, rises[k], 0.1)
        log = log_profile(grid, x_axis, rng.uniform(-0.1, 0.1), r, bases[k] + rises[k])
        z[on] = np.maximum(bases[k], log[on])
    return grid.assemble(z)


def modular_rocks(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Three modules (~40 cm) at base heights in [0, 0.5 H], each covered with rocks rising
    0.1-0.5 H above its base; rescaled so the board's top is exactly H; goal at 0."""
    bounds = modules(rng, grid.board_x0_m, grid.board_x1_m, 3)
    z = np.zeros(grid.X.shape)
    for k in range(3):
        base = rng.uniform(0.0, 0.5) * height_m
        patch = rock_mosaic(grid, rng, bounds[k], bounds[k + 1], 0.1 * height_m, 0.5 * height_m)
        on = (grid.X >= bounds[k]) & (grid.X < bounds[k + 1])
        z[on] = base + patch[on]
    return grid.assemble(z * scale_board_max(grid, z, height_m))


def sloped_rocks(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Rocks (0.1-0.5 H) on an incline rising 0.5 H over the board; rescaled so the top
    is exactly H. The goal platform continues at the incline's end height."""
    along = (grid.X - grid.board_x0_m) / (grid.board_x1_m - grid.board_x0_m)
    incline = 0.5 * height_m * np.clip(along, 0.0, 1.0)
    z = incline + rock_mosaic(
        grid, rng, grid.board_x0_m, grid.board_x1_m, 0.1 * height_m, 0.5 * height_m
    )
    scale = scale_board_max(grid, z, height_m)
    return grid.assemble(z * scale, goal_z_m=0.5 * height_m * scale)


def gap(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """A 14.5 cm gap across the path, 0.2 m deep (no foothold), after 35-75 cm of board;
    the far side and goal platform are raised by H."""
    x_gap = rng.uniform(grid.board_x0_m + 0.35, grid.board_x1_m - 0.45 - GAP_WIDTH_M)
    z = np.where(grid.X < x_gap, 0.0, height_m)
    z[(grid.X >= x_gap) & (grid.X < x_gap + GAP_WIDTH_M)] = GAP_FLOOR_Z_M
    return grid.assemble(z, goal_z_m=height_m)


def side_slope(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """The board tilts about the centre line (left or right side up) so its edges reach +-H
    (about 14 deg at 10 cm); the tilt twists in and out over 15-25 cm at each end so the
    surface meets the flat platforms without steps; goal at 0."""
    side = rng.choice([-1.0, 1.0])
    w = blend_in_out(grid, rng.uniform(0.15, 0.25), rng.uniform(0.15, 0.25))
    return grid.assemble(side * height_m * w * grid.Y / grid.y_edge_m)


def v_ditch(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """A V-shaped ditch along the path: bottom at z = 0 on the centre line, walls rising to
    rims of height H at |y| = 25-35 cm (so left and right feet stand on opposite walls),
    flat beyond; blended in and out over 15-25 cm; goal at 0."""
    half_width = rng.uniform(0.25, 0.35)
    w = blend_in_out(grid, rng.uniform(0.15, 0.25), rng.uniform(0.15, 0.25))
    return grid.assemble(height_m * w * np.minimum(np.abs(grid.Y) / half_width, 1.0))
