"""The learned gait selector's pieces: the ground's features against geometry worked by hand,
the logistic fit against data drawn from a known model, and model files refused in one line."""

import json
import math

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.learning.gait_fit import fit_gait_model
from roughdog.planning.gait_model import FEATURES, SHIPPED, GaitModel, ground_features
from roughdog.planning.route import Route
from roughdog.planning.stance import home_offsets_B
from roughdog.terrain import HeightMap, make_course

HOME = home_offsets_B()[:, :2]


def _course(heights: np.ndarray) -> HeightMap:
    return HeightMap(
        heights, 0.005, np.array([0.0, -0.4]), np.array([0.25, 0.0, 0.0]), np.array([1.9, 0.0])
    )


def _stance(course: HeightMap, x_m: float) -> np.ndarray:
    xy = HOME + [x_m, 0.0]
    return np.column_stack([xy, course.height(xy[:, 0], xy[:, 1])])


def test_a_plane_is_smooth_and_its_slope_is_the_ramps():
    x = (np.arange(440) + 0.5) * 0.005
    grade = 0.1  # 10 cm a metre
    course = _course(np.tile(grade * x, (160, 1)))
    route = Route.straight(course)
    f = dict(zip(FEATURES, ground_features(course, route, _stance(course, 1.0), HOME, 0.1)))
    assert f["roughness_cm"] == pytest.approx(0.0, abs=1e-6)
    assert f["plane_slope_deg"] == pytest.approx(math.degrees(math.atan(grade)), abs=1e-6)
    assert f["edge_slope_deg"] == pytest.approx(math.degrees(math.atan(grade)), abs=1e-6)
    feet_x = HOME[:, 0] + 1.0
    assert f["leg_height_diff_cm"] == pytest.approx(100 * grade * np.ptp(feet_x), abs=1e-6)


def test_rocks_are_rough_and_flat_ground_is_not():
    rocks = make_course("rocks", height_m=0.078, seed=0, family="A")
    flat = make_course("flat", height_m=0.05, seed=0, family="A")
    f_rocks = ground_features(rocks, Route.straight(rocks), _stance(rocks, 1.0), HOME, 0.1)
    f_flat = ground_features(flat, Route.straight(flat), _stance(flat, 1.0), HOME, 0.1)
    assert np.all(f_flat == 0.0)
    assert f_rocks[0] > 2.0 and f_rocks[3] > 20.0  # cm of departure from a plane; degrees


def test_the_fit_recovers_a_known_logistic_model():
    rng = np.random.default_rng(0)
    X = rng.normal(size=(4000, 4)) * [2.0, 3.0, 1.0, 10.0] + [1.0, 2.0, 0.5, 8.0]
    w_true, b_true = np.array([1.5, -0.5, 0.0, 1.0]), -1.0
    u = (X - X.mean(axis=0)) / X.std(axis=0)
    y = rng.uniform(size=len(X)) < 1.0 / (1.0 + np.exp(-(u @ w_true + b_true)))
    fit = fit_gait_model(X, y, l2=1e-4)
    assert fit.converged
    np.testing.assert_allclose(fit.model.weights, w_true, atol=0.15)
    assert fit.model.bias == pytest.approx(b_true, abs=0.15)


def test_a_saved_model_loads_back_and_bad_files_are_refused(tmp_path):
    model = GaitModel((1.0, 0.0, 0.5, 0.2), -2.0, (0, 0, 0, 0), (1, 1, 1, 1), "test")
    path = tmp_path / "m.json"
    model.save(path)
    assert GaitModel.load(path) == model
    assert model.p_fail(np.zeros(4)) == pytest.approx(1 / (1 + math.exp(2.0)))
    assert model.p_fail(np.array([5.0, 0, 0, 0])) == pytest.approx(1 / (1 + math.exp(-3.0)))
    doc = json.loads(path.read_text())
    for change, words in [
        ({"features": ["a", "b"]}, "other features"),
        ({"weights": [1.0]}, "needs 4"),
        ({"scale": [1, 1, 0, 1]}, "positive"),
        ({"bias": "x"}, "not a gait model"),
    ]:
        path.write_text(json.dumps({**doc, **change}))
        with pytest.raises(RoughdogError, match=words) as info:
            GaitModel.load(path)
        assert "\n" not in str(info.value)
    with pytest.raises(RoughdogError, match="not a gait model"):
        GaitModel.load(tmp_path / "missing.json")


def test_fitting_needs_both_outcomes():
    with pytest.raises(RoughdogError, match="failed and runs that did not"):
        fit_gait_model(np.zeros((5, 4)), np.zeros(5, dtype=bool))


def test_the_shipped_model_loads():
    model = GaitModel.load(SHIPPED)
    assert model.trained_on and model.p_fail(np.zeros(4)) < 0.5  # level ground is safe
