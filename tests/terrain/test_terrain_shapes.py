"""The other generators of ground shape: each keeps the board contract, and each makes the
shape its docstring says (boulders with floor between, stones over a sunken floor, ...)."""

import numpy as np
import pytest
from scipy import ndimage

from roughdog import RoughdogError
from roughdog.terrain import make_course
from roughdog.terrain.generators import SHAPES, describe_shapes
from roughdog.terrain.layout import BOARD_LEN_M, START_PLATFORM_LEN_M

OTHER_SHAPES = [(c, s) for c, makers in SHAPES.items() for s in list(makers)[1:]]
BOARD_X0, BOARD_X1 = START_PLATFORM_LEN_M, START_PLATFORM_LEN_M + BOARD_LEN_M


def _board(hm):
    return hm.heights[:, (hm.x_m >= BOARD_X0) & (hm.x_m < BOARD_X1)]


def test_the_phase_two_classes_each_have_more_than_one_shape():
    for terrain_class in ("rocks", "slope", "steps", "modular_rocks", "barrier"):
        assert len(SHAPES[terrain_class]) > 1
    for terrain_class in ("modular_logs", "gap"):
        assert len(SHAPES[terrain_class]) > 1
    assert {"mosaic", "boulders", "blocks", "stones"} <= set(SHAPES["rocks"])
    assert {"mosaic", "boulders", "blocks"} <= set(SHAPES["modular_rocks"])


@pytest.mark.parametrize(("terrain_class", "shape"), OTHER_SHAPES)
@pytest.mark.parametrize("height_m", [0.078, 0.108])
def test_each_shape_keeps_the_board_contract(terrain_class, shape, height_m):
    hm = make_course(terrain_class, height_m=height_m, seed=3, family="B", shape=shape)
    assert hm.terrain_id == terrain_class
    assert hm.name == f"{terrain_class}-{shape}-B3-{100 * height_m:.1f}cm"
    assert hm.max_height_m == pytest.approx(height_m, abs=1e-3)
    assert np.all(hm.heights[:, hm.x_m < BOARD_X0] == 0.0)
    assert np.ptp(hm.heights[:, hm.x_m >= BOARD_X1]) == 0.0
    again = make_course(terrain_class, height_m=height_m, seed=3, family="B", shape=shape)
    np.testing.assert_array_equal(again.heights, hm.heights)
    other = make_course(terrain_class, height_m=height_m, seed=3, family="A", shape=shape)
    assert not np.array_equal(other.heights, hm.heights)


def test_the_first_shape_is_the_class_as_it_was():
    for terrain_class, makers in SHAPES.items():
        first = next(iter(makers))
        a = make_course(terrain_class, height_m=0.08, seed=1, shape=first)
        b = make_course(terrain_class, height_m=0.08, seed=1)
        np.testing.assert_array_equal(a.heights, b.heights)
        assert a.name == b.name


def test_boulders_rise_from_the_floor_with_floor_between_them():
    hm = make_course("rocks", height_m=0.078, seed=0, shape="boulders")
    z = _board(hm)
    floor = z == 0.0
    assert 0.3 < floor.mean() < 0.9  # floor shows
    labels, n = ndimage.label(~floor)
    assert n >= 20  # isolated boulders, not one mosaic
    radii = [np.sqrt((labels == k).sum() / np.pi) * hm.resolution for k in range(1, n + 1)]
    assert max(radii) <= 0.08 + hm.resolution
    peaks = ndimage.maximum(z, labels, range(1, n + 1))
    assert peaks.max() == pytest.approx(0.078) and np.quantile(peaks, 0.1) >= 0.3 * 0.078 * 0.9


def test_blocks_are_flat_topped():
    hm = make_course("rocks", height_m=0.078, seed=0, shape="blocks")
    z = _board(hm)
    labels, n = ndimage.label(z > 0.0)
    assert n >= 10
    # Most blocks are one flat top (touching blocks can make one region of two tops).
    flat = [np.ptp(z[labels == k]) == 0.0 for k in range(1, n + 1)]
    assert np.mean(flat) > 0.6


def test_stepping_stones_are_6_cm_squares_over_a_floor_5_cm_below():
    hm = make_course("rocks", height_m=0.078, seed=0, shape="stones")
    z = _board(hm)
    floor = z.min()
    assert floor == pytest.approx(0.078 - 0.05)
    labels, n = ndimage.label(z > floor + 1e-9)
    assert n >= 50
    sizes = np.array([(labels == k).sum() for k in range(1, n + 1)]) * hm.resolution**2
    assert np.median(sizes) == pytest.approx(0.06**2, rel=0.25)
    tops = ndimage.minimum(z, labels, range(1, n + 1))
    assert tops.min() >= 0.078 - 0.015 - 1e-9


def test_the_slanted_gap_is_10_to_14_5_cm_wide_with_nothing_to_stand_on():
    for seed in range(4):
        hm = make_course("gap", height_m=0.078, seed=seed, shape="slanted")
        z = _board(hm)
        width = (z < -0.1).sum(axis=1) * hm.resolution  # per row, along the path
        assert np.all(width >= 0.10 - 2 * hm.resolution)
        assert np.all(width <= 0.145 / np.cos(0.25) + 2 * hm.resolution)


def test_an_unknown_shape_is_refused_naming_the_known():
    with pytest.raises(RoughdogError, match="shape: rocks has no shape 'pebbles'; known: mosaic"):
        make_course("rocks", height_m=0.08, seed=0, shape="pebbles")


def test_every_shape_is_described():
    described = describe_shapes()
    assert list(described) == list(SHAPES)
    for terrain_class, makers in SHAPES.items():
        assert list(described[terrain_class]) == list(makers)
        assert all(len(text) > 20 for text in described[terrain_class].values())
