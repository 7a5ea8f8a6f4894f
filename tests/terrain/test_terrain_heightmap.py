"""HeightMap: bilinear surface, gradients and normals, validation, goal line, variants."""

import dataclasses

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.terrain import HeightMap

RES = 0.01


def plane_map(a=0.3, b=-0.2, c=0.05, nx=30, ny=20, origin=(0.1, -0.1)):
    x = origin[0] + RES * np.arange(nx)
    y = origin[1] + RES * np.arange(ny)
    heights = a * x[None, :] + b * y[:, None] + c
    start, goal = np.array([0.12, 0.0, 0.0]), np.array([0.35, 0.0])
    return HeightMap(heights, RES, np.array(origin), start, goal)


def random_map(seed=0, nx=25, ny=18):
    rng = np.random.default_rng(seed)
    heights = rng.uniform(-0.05, 0.1, (ny, nx))
    return HeightMap(heights, RES, np.zeros(2), np.array([0.02, 0.05, 0.0]), np.array([0.2, 0.1]))


def test_height_equals_grid_at_cell_centres():
    hm = random_map()
    X, Y = np.meshgrid(hm.x_m, hm.y_m)
    np.testing.assert_allclose(hm.height(X, Y), hm.heights, atol=1e-12)


def test_height_is_exact_for_a_plane_and_clamped_outside():
    hm = plane_map()
    rng = np.random.default_rng(1)
    x_min, x_max, y_min, y_max = hm.extent_m
    x, y = rng.uniform(x_min, x_max, 500), rng.uniform(y_min, y_max, 500)
    np.testing.assert_allclose(hm.height(x, y), 0.3 * x - 0.2 * y + 0.05, atol=1e-12)
    assert hm.height(x_min - 1.0, y_min) == pytest.approx(hm.heights[0, 0])
    assert hm.height(x_max + 1.0, y_max + 1.0) == pytest.approx(hm.heights[-1, -1])


def test_gradient_matches_finite_differences_of_the_interpolant():
    hm = random_map(2)
    rng = np.random.default_rng(3)
    x_min, x_max, y_min, y_max = hm.extent_m
    x, y = (
        rng.uniform(x_min + 0.01, x_max - 0.01, 200),
        rng.uniform(y_min + 0.01, y_max - 0.01, 200),
    )
    eps = 1e-7
    fd = np.stack(
        [
            (hm.height(x + eps, y) - hm.height(x - eps, y)) / (2 * eps),
            (hm.height(x, y + eps) - hm.height(x, y - eps)) / (2 * eps),
        ],
        axis=-1,
    )
    np.testing.assert_allclose(hm.gradient(x, y), fd, atol=1e-5)
    assert hm.gradient(x.reshape(20, 10), y.reshape(20, 10)).shape == (20, 10, 2)


def test_normals_are_unit_and_match_the_plane_normal():
    hm = plane_map(a=0.3, b=-0.2)
    x = np.linspace(0.11, 0.35, 7)
    n = hm.normal(x, np.full_like(x, 0.0))
    expected = np.array([-0.3, 0.2, 1.0]) / np.linalg.norm([-0.3, 0.2, 1.0])
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0)
    np.testing.assert_allclose(n, np.broadcast_to(expected, n.shape), atol=1e-12)
    np.testing.assert_allclose(hm.gradient(10.0, 0.0), [0.0, -0.2], atol=1e-12)  # clamped in x


def test_geometry_and_contains():
    hm = plane_map(nx=30, ny=20, origin=(0.1, -0.1))
    assert (hm.nx, hm.ny) == (30, 20)
    assert hm.extent_m == pytest.approx((0.1, 0.39, -0.1, 0.09))
    inside = hm.contains([0.1, 0.39, 0.0999, 0.2], [0.0, 0.09, 0.0, 0.1])
    np.testing.assert_array_equal(inside, [True, True, False, False])


