"""Footstep features (mirroring, support triangle, shapes) and the named cost weights."""

import json

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.conventions import Leg
from roughdog.planning.footstep_cost import (
    DEFAULT_WEIGHTS,
    FOOTSTEP_FEATURES,
    CostWeights,
    footstep_features,
    load_weights,
    save_weights,
    terrain_features,
    triangle_area_inradius,
)
from roughdog.terrain.features import compute_feature_maps


def plane_maps(gx, gy):
    y, x = np.mgrid[0:60, 0:60] * 0.005
    return compute_feature_maps(gx * x + gy * y, 0.005)


def test_names():
    assert len(FOOTSTEP_FEATURES) == 25 == len(set(FOOTSTEP_FEATURES))
    assert FOOTSTEP_FEATURES[-5:] == (
        "collision",
        "dist_nominal_m",
        "support_area_m2",
        "support_inradius_m",
        "const",
    )
    assert "slope_out_x_5" in FOOTSTEP_FEATURES and "slope_out_y_21" in FOOTSTEP_FEATURES
    assert set(DEFAULT_WEIGHTS) <= set(FOOTSTEP_FEATURES)


@pytest.mark.parametrize("leg", list(Leg))
def test_slopes_mirrored_outward(leg):
    xy = np.array([[0.15, 0.15]])
    k_x, k_y = FOOTSTEP_FEATURES.index("slope_out_x_7"), FOOTSTEP_FEATURES.index("slope_out_y_7")
    fx = terrain_features(plane_maps(0.2, 0.0), leg, xy, 0.0)[0]
    fy = terrain_features(plane_maps(0.0, 0.1), leg, xy, 0.0)[0]
    assert fx[k_x] == pytest.approx(0.2 * leg.fore_sign)
    assert fy[k_y] == pytest.approx(0.1 * leg.side_sign)
    assert fx[k_y] == pytest.approx(0.0, abs=1e-12) and fy[k_x] == pytest.approx(0.0, abs=1e-12)
    # Heading +90 deg: world +y is forward, world +x is to the right.
    fr = terrain_features(plane_maps(0.2, 0.0), leg, xy, np.pi / 2)[0]
    assert fr[k_x] == pytest.approx(0.0, abs=1e-12)
    assert fr[k_y] == pytest.approx(-0.2 * leg.side_sign)


def test_triangle_area_and_inradius():
    tri = np.array([[[0.0, 0.0], [3.0, 0.0], [0.0, 4.0]], [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]])
    area, r = triangle_area_inradius(tri)
    np.testing.assert_allclose(area, [6.0, 0.0])
    np.testing.assert_allclose(r, [1.0, 0.0], atol=1e-12)


def test_footstep_features_and_cost():
    fm = plane_maps(0.0, 0.0)
    cand = np.array([[0.1, 0.1, 0.01], [0.13, 0.14, 0.01]])
    support = np.tile(np.array([[0.0, 0.0], [0.3, 0.0], [0.0, 0.4]]), (2, 1, 1))
    phi = footstep_features(
        fm, Leg.FL, cand, np.array([0.1, 0.1, 0.01]), 0.0, support, np.array([False, True])
    )
    assert phi.shape == (2, 25)
    np.testing.assert_allclose(phi[:, :20], 0.0, atol=1e-12)
    np.testing.assert_allclose(phi[:, 20:], [[0, 0.0, 0.06, 0.1, 1], [1, 0.05, 0.06, 0.1, 1]])
    w = CostWeights()
    np.testing.assert_allclose(w.cost(phi), phi @ w.to_vector())
    extra = w["collision"] + 0.05 * w["dist_nominal_m"]
    assert w.cost(phi)[1] - w.cost(phi)[0] == pytest.approx(extra)


def test_weights_mapping_vector_roundtrip():
    w = CostWeights()
    assert w["collision"] == DEFAULT_WEIGHTS["collision"] and w["const"] == DEFAULT_WEIGHTS["const"]
    assert CostWeights.from_vector(w.to_vector()) == w
    assert CostWeights.from_mapping(w.as_dict()) == w
    w2 = w.replace(dist_nominal_m=3.0)
    assert w2["dist_nominal_m"] == 3.0 and w2["collision"] == w["collision"]
    only = CostWeights.only(dist_nominal_m=1.0)
    assert only.to_vector().sum() == 1.0
    with pytest.raises(RoughdogError, match="25 values"):
        CostWeights.from_vector(np.ones(3))
    with pytest.raises(RoughdogError, match="unknown feature"):
        w.replace(bogus=1.0)


def test_weights_json_roundtrip(tmp_path):
    w = CostWeights().replace(std_21_m=1.5)
    save_weights(w, tmp_path / "w.json")
    assert load_weights(tmp_path / "w.json") == w


@pytest.mark.parametrize(
    "text, match",
    [
        ("{not json", "not valid JSON"),
        ("[1, 2]", "'weights' object"),
        ('{"w": {}}', "'weights' object"),
        ('{"weights": {"const": 1.0}}', "missing feature"),
        ('{"weights": {"bogus": 1.0}}', "unknown feature.*bogus"),
        ('{"weights": {"const": "a"}}', "const must be a finite number"),
        ('{"weights": {"const": NaN}}', "const must be a finite number"),
        ('{"weights": {"const": true}}', "const must be a finite number"),
    ],
)
def test_load_weights_refuses_malformed(tmp_path, text, match):
    path = tmp_path / "bad.json"
    if "missing" not in match and "const" in text:  # all other names present
        full = CostWeights().as_dict()
        full.pop("const")
        body = json.dumps(full)[1:-1]
        text = text.replace('{"weights": {', '{"weights": {' + body + ", ")
    path.write_text(text)
    with pytest.raises(RoughdogError, match=match):
        load_weights(path)


def test_load_weights_missing_file(tmp_path):
    with pytest.raises(RoughdogError, match="cannot read"):
        load_weights(tmp_path / "nope.json")
