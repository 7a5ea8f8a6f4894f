"""The demonstrations file: round trip, relative course files, malformed files refused by
name, and atomic saves that leave the old file whole on failure."""

import json

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.conventions import Leg
from roughdog.experiments.courses import CourseSpec
from roughdog.learning.demos import (Demonstrations, FootstepAdvice, RouteAdvice,
                                     load_demonstrations, save_demonstrations)
from roughdog.terrain import make_course, save_npz

SPEC = CourseSpec("rocks", 8.0, 0, "A")


def sample():
    d = Demonstrations().with_course(SPEC.label, SPEC)
    d = d.add(RouteAdvice(SPEC.label, np.array([[0.25, 0.0], [1.0, 0.1], [2.0, 0.0]])))
    return d.add(FootstepAdvice(SPEC.label, Leg.BL, np.arange(12.0).reshape(4, 3) / 10,
                                np.array([0.5, 0.0]), 0.1, np.array([0.45, 0.1])))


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


@pytest.mark.parametrize("edit, message", [
    (lambda d: d.update(format="other/1"), "format"),
    (lambda d: d.update(extra=1), "unknown key"),
    (lambda d: d["route_advice"][0].update(course="nowhere"), "route_advice\\[0\\].course"),
    (lambda d: d["route_advice"][0].update(path_xy_m=[[0, 0, 0]]), "shape K x 2"),
    (lambda d: d["route_advice"][0].update(path_xy_m=[[0, 0]]), "at least two"),
    (lambda d: d["footstep_advice"][0].update(leg="XX"), "footstep_advice\\[0\\].leg"),
    (lambda d: d["footstep_advice"][0].pop("stance_W_m"), "missing 'stance_W_m'"),
    (lambda d: d["footstep_advice"][0].update(box_yaw_rad="a"), "finite number"),
    (lambda d: d["footstep_advice"][0].update(foothold_xy_m=[1, None]), "array of numbers|NaN"),
    (lambda d: d["courses"][SPEC.label].update(family="C"), "family"),
    (lambda d: d.update(route_advice={}), "expected a list"),
])
def test_malformed_files_are_refused_by_name(tmp_path, edit, message):
    doc = sample().to_json()
    edit(doc)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(RoughdogError, match=message):
        load_demonstrations(path)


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