def test_arrays_are_read_only_copies():
    heights = np.zeros((4, 5))
    hm = HeightMap(heights, RES, np.zeros(2), np.array([0.0, 0.0, 0.0]), np.array([0.03, 0.0]))
    heights[0, 0] = 1.0
    assert hm.heights[0, 0] == 0.0
    for arr in (hm.heights, hm.origin, hm.start, hm.goal):
        with pytest.raises(ValueError):
            arr[0] = 5.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        hm.resolution = 1.0


def test_max_height_is_relative_to_the_start():
    heights = np.full((4, 10), 0.02)
    heights[2, 7] = 0.1
    hm = HeightMap(heights, RES, np.zeros(2), np.array([0.01, 0.01, 0.0]), np.array([0.08, 0.01]))
    assert hm.max_height_m == pytest.approx(0.08)


def test_goal_crossing_and_direction():
    hm = HeightMap(
        np.zeros((50, 50)), RES, np.zeros(2), np.array([0.1, 0.1, 0.0]), np.array([0.3, 0.3])
    )
    np.testing.assert_allclose(hm.direction, [np.sqrt(0.5), np.sqrt(0.5)])
    assert not hm.crossed_goal(np.array([0.29, 0.29]))
    assert hm.crossed_goal(np.array([0.3, 0.3]))
    assert hm.crossed_goal(np.array([0.4, 0.2]))  # on the perpendicular line, off-axis
    assert not hm.crossed_goal(np.array([0.35, 0.2]))
    np.testing.assert_array_equal(
        hm.crossed_goal(np.array([[0.0, 0.0], [0.5, 0.5]])), [False, True]
    )


def test_with_heights_and_downsampled_keep_the_course():
    hm = random_map(4, nx=24, ny=16)
    flat = hm.with_heights(np.zeros_like(hm.heights))
    assert flat.heights.max() == 0.0 and np.array_equal(flat.start, hm.start)
    coarse = hm.downsampled(4)
    assert (coarse.nx, coarse.ny) == (6, 4) and coarse.resolution == pytest.approx(4 * RES)
    edges = lambda m: (
        m.extent_m[0] - m.resolution / 2,
        m.extent_m[1] + m.resolution / 2,
        m.extent_m[2] - m.resolution / 2,
        m.extent_m[3] + m.resolution / 2,
    )
    assert edges(coarse) == pytest.approx(edges(hm))
    assert coarse.heights[1, 2] == pytest.approx(hm.heights[4:8, 8:12].mean())
    with pytest.raises(RoughdogError, match="factor"):
        hm.downsampled(0)


def _fields():
    return dict(
        heights=np.zeros((10, 20)),
        resolution=0.01,
        origin=np.zeros(2),
        start=np.array([0.02, 0.05, 0.0]),
        goal=np.array([0.15, 0.05]),
    )


@pytest.mark.parametrize(
    "key, value, problem",
    [
        ("heights", np.zeros(10), "shape"),
        ("heights", np.zeros((1, 20)), "shape"),
        ("heights", np.full((10, 20), np.nan), "NaN"),
        ("heights", np.array([["a", "b"], ["c", "d"]]), "numeric"),
        ("resolution", 0.0, "outside"),
        ("resolution", 5.0, "outside"),
        ("resolution", np.nan, "outside"),
        ("resolution", np.array([0.01, 0.01]), "scalar"),
        ("origin", np.zeros(3), "shape"),
        ("origin", np.array([np.inf, 0.0]), "NaN"),
        ("start", np.zeros(2), "shape"),
        ("start", np.array([5.0, 0.05, 0.0]), "off the map"),
        ("start", np.array([0.02, 0.05, np.nan]), "NaN"),
        ("goal", np.array([0.15, -1.0]), "off the map"),
        ("goal", np.array([0.02, 0.05]), "coincides"),
        ("terrain_id", 3, "string"),
    ],
)
def test_malformed_fields_are_refused_naming_the_key(key, value, problem):
    fields = _fields() | {key: value}
    with pytest.raises(RoughdogError, match=key) as info:
        HeightMap(**fields)
    assert problem in str(info.value) and "\n" not in str(info.value)
