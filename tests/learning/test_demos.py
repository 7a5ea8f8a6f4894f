"""The demonstrations file: round trip, relative course files, malformed or oversized files
refused by name in one line, and atomic saves that leave the old file whole on failure."""

import dataclasses
import json
import pathlib

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.conventions import Leg
from roughdog.learning.demos import (
    MAX_COURSES,
    MAX_FILE_BYTES,
    MAX_FOOTSTEP_ADVICE,
    MAX_ROUTE_ADVICE,
    MAX_ROUTE_POINTS,
    Demonstrations,
    FootstepAdvice,
    RouteAdvice,
    load_demonstrations,
    save_demonstrations,
)
from roughdog.terrain import make_course, save_npz
from roughdog.terrain.courses import CourseSpec

SPEC = CourseSpec("rocks", 8.0, 0, "A")


def sample():
    d = Demonstrations().with_course(SPEC.label, SPEC)
    d = d.add(RouteAdvice(SPEC.label, np.array([[0.25, 0.0], [1.0, 0.1], [2.0, 0.0]])))
    return d.add(
        FootstepAdvice(
            SPEC.label,
            Leg.BL,
            np.arange(12.0).reshape(4, 3) / 10,
            np.array([0.5, 0.0]),
            0.1,
            np.array([0.45, 0.1]),
        )
    )


def test_round_trip(tmp_path):
    path = save_demonstrations(sample(), tmp_path / "demos.json")
    back = load_demonstrations(path)
    assert back.courses == {SPEC.label: SPEC}
    np.testing.assert_allclose(back.route_advice[0].path_xy_m, sample().route_advice[0].path_xy_m)
    f = back.footstep_advice[0]
    assert f.leg is Leg.BL and f.box_yaw_rad == pytest.approx(0.1)
    np.testing.assert_allclose(f.stance_W_m, np.arange(12.0).reshape(4, 3) / 10)


def test_course_files_are_relative_to_the_demonstrations(tmp_path):
    save_npz(make_course("flat", height_m=0.05, seed=0), tmp_path / "board.npz")
    spec = CourseSpec(str(tmp_path / "board.npz"))
    path = save_demonstrations(Demonstrations().with_course("board", spec), tmp_path / "d.json")
    assert json.loads(path.read_text())["courses"]["board"] == {"terrain": "board.npz"}
    assert load_demonstrations(path).courses["board"].terrain == str(tmp_path / "board.npz")


