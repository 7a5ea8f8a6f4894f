"""Demonstrations for HAL: the expert's advice at both levels, and its file format.

A demonstrations file is JSON (`roughdog-demos/1`):

    {
      "format": "roughdog-demos/1",
      "courses": {
        "rocks-A0-8cm": {"terrain": "rocks", "height_cm": 8.0, "board_seed": 0, "family": "A"}
      },
      "route_advice": [
        {"course": "rocks-A0-8cm", "path_xy_m": [[0.25, 0.0], [0.9, 0.1], [2.0, 0.0]]}
      ],
      "footstep_advice": [
        {"course": "rocks-A0-8cm", "leg": "FL",
         "stance_W_m": [[x, y, z], [x, y, z], [x, y, z], [x, y, z]],
         "box_centre_xy_m": [x, y], "box_yaw_rad": 0.0,
         "foothold_xy_m": [x, y]}
      ]
    }

`courses` names each course once: a generated board (the fields of `CourseSpec`) or
`{"terrain": "file.npz"}`, a path relative to the demonstrations file. Route advice is a
body path (x, y in m, world frame) that must reach the goal line. Footstep advice says: from
this stance (feet FL, FR, BL, BR, foot centres), `leg` should step to `foothold_xy_m` rather
than wherever the planner put it; `box_centre_xy_m` and `box_yaw_rad` are the target body
centre and heading that framed the planner's search box for that step, so that the advice is
compared against exactly the candidates the planner had.

Limits, far above what a teaching session writes (the shipped file: 10 kB, one course, one
route of 14 points, 24 footstep advice) and low enough that any file, refused or not, is read
in well under 1 GiB: `MAX_FILE_BYTES`, `MAX_COURSES`, `MAX_ROUTE_ADVICE`,
`MAX_FOOTSTEP_ADVICE`, `MAX_ROUTE_POINTS` and `MAX_ROUTE_LENGTH_M` (a route's points are
resampled every cell on the way, so its length bounds the work too). Whether the advice lies on
its course's map is checked where the courses are loaded (`hal.check_advice`).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from roughdog import RoughdogError, show_value
from roughdog.conventions import Leg
from roughdog.files import read_json, write_text_atomic
from roughdog.terrain.courses import CourseSpec
from roughdog.terrain.generators import FAMILIES, MAX_HEIGHT_M, TERRAIN_CLASSES

FORMAT = "roughdog-demos/1"
MAX_FILE_BYTES = 16 * 2**20
MAX_COURSES = 8  # each loaded course holds about 40 MB of planners and route features
MAX_ROUTE_ADVICE = 100  # each is planned once per round of constraint generation
MAX_FOOTSTEP_ADVICE = 1000
MAX_ROUTE_POINTS = 2000
MAX_ROUTE_LENGTH_M = 100.0  # 45 times the 2.2 m course
MAX_LABEL_CHARS = 200
MAX_SEED = 2**63 - 1


@dataclasses.dataclass(frozen=True, eq=False)
class RouteAdvice:
    course: str
    path_xy_m: np.ndarray  # (K, 2)


@dataclasses.dataclass(frozen=True, eq=False)
class FootstepAdvice:
    course: str
    leg: Leg
    stance_W_m: np.ndarray  # (4, 3)
    box_centre_xy_m: np.ndarray  # (2,)
    box_yaw_rad: float
    foothold_xy_m: np.ndarray  # (2,)


@dataclasses.dataclass(frozen=True, eq=False)
class Demonstrations:
    courses: dict[str, CourseSpec] = dataclasses.field(default_factory=dict)
    route_advice: tuple[RouteAdvice, ...] = ()
    footstep_advice: tuple[FootstepAdvice, ...] = ()
    source: str = "demonstrations"  # where they were read from, for messages

    def with_course(self, label: str, spec: CourseSpec) -> Demonstrations:
        courses = {**self.courses, label: spec}
        if len(courses) > MAX_COURSES:
            raise RoughdogError(f"{self.source}: at most {MAX_COURSES} courses")
        return dataclasses.replace(self, courses=courses)

    def add(self, advice: RouteAdvice | FootstepAdvice) -> Demonstrations:
        """With one more advice, refused past the file's limits (it could not be read back)."""
        if advice.course not in self.courses:
            raise RoughdogError(f"advice names course {advice.course!r}, which is not listed")
        if isinstance(advice, RouteAdvice):
            _route_size(_Reader(self.source), advice.path_xy_m, "route advice")
            return dataclasses.replace(
                self, route_advice=_capped(self, self.route_advice, advice, MAX_ROUTE_ADVICE)
            )
        return dataclasses.replace(
            self, footstep_advice=_capped(self, self.footstep_advice, advice, MAX_FOOTSTEP_ADVICE)
        )

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "courses": {k: _spec_json(s) for k, s in self.courses.items()},
            "route_advice": [
                {"course": a.course, "path_xy_m": a.path_xy_m.round(5).tolist()}
                for a in self.route_advice
            ],
            "footstep_advice": [
                {
                    "course": a.course,
                    "leg": a.leg.name,
                    "stance_W_m": a.stance_W_m.round(5).tolist(),
                    "box_centre_xy_m": a.box_centre_xy_m.round(5).tolist(),
                    "box_yaw_rad": round(a.box_yaw_rad, 6),
                    "foothold_xy_m": a.foothold_xy_m.round(5).tolist(),
                }
                for a in self.footstep_advice
            ],
        }


