"""The terrain registry and `make_course`: a deterministic course for (class, shape, height,
seed, family).

Each class is made by one or more generators of ground shape (`SHAPES`); the first is the
class's own (`boards`), the others come from `shapes`. Seed families mirror the Learning
Locomotion program: "A" boards are for development, "B" boards (same classes, unseen layouts)
for evaluation. The random generator is `default_rng([family_index, seed, class_index])` for a
class's first shape (and `[..., shape_index]` after it), so A and B differ, classes and shapes
draw independent layouts, and the height only scales a layout (same seed, same arrangement).
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Callable

import numpy as np

from roughdog import RoughdogError
from roughdog.terrain import boards, mixed, shapes
from roughdog.terrain.heightmap import RESOLUTION_MIN_M, HeightMap
from roughdog.terrain.layout import CourseGrid

BoardFn = Callable[[CourseGrid, float, np.random.Generator], np.ndarray]

SHAPES: dict[str, dict[str, BoardFn]] = {
    "flat": {"flat": boards.flat},
    "rocks": {
        "mosaic": boards.rocks,
        "boulders": shapes.boulders,
        "blocks": shapes.blocks,
        "stones": shapes.stones,
    },
    "slope": {"ramp": boards.slope, "hill": shapes.hill},
    "steps": {"stairs": boards.steps, "slanted": shapes.slanted_stairs},
    "modular_rocks": {
        "mosaic": boards.modular_rocks,
        "boulders": shapes.modular_boulders,
        "blocks": shapes.modular_blocks,
    },
    "barrier": {"wall": boards.barrier, "slanted": shapes.slanted_barrier},
    "modular_logs": {"round": boards.modular_logs, "timbers": shapes.timbers},
    "logs": {"round": boards.logs},
    "gap": {"trench": boards.gap, "slanted": shapes.slanted_gap},
    "sloped_rocks": {"mosaic": boards.sloped_rocks},
    "side_slope": {"tilt": boards.side_slope},
    "v_ditch": {"vee": boards.v_ditch},
    "scaled_steps": {"blocks": boards.scaled_steps},
    "mixed": {"rows": mixed.mixed},
}
UNCLASSED: frozenset[str] = frozenset({"mixed"})  # their courses carry no terrain class
BOARD_LEN_M: dict[str, float] = {"mixed": mixed.MIXED_BOARD_LEN_M}  # longer boards
TERRAIN_CLASSES: tuple[str, ...] = tuple(SHAPES)
FAMILIES: tuple[str, ...] = ("A", "B")
MAX_HEIGHT_M = 0.3  # twice the leg length: anything above is a unit mistake
COURSE_RESOLUTION_MAX_M = 0.02  # coarser cells would blur a 3 cm barrier away


def describe_shapes() -> dict[str, dict[str, str]]:
    """Each class -> each of its shapes -> the first sentence of its generator's docstring."""
    out: dict[str, dict[str, str]] = {}
    for terrain_class, makers in SHAPES.items():
        out[terrain_class] = {}
        for shape, fn in makers.items():
            text = " ".join((fn.__doc__ or "").split())
            out[terrain_class][shape] = re.split(r"(?<=[.;])\s", text, maxsplit=1)[0].rstrip(";.")
    return out


def make_course(
    terrain_class: str,
    *,
    height_m: float,
    seed: int,
    family: str = "A",
    shape: str | None = None,
    resolution_m: float = 0.005,
) -> HeightMap:
    """A 2.2 m x 0.8 m course (0.5 m start platform, 1.2 m board, 0.5 m goal platform; the
    board longer for the classes of `BOARD_LEN_M`) of `terrain_class` whose board rises
    `height_m` above the start, made by the generator `shape` (`SHAPES`; None: the class's
    first). Its `terrain_id` is the class, or empty for the classes of `UNCLASSED`."""
    if terrain_class not in SHAPES:
        raise RoughdogError(
            f"terrain_class: unknown {terrain_class!r}; known: {', '.join(TERRAIN_CLASSES)}"
        )
    known = tuple(SHAPES[terrain_class])
    shape = known[0] if shape is None else shape
    if shape not in known:
        raise RoughdogError(
            f"shape: {terrain_class} has no shape {shape!r}; known: {', '.join(known)}"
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
    entropy = [FAMILIES.index(family), int(seed), TERRAIN_CLASSES.index(terrain_class)]
    k_shape = known.index(shape)
    rng = np.random.default_rng(entropy + [k_shape] if k_shape else entropy)
    grid = CourseGrid(float(resolution_m), BOARD_LEN_M.get(terrain_class, CourseGrid.board_len_m))
    heights = SHAPES[terrain_class][shape](grid, float(height_m), rng)
    kind = terrain_class if k_shape == 0 else f"{terrain_class}-{shape}"
    name = f"{kind}-{family}{int(seed)}-{100 * height_m:.1f}cm"
    terrain_id = "" if terrain_class in UNCLASSED else terrain_class
    return grid.heightmap(heights, terrain_id=terrain_id, name=name)
