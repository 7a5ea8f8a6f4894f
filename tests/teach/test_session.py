"""The teaching page's session without a browser: what it plans, what advice it takes and
refuses (wrong types, NaN, off the map: the file untouched), that every change is on disk at
once, and that retraining changes the plan."""

import json
import re

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.control.walk.config import WalkConfig
from roughdog.planning.footstep_cost import CostWeights
from roughdog.teach.session import TeachSession
from roughdog.terrain.courses import CourseSpec

SPEC = CourseSpec("rocks", 8.0, 0, "A")


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    uniform = CostWeights(tuple(1.0 for _ in CostWeights().values))
    return TeachSession(
        SPEC,
        tmp_path_factory.mktemp("teach") / "demos.json",
        uniform,
        footsteps=WalkConfig().footstep_config(),
    )


def test_the_plan_is_drawn_from_start_to_goal(session):
    s = session.state()
    assert s["course"] == SPEC.label and len(s["steps"]) > 40
    assert session.course.crossed_goal(np.array(s["route"][-1]))
    for step in s["steps"][:10]:
        box = np.array(step["box"])
        assert np.all(box.min(axis=0) - 1e-9 <= step["xy"]) and np.all(
            step["xy"] <= box.max(axis=0) + 1e-9
        )


def test_the_page_previews_the_steps_the_walk_takes(session):
    # Each search box is framed where the walk frames it: its centre the walk's target
    # distance ahead of the feet's centre along the route (the advice corrects the walk's step).
    d_walk = WalkConfig().footsteps.d_body_m
    for step in session.steps[:8]:
        s0, _ = session.route.nearest(step.stance_W[:, :2].mean(axis=0))
        s1, point = session.route.nearest(step.box_centre_xy)
        np.testing.assert_allclose(point, step.box_centre_xy, atol=1e-9)  # on the route
        assert s1 - s0 == pytest.approx(d_walk, abs=1e-6)


def test_advice_is_checked_saved_and_learned(session):
    with pytest.raises(RoughdogError, match="goal line"):
        session.add_route([[0.25, 0.0], [1.0, 0.0]])
    with pytest.raises(RoughdogError, match="no planned footstep"):
        session.add_footstep(10_000, [0.5, 0.0])
    step = session.state()["steps"][30]
    with pytest.raises(RoughdogError, match="outside that step's search box"):
        session.add_footstep(30, np.array(step["xy"]) + 0.2)
    assert not session.path.exists()  # nothing refused reached the file

    session.add_route([[0.25, 0.0], [1.0, 0.05], [2.0, 0.05]])
    box = np.array(step["box"])
    session.add_footstep(30, box.mean(axis=0))
    doc = json.loads(session.path.read_text())
    assert len(doc["route_advice"]) == 1 and len(doc["footstep_advice"]) == 1

    before = [s["xy"] for s in session.state()["steps"]]
    message = session.retrain()
    assert "retrained on 1 footstep and 1 route advice" in message
    assert [s["xy"] for s in session.state()["steps"]] != before
    assert session.weights != CostWeights(tuple(1.0 for _ in CostWeights().values))


@pytest.mark.parametrize(
    "index, foothold, reason",
    [
        (True, [0.5, 0.0], "expected an integer, got bool"),
        (3.0, [0.5, 0.0], "expected an integer, got float"),
        ("3", [0.5, 0.0], "expected an integer, got str"),
        (30, [np.nan, np.nan], "finite coordinates"),
        (30, np.array([np.inf, 0.0]), "finite coordinates"),
        (30, [0.5, 10.0], "leaves the map"),
        (30, [0.5], "[x, y] pairs of numbers"),
        (30, None, "[x, y] pairs of numbers"),
    ],
)
def test_bad_footsteps_leave_the_file_as_it_was(session, index, foothold, reason):
    before = session.path.read_bytes() if session.path.exists() else None
    with pytest.raises(RoughdogError, match=re.escape(reason)):
        session.add_footstep(index, foothold)
    assert (session.path.read_bytes() if session.path.exists() else None) == before


@pytest.mark.parametrize(
    "route, reason",
    [
        ([[0.25, 0.0], [np.nan, 0.0], [2.0, 0.0]], "finite coordinates"),
        ([[0.25, 0.0], [1.0, -5.0], [2.0, 0.0]], "leaves the map"),
        ([[0.25, 0.0], [False, 0.0], [2.0, 0.0]], "[x, y] pairs of numbers"),
        ("0.25 0 2 0", "[x, y] pairs of numbers"),
    ],
)
def test_bad_routes_leave_the_file_as_it_was(session, route, reason):
    before = session.path.read_bytes() if session.path.exists() else None
    with pytest.raises(RoughdogError, match=re.escape(reason)):
        session.add_route(route)
    assert (session.path.read_bytes() if session.path.exists() else None) == before
