"""The terrain registry and `make_course`: a deterministic course for (class, height, seed,
family).

Seed families mirror the Learning Locomotion program: "A" boards are for development, "B"
boards (same classes, unseen layouts) for evaluation. The generator is
`default_rng([family_index, seed, class_index])`, so A and B differ, classes draw
independent layouts, and the height only scales a layout (same seed, same arrangement).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable

import numpy as np

from roughdog import RoughdogError
from roughdog.terrain import boards
from roughdog.terrain.heightmap import RESOLUTION_MIN_M, HeightMap
from roughdog.terrain.layout import CourseGrid

BoardFn = Callable[[CourseGrid, float, np.random.Generator], np.ndarray]

GENERATORS: dict[str, BoardFn] = {
    "flat": boards.flat,
    "rocks": boards.rocks,
    "slope": boards.slope,
    "steps": boards.steps,
    "modular_rocks": boards.modular_rocks,
    "barrier": boards.barrier,
    "modular_logs": boards.modular_logs,
    "logs": boards.logs,
    "gap": boards.gap,
    "sloped_rocks": boards.sloped_rocks,
    "side_slope": boards.side_slope,
    "v_ditch": boards.v_ditch,
    "scaled_steps": boards.scaled_steps,
}
TERRAIN_CLASSES: tuple[str, ...] = tuple(GENERATORS)
FAMILIES: tuple[str, ...] = ("A", "B")
MAX_HEIGHT_M = 0.3  # twice the leg length: anything above is a unit mistake
COURSE_RESOLUTION_MAX_M = 0.02  # coarser cells would blur a 3 cm barrier away


def make_course(
    terrain_class: str,
    *,
    height_m: float,
    seed: int,
    family: str = "A",
    resolution_m: float = 0.005,
) -> HeightMap:
    """A 2.2 m x 0.8 m course (0.5 m start platform, 1.2 m board, 0.5 m goal platform) of
    `terrain_class` whose board rises `height_m` above the start (see `boards`)."""
    if terrain_class not in GENERATORS:
        raise RoughdogError(
            f"terrain_class: unknown {terrain_class!r}; known: {', '.join(TERRAIN_CLASSES)}"
        )
    real = isinstance(height_m, numbers.Real) and not isinstance(height_m, bool)
    if not real or not math.isfinite(height_m):
        raise RoughdogError(f"height_m: expected a finite number, got {height_m!r}")
    if not 0.0 < height_m <= MAX_HEIGHT_M:
        raise RoughdogError(f"height_m: {height_m!r} m is outside (0, {MAX_HEIGHT_M}]")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise RoughdogError(f"seed: expected a non-negative integer, got {seed!r}")
    if family not in FAMILIES:
        raise RoughdogError(f"family: unknown {family!r}; known: {', '.join(FAMILIES)}")
    if not RESOLUTION_MIN_M <= resolution_m <= COURSE_RESOLUTION_MAX_M:
        raise RoughdogError(
            f"resolution_m: {resolution_m!r} is outside "
            f"[{RESOLUTION_MIN_M}, {COURSE_RESOLUTION_MAX_M}]"
        )
    rng = np.random.default_rng(
        [FAMILIES.index(family), int(seed), TERRAIN_CLASSES.index(terrain_class)]
    )
    grid = CourseGrid(float(resolution_m))
    heights = GENERATORS[terrain_class](grid, float(height_m), rng)
    name = f"{terrain_class}-{family}{int(seed)}-{100 * height_m:.1f}cm"
    return grid.heightmap(heights, terrain_id=terrain_class, name=name)
