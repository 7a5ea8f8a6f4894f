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
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from roughdog import RoughdogError
from roughdog.conventions import Leg
from roughdog.experiments.courses import CourseSpec
from roughdog.files import read_json, write_text_atomic

FORMAT = "roughdog-demos/1"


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

    def with_course(self, label: str, spec: CourseSpec) -> Demonstrations:
        return dataclasses.replace(self, courses={**self.courses, label: spec})

    def add(self, advice: RouteAdvice | FootstepAdvice) -> Demonstrations:
        if advice.course not in self.courses:
            raise RoughdogError(f"advice names course {advice.course!r}, which is not listed")
        if isinstance(advice, RouteAdvice):
            return dataclasses.replace(self, route_advice=self.route_advice + (advice,))
        return dataclasses.replace(self, footstep_advice=self.footstep_advice + (advice,))

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "courses": {k: _spec_json(s) for k, s in self.courses.items()},
            "route_advice": [{"course": a.course, "path_xy_m": a.path_xy_m.round(5).tolist()}
                             for a in self.route_advice],
            "footstep_advice": [{
                "course": a.course, "leg": a.leg.name,
                "stance_W_m": a.stance_W_m.round(5).tolist(),
                "box_centre_xy_m": a.box_centre_xy_m.round(5).tolist(),
                "box_yaw_rad": round(a.box_yaw_rad, 6),
                "foothold_xy_m": a.foothold_xy_m.round(5).tolist()}
                for a in self.footstep_advice],
        }


def _spec_json(spec: CourseSpec) -> dict[str, Any]:
    if spec.is_file:
        return {"terrain": spec.terrain}
    return {"terrain": spec.terrain, "height_cm": spec.height_cm,
            "board_seed": spec.board_seed, "family": spec.family}


# ----------------------------------------------------------------------------- reading
class _Reader:
    """Strict field access that names the offending place in the file."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, where: str, msg: str):
        raise RoughdogError(f"{self.source}: {where}: {msg}")

    def obj(self, value: Any, where: str) -> dict:
        if not isinstance(value, dict):
            self.fail(where, f"expected an object, got {type(value).__name__}")
        return value

    def field(self, d: dict, key: str, where: str) -> Any:
        if key not in d:
            self.fail(where, f"missing {key!r}")
        return d[key]

    def array(self, value: Any, where: str, shape: tuple[int | None, ...]) -> np.ndarray:
        try:
            a = np.array(value, dtype=float)
        except (TypeError, ValueError):
            self.fail(where, "expected an array of numbers")
        if a.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, a.shape)):
            want = " x ".join("K" if s is None else str(s) for s in shape)
            self.fail(where, f"expected shape {want}, got {' x '.join(map(str, a.shape))}")
        if not np.all(np.isfinite(a)):
            self.fail(where, "contains NaN or infinite values")
        return a

    def number(self, value: Any, where: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(where, f"expected a finite number, got {value!r}")
        return float(value)


def _course_spec(r: _Reader, d: dict, where: str, base: Path) -> CourseSpec:
    terrain = r.field(d, "terrain", where)
    if not isinstance(terrain, str) or not terrain:
        r.fail(where, "terrain must be a class name or a .npz path")
    unknown = sorted(set(d) - {"terrain", "height_cm", "board_seed", "family"})
    if unknown:
        r.fail(where, f"unknown key(s) {', '.join(unknown)}")
    if terrain.endswith(".npz"):
        path = Path(terrain)
        return CourseSpec(str(path if path.is_absolute() else base / path))
    height = r.number(d.get("height_cm", 6.4), f"{where}.height_cm")
    seed = d.get("board_seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int):
        r.fail(f"{where}.board_seed", f"expected an integer, got {seed!r}")
    family = d.get("family", "A")
    if family not in ("A", "B"):
        r.fail(f"{where}.family", f"expected 'A' or 'B', got {family!r}")
    return CourseSpec(terrain, height, seed, family)


def parse_demonstrations(doc: Any, *, source: str = "demonstrations",
                         base: Path = Path(".")) -> Demonstrations:
    """Demonstrations from a parsed JSON document; anything malformed is refused by name."""
    r = _Reader(source)
    doc = r.obj(doc, "top level")
    if doc.get("format") != FORMAT:
        r.fail("format", f"expected {FORMAT!r}, got {doc.get('format')!r}")
    unknown = sorted(set(doc) - {"format", "courses", "route_advice", "footstep_advice"})
    if unknown:
        r.fail("top level", f"unknown key(s) {', '.join(unknown)}")
    courses = {k: _course_spec(r, r.obj(v, f"courses.{k}"), f"courses.{k}", base)
               for k, v in r.obj(doc.get("courses", {}), "courses").items()}

    def course_of(d: dict, where: str) -> str:
        name = r.field(d, "course", where)
        if name not in courses:
            r.fail(f"{where}.course", f"{name!r} is not listed in 'courses'")
        return name

    routes, steps = [], []
    for k, item in enumerate(_list(r, doc, "route_advice")):
        where = f"route_advice[{k}]"
        d = r.obj(item, where)
        path = r.array(r.field(d, "path_xy_m", where), f"{where}.path_xy_m", (None, 2))
        if len(path) < 2:
            r.fail(f"{where}.path_xy_m", "needs at least two points")
        routes.append(RouteAdvice(course_of(d, where), path))
    for k, item in enumerate(_list(r, doc, "footstep_advice")):
        where = f"footstep_advice[{k}]"
        d = r.obj(item, where)
        leg = r.field(d, "leg", where)
        if leg not in Leg.__members__:
            r.fail(f"{where}.leg", f"expected one of {', '.join(Leg.__members__)}, got {leg!r}")
        steps.append(FootstepAdvice(
            course_of(d, where), Leg[leg],
            r.array(r.field(d, "stance_W_m", where), f"{where}.stance_W_m", (4, 3)),
            r.array(r.field(d, "box_centre_xy_m", where), f"{where}.box_centre_xy_m", (2,)),
            r.number(r.field(d, "box_yaw_rad", where), f"{where}.box_yaw_rad"),
            r.array(r.field(d, "foothold_xy_m", where), f"{where}.foothold_xy_m", (2,))))
    return Demonstrations(courses, tuple(routes), tuple(steps))


def _list(r: _Reader, doc: dict, key: str) -> list:
    value = doc.get(key, [])
    if not isinstance(value, list):
        r.fail(key, f"expected a list, got {type(value).__name__}")
    return value


def load_demonstrations(path: str | os.PathLike) -> Demonstrations:
    p = Path(path)
    doc = read_json(p)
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


__all__ = ["FORMAT", "Demonstrations", "FootstepAdvice", "RouteAdvice", "load_demonstrations",
           "parse_demonstrations", "save_demonstrations"]