def _capped(demos: Demonstrations, items: tuple, item: Any, limit: int) -> tuple:
    if len(items) >= limit:
        raise RoughdogError(f"{demos.source}: at most {limit} {type(item).__name__} per file")
    return items + (item,)


def _spec_json(spec: CourseSpec) -> dict[str, Any]:
    if spec.is_file:
        return {"terrain": spec.terrain}
    return {
        "terrain": spec.terrain,
        "height_cm": spec.height_cm,
        "board_seed": spec.board_seed,
        "family": spec.family,
    }


# ----------------------------------------------------------------------------- reading
class _Reader:
    """Strict field access that names the offending place in the file. Types are checked
    before use: numpy would take strings and booleans for numbers and overflow on huge
    integers, and unhashable values would fail dictionary look-ups."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, where: str, msg: str):
        raise RoughdogError(f"{self.source}: {where}: {msg}")

    def obj(self, value: Any, where: str, keys: tuple[str, ...] | None = None) -> dict:
        """An object, with none but `keys` (any, if None)."""
        if not isinstance(value, dict):
            self.fail(where, f"expected an object, got {show_value(value)}")
        unknown = [] if keys is None else [k for k in value if k not in keys]
        if unknown:
            self.fail(
                where,
                f"unknown key(s) {', '.join(map(show_value, unknown[:5]))}"
                f"{' ...' if len(unknown) > 5 else ''}; known: {', '.join(keys)}",
            )
        return value

    def field(self, d: dict, key: str, where: str) -> Any:
        if key not in d:
            self.fail(where, f"missing {key!r}")
        return d[key]

    def list(self, value: Any, where: str, limit: int) -> list:
        if not isinstance(value, list):
            self.fail(where, f"expected a list, got {show_value(value)}")
        if len(value) > limit:
            self.fail(where, f"{len(value)} entries; at most {limit}")
        return value

    def text(self, value: Any, where: str) -> str:
        if (
            not isinstance(value, str)
            or not value
            or len(value) > MAX_LABEL_CHARS
            or not value.isprintable()
        ):
            self.fail(
                where,
                f"expected a name of 1 to {MAX_LABEL_CHARS} printable characters, "
                f"got {show_value(value)}",
            )
        return value

    def number(self, value: Any, where: str) -> float:
        x = math.nan
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            try:
                x = float(value)
            except OverflowError:
                pass
        if not math.isfinite(x):
            self.fail(where, f"expected a finite number, got {show_value(value)}")
        return x

    def array(self, value: Any, where: str, shape: tuple[int, ...], limit: int = 0) -> np.ndarray:
        """Numbers nested as `shape` says; a 0 is any length up to `limit`."""
        want = " x ".join(str(d or "K") for d in shape)

        def rows(v: Any, at: str, dims: tuple[int, ...]) -> list:
            n = dims[0] or None
            if not isinstance(v, list) or (n is not None and len(v) != n):
                self.fail(at, f"expected shape {want}, got {show_value(v)}")
            if n is None and len(v) > limit:
                self.fail(at, f"{len(v)} entries; at most {limit}")
            if len(dims) == 1:
                return [self.number(x, f"{at}[{i}]") for i, x in enumerate(v)]
            return [rows(x, f"{at}[{i}]", dims[1:]) for i, x in enumerate(v)]

        return np.array(rows(value, where, shape), dtype=float).reshape([d or -1 for d in shape])


def _route_size(r: _Reader, path: np.ndarray, where: str) -> None:
    """Refuse a route the learner could not use (a point) or should not take on (the limits)."""
    if len(path) < 2:
        r.fail(where, "needs at least two points")
    if len(path) > MAX_ROUTE_POINTS:
        r.fail(where, f"{len(path)} points; at most {MAX_ROUTE_POINTS}")
    length = float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
    if length > MAX_ROUTE_LENGTH_M:
        r.fail(where, f"{length:.4g} m long; at most {MAX_ROUTE_LENGTH_M:g} m")


def _course_spec(r: _Reader, d: Any, where: str, base: Path) -> CourseSpec:
    d = r.obj(d, where, ("terrain", "height_cm", "board_seed", "family"))
    terrain = r.field(d, "terrain", where)
    if not isinstance(terrain, str) or not terrain.isprintable() or not terrain:
        r.fail(
            f"{where}.terrain", f"expected a class name or a .npz path, got {show_value(terrain)}"
        )
    if terrain.endswith(".npz"):
        if len(d) > 1:
            r.fail(where, "a .npz course takes no height_cm, board_seed or family")
        path = Path(terrain)
        return CourseSpec(str(path if path.is_absolute() else base / path))
    if terrain not in TERRAIN_CLASSES:
        r.fail(
            f"{where}.terrain",
            f"unknown {show_value(terrain)}; known: {', '.join(TERRAIN_CLASSES)} or a .npz path",
        )
    height = r.number(d.get("height_cm", 6.4), f"{where}.height_cm")
    if not 0.0 < height <= 100 * MAX_HEIGHT_M:
        r.fail(f"{where}.height_cm", f"{height:g} is outside (0, {100 * MAX_HEIGHT_M:g}] cm")
    seed = d.get("board_seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        r.fail(f"{where}.board_seed", f"expected an integer in [0, 2**63), got {show_value(seed)}")
    family = d.get("family", "A")
    if not isinstance(family, str) or family not in FAMILIES:
        r.fail(
            f"{where}.family", f"expected one of {', '.join(FAMILIES)}, got {show_value(family)}"
        )
    return CourseSpec(terrain, height, seed, family)


def parse_demonstrations(
    doc: Any, *, source: str = "demonstrations", base: Path = Path(".")
) -> Demonstrations:
    """Demonstrations from a parsed JSON document; anything malformed is refused by name."""
    r = _Reader(source)
    doc = r.obj(doc, "top level", ("format", "courses", "route_advice", "footstep_advice"))
    if doc.get("format") != FORMAT:
        r.fail("format", f"expected {FORMAT!r}, got {show_value(doc.get('format'))}")
    listed = r.obj(doc.get("courses", {}), "courses")
    if len(listed) > MAX_COURSES:
        r.fail("courses", f"{len(listed)} courses; at most {MAX_COURSES}")
    courses = {
        r.text(k, "courses"): _course_spec(r, v, f"courses.{k}", base) for k, v in listed.items()
    }

    def course_of(d: dict, where: str) -> str:
        name = r.field(d, "course", where)
        if not isinstance(name, str):
            r.fail(f"{where}.course", f"expected a course label, got {show_value(name)}")
        if name not in courses:
            r.fail(f"{where}.course", f"{show_value(name)} is not listed in 'courses'")
        return name

    routes, steps = [], []
    for k, item in enumerate(r.list(doc.get("route_advice", []), "route_advice", MAX_ROUTE_ADVICE)):
        where = f"route_advice[{k}]"
        d = r.obj(item, where, ("course", "path_xy_m"))
        path = r.array(
            r.field(d, "path_xy_m", where), f"{where}.path_xy_m", (0, 2), MAX_ROUTE_POINTS
        )
        _route_size(r, path, f"{where}.path_xy_m")
        routes.append(RouteAdvice(course_of(d, where), path))
    for k, item in enumerate(
        r.list(doc.get("footstep_advice", []), "footstep_advice", MAX_FOOTSTEP_ADVICE)
    ):
        where = f"footstep_advice[{k}]"
        d = r.obj(
            item,
            where,
            ("course", "leg", "stance_W_m", "box_centre_xy_m", "box_yaw_rad", "foothold_xy_m"),
        )
        leg = r.field(d, "leg", where)
        if not isinstance(leg, str) or leg not in Leg.__members__:
            r.fail(
                f"{where}.leg",
                f"expected one of {', '.join(Leg.__members__)}, got {show_value(leg)}",
            )
        steps.append(
            FootstepAdvice(
                course_of(d, where),
                Leg[leg],
                r.array(r.field(d, "stance_W_m", where), f"{where}.stance_W_m", (4, 3)),
                r.array(r.field(d, "box_centre_xy_m", where), f"{where}.box_centre_xy_m", (2,)),
                r.number(r.field(d, "box_yaw_rad", where), f"{where}.box_yaw_rad"),
                r.array(r.field(d, "foothold_xy_m", where), f"{where}.foothold_xy_m", (2,)),
            )
        )
    return Demonstrations(courses, tuple(routes), tuple(steps), source)


def load_demonstrations(path: str | os.PathLike) -> Demonstrations:
    """The demonstrations in a file, refused by name if malformed or over the limits."""
    p = Path(path)
    doc = read_json(p, max_bytes=MAX_FILE_BYTES)
    return parse_demonstrations(doc, source=str(p), base=p.parent)


def save_demonstrations(demos: Demonstrations, path: str | os.PathLike) -> Path:
    """Write atomically (a temp file renamed over the target): a crash leaves the old file.
    File courses are written relative to the file's folder where they lie under it."""
    p = Path(path)
    doc = demos.to_json()
    for key, spec in demos.courses.items():
        if spec.is_file:
            try:
                rel = Path(spec.terrain).resolve().relative_to(p.parent.resolve())
                doc["courses"][key]["terrain"] = str(rel)
            except ValueError:
                doc["courses"][key]["terrain"] = str(Path(spec.terrain).resolve())
    write_text_atomic(p, json.dumps(doc, indent=1) + "\n")
    return p


__all__ = [
    "FORMAT",
    "MAX_COURSES",
    "MAX_FILE_BYTES",
    "MAX_FOOTSTEP_ADVICE",
    "MAX_ROUTE_ADVICE",
    "MAX_ROUTE_LENGTH_M",
    "MAX_ROUTE_POINTS",
    "Demonstrations",
    "FootstepAdvice",
    "RouteAdvice",
    "load_demonstrations",
    "parse_demonstrations",
    "save_demonstrations",
]
