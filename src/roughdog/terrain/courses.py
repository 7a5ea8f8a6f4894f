"""Courses named as users name them: a terrain class (generated) or a `.npz` file."""

from __future__ import annotations

import collections
import dataclasses
import functools
from pathlib import Path

from roughdog.terrain import HeightMap, load_npz, make_course
from roughdog.terrain.generators import SHAPES

DEFAULT_HEIGHT_CM = 6.4


@dataclasses.dataclass(frozen=True)
class CourseSpec:
    """A generated board (`terrain` is a class name, `shape` one of its generators, None
    for its first) or a file (`terrain` ends in .npz)."""

    terrain: str
    height_cm: float = DEFAULT_HEIGHT_CM
    board_seed: int = 0
    family: str = "A"
    shape: str | None = None
    classed: bool = True  # False: loaded with no class, as a user's own file may be

    def __post_init__(self) -> None:
        # A class's first shape is the class as it was: one spec, one label, one identity.
        makers = SHAPES.get(self.terrain)
        if makers is not None and self.shape == next(iter(makers)):
            object.__setattr__(self, "shape", None)

    @property
    def kind(self) -> str:
        """The class, and the shape after it unless it is the class's first ("-noclass"
        after both for a course loaded with no class)."""
        kind = self.terrain if self.shape is None else f"{self.terrain}-{self.shape}"
        return kind + self._no_class

    @property
    def _no_class(self) -> str:
        return "" if self.classed else "-noclass"

    @property
    def is_file(self) -> bool:
        return self.terrain.endswith(".npz")

    @property
    def label(self) -> str:
        if self.is_file:
            return Path(self.terrain).stem + self._no_class
        if self.terrain == "flat":  # height means nothing on flat ground
            return f"flat-{self.family}{self.board_seed}{self._no_class}"
        return f"{self.kind}-{self.family}{self.board_seed}-{self.height_cm:g}cm"

    def pool_label(self, n_boards: int) -> str:
        """The label of a row pooling `n_boards` boards of this kind (class, shape, family,
        height)."""
        if self.is_file or self.terrain == "flat" or n_boards < 2:
            return self.label
        return f"{self.kind}-{self.family}x{n_boards}-{self.height_cm:g}cm"


def pool_labels(specs) -> dict[str, str]:
    """Each course's label -> the report row it joins: boards of one kind (class, shape,
    family, height) share a row, a course alone keeps its own label."""
    kinds = collections.Counter((c.kind, c.family, c.height_cm) for c in specs)
    return {c.label: c.pool_label(kinds[(c.kind, c.family, c.height_cm)]) for c in specs}


@functools.lru_cache(maxsize=32)
def load_course(spec: CourseSpec) -> HeightMap:
    """The course a spec names; bad names or files raise RoughdogError."""
    if spec.is_file:
        course = load_npz(spec.terrain)
    else:
        course = make_course(
            spec.terrain,
            height_m=spec.height_cm / 100.0,
            seed=spec.board_seed,
            family=spec.family,
            shape=spec.shape,
        )
    if spec.classed:
        return course
    return dataclasses.replace(course, terrain_id="", name=f"{course.name}-noclass")