def deep(n):
    v = 0.0
    for _ in range(n):
        v = [v]
    return v


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d.update(format="other/1"), "format"),
        (lambda d: d.update(extra=1), "unknown key"),
        (lambda d: d["route_advice"][0].update(course="nowhere"), r"route_advice\[0\].course"),
        (
            lambda d: d["route_advice"][0].update(path_xy_m=[[0, 0, 0]]),
            r"path_xy_m\[0\]: expected shape K x 2",
        ),
        (lambda d: d["route_advice"][0].update(path_xy_m=[[0, 0]]), "at least two"),
        (lambda d: d["footstep_advice"][0].update(leg="XX"), r"footstep_advice\[0\].leg"),
        (lambda d: d["footstep_advice"][0].pop("stance_W_m"), "missing 'stance_W_m'"),
        (lambda d: d["footstep_advice"][0].update(box_yaw_rad="a"), "finite number"),
        (
            lambda d: d["footstep_advice"][0].update(foothold_xy_m=[1, None]),
            r"foothold_xy_m\[1\]: expected a finite number, got None",
        ),
        (lambda d: d["courses"][SPEC.label].update(family="C"), "family"),
        (lambda d: d.update(route_advice={}), "expected a list"),
        # types checked before use: no OverflowError, TypeError or numbers from bools and strings
        (lambda d: d["footstep_advice"][0].update(box_yaw_rad=10**400), r"box_yaw_rad: .*1329-bit"),
        (
            lambda d: d["footstep_advice"][0]["stance_W_m"][2].__setitem__(0, 10**400),
            r"stance_W_m\[2\]\[0\]: expected a finite number",
        ),
        (
            lambda d: d["footstep_advice"][0].update(leg=[]),
            r"footstep_advice\[0\].leg: .*empty list",
        ),
        (
            lambda d: d["route_advice"][0].update(course={}),
            r"route_advice\[0\].course: .*empty object",
        ),
        (
            lambda d: d["footstep_advice"][0]["stance_W_m"][0].__setitem__(1, True),
            r"stance_W_m\[0\]\[1\]: expected a finite number, got True",
        ),
        (
            lambda d: d["route_advice"][0]["path_xy_m"][1].__setitem__(0, "1.0"),
            r"path_xy_m\[1\]\[0\]: .*'1.0'",
        ),
        (
            lambda d: d["footstep_advice"][0].update(box_centre_xy_m=[[0.5], [0.0]]),
            r"box_centre_xy_m\[0\]: expected a finite number",
        ),
        (
            lambda d: d["footstep_advice"][0].update(foothold_xy_m=deep(500)),
            r"foothold_xy_m: expected shape 2",
        ),
        (lambda d: d["footstep_advice"][0].update(box_yaw_rad=float("nan")), "box_yaw_rad"),
        (lambda d: d["footstep_advice"][0].update(extra=1), r"footstep_advice\[0\]: unknown key"),
        (lambda d: d["courses"][SPEC.label].update(height_cm=float("inf")), "height_cm"),
        (lambda d: d["courses"][SPEC.label].update(height_cm=0), r"height_cm: 0 is outside"),
        (lambda d: d["courses"][SPEC.label].update(height_cm=800), r"height_cm: 800 is outside"),
        (lambda d: d["courses"][SPEC.label].update(height_cm="8"), "height_cm: expected a finite"),
        (lambda d: d["courses"][SPEC.label].update(board_seed=-1), r"board_seed: .*got -1"),
        (lambda d: d["courses"][SPEC.label].update(board_seed=2.0), "board_seed"),
        (lambda d: d["courses"][SPEC.label].update(board_seed=True), "board_seed"),
        (lambda d: d["courses"][SPEC.label].update(board_seed=10**400), "board_seed"),
        (lambda d: d["courses"][SPEC.label].update(family=["A"]), "family: .*a list of 1 items"),
        (lambda d: d["courses"][SPEC.label].update(terrain="lava"), "terrain: unknown 'lava'"),
        (lambda d: d["courses"][SPEC.label].update(terrain=7), "terrain: expected"),
        (lambda d: d["courses"][SPEC.label].update(terrain="b.npz"), "a .npz course takes no"),
        (lambda d: d.update(courses={"a\nb": {"terrain": "flat"}}), "courses: expected a name"),
        (lambda d: d.update(courses=[]), "courses: expected an object"),
        (
            lambda d: d["route_advice"][0].update(path_xy_m=[[0.3, 0.0], [60.0, 0.0], [2.0, 0.0]]),
            r"path_xy_m: 117.7 m long; at most 100 m",
        ),
    ],
)
def test_malformed_files_are_refused_by_name(tmp_path, edit, message):
    doc = sample().to_json()
    edit(doc)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(RoughdogError, match=message) as info:
        load_demonstrations(path)
    assert str(info.value).startswith(f"{path}: ") and "\n" not in str(info.value)
    assert len(str(info.value)) < 300


@pytest.mark.parametrize(
    "key, n, limit",
    [
        ("courses", MAX_COURSES + 1, "at most 8"),
        ("route_advice", MAX_ROUTE_ADVICE + 1, "at most 100"),
        ("footstep_advice", MAX_FOOTSTEP_ADVICE + 1, "at most 1000"),
        ("path_xy_m", MAX_ROUTE_POINTS + 1, "at most 2000"),
    ],
)
def test_counts_are_capped(tmp_path, key, n, limit):
    doc = sample().to_json()
    if key == "courses":
        doc["courses"].update({f"c{k}": {"terrain": "flat"} for k in range(n - 1)})
    elif key == "path_xy_m":
        doc["route_advice"][0]["path_xy_m"] = [[0.3, 0.0]] * (n - 1) + [[2.0, 0.0]]
    else:
        doc[key] = doc[key] * n
    path = tmp_path / "big.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(RoughdogError, match=f"{key}: {n} .*{limit}"):
        load_demonstrations(path)


def test_a_route_of_a_million_points_is_refused_by_size_before_parsing(tmp_path):
    """The issue's 4.5 GiB file: refused by its size, read no further than the limit."""
    path = tmp_path / "huge.json"
    with path.open("w") as f:
        f.write('{"format": "roughdog-demos/1", "route_advice": [{"path_xy_m": [')
        f.write("[0.30000, 0.00000], " * 1_000_000)
        f.write("[2.0, 0.0]]}]}")
    assert path.stat().st_size > MAX_FILE_BYTES
    with pytest.raises(RoughdogError, match=f"huge.json: larger than {MAX_FILE_BYTES} bytes"):
        load_demonstrations(path)


@pytest.mark.parametrize(
    "text, message",
    [
        ("[" * 200_000 + "]" * 200_000, "nested too deep"),
        ('{"format": "roughdog-demos/1", "x": ' + "9" * 5000 + "}", "digits"),
        ('{"format": "roughdog-demos/1", "courses": {}, "courses": {}}', "'courses' given twice"),
        (b"\xff\xfe\x00", "decode"),
    ],
)
def test_unparseable_files_are_refused(tmp_path, text, message):
    path = tmp_path / "bad.json"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    with pytest.raises(RoughdogError, match=f"bad.json: not valid JSON .*{message}"):
        load_demonstrations(path)


def test_the_limits_are_kept_when_advice_is_added():
    """The teaching page adds advice one by one: it must not write a file it cannot read."""
    d = Demonstrations().with_course(SPEC.label, SPEC)
    with pytest.raises(RoughdogError, match="at most 2000"):
        d.add(RouteAdvice(SPEC.label, np.zeros((MAX_ROUTE_POINTS + 1, 2))))
    a = sample().footstep_advice[0]
    d = dataclasses.replace(d, footstep_advice=(a,) * MAX_FOOTSTEP_ADVICE)
    with pytest.raises(RoughdogError, match="at most 1000"):
        d.add(a)
    for k in range(MAX_COURSES - 1):
        d = d.with_course(f"c{k}", CourseSpec("flat"))
    with pytest.raises(RoughdogError, match="at most 8 courses"):
        d.with_course("one-more", CourseSpec("flat"))


def test_the_shipped_demonstrations_load():
    folder = pathlib.Path(__file__).parents[2] / "experiments" / "demos"
    for path in sorted(folder.glob("*.json")):
        demos = load_demonstrations(path)
        assert demos.source == str(path)
        assert demos.courses and (demos.footstep_advice or demos.route_advice)


def test_not_json_and_missing_files(tmp_path):
    (tmp_path / "x.json").write_text("{nope")
    with pytest.raises(RoughdogError, match="not valid JSON"):
        load_demonstrations(tmp_path / "x.json")
    with pytest.raises(RoughdogError, match="cannot read"):
        load_demonstrations(tmp_path / "missing.json")


def test_failed_save_leaves_the_old_file(tmp_path, monkeypatch):
    path = save_demonstrations(sample(), tmp_path / "demos.json")
    before = path.read_text()

    def boom(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr("roughdog.learning.demos.os.replace", boom)
    with pytest.raises(OSError):
        save_demonstrations(Demonstrations(), path)
    assert path.read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["demos.json"]
