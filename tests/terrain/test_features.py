"""Local height-map features: a per-cell brute force oracle, planes, caching, speed."""

import time

import numpy as np
import pytest

from roughdog.terrain import make_course
from roughdog.terrain.features import (
    FEATURE_NAMES,
    N_FEATURES,
    WINDOWS_CELLS,
    compute_feature_maps,
    compute_foothold_slope,
    feature_maps,
    foothold_slope,
    sphere_rest,
)
from roughdog.terrain.heightmap import HeightMap


def brute_force(h: np.ndarray, res: float) -> np.ndarray:
    """Per-cell loop: edge-replicated window, raw std, least-squares plane by lstsq."""
    out = np.empty((N_FEATURES, *h.shape))
    for k, w in enumerate(WINDOWS_CELLS):
        r = w // 2
        hp = np.pad(h, r, mode="edge")
        u = np.arange(-r, r + 1, dtype=float)
        U, V = np.meshgrid(u, u)  # U varies along x (columns), V along y (rows)
        A = np.column_stack([U.ravel(), V.ravel(), np.ones(w * w)])
        for j in range(h.shape[0]):
            for i in range(h.shape[1]):
                win = hp[j : j + w, i : i + w]
                coef, *_ = np.linalg.lstsq(A, win.ravel(), rcond=None)
                out[5 * k : 5 * k + 5, j, i] = (
                    np.std(win),
                    coef[0] / res,
                    coef[1] / res,
                    win.max() - h[j, i],
                    win.min() - h[j, i],
                )
    return out


@pytest.mark.parametrize("shape", [(9, 13), (24, 30)])
def test_matches_brute_force(shape):
    rng = np.random.default_rng(3)
    h = 0.05 * rng.random(shape) + 0.3
    fm = compute_feature_maps(h, 0.005)
    ref = brute_force(h, 0.005)
    for k, name in enumerate(FEATURE_NAMES):
        np.testing.assert_allclose(fm.data[k], ref[k], atol=1e-9, err_msg=name)


def test_plane_gives_constant_slopes_and_the_std_of_a_ramp():
    res = 0.005
    y, x = np.mgrid[0:40, 0:50] * res
    h = 0.2 * x - 0.1 * y + 0.03
    fm = compute_feature_maps(h, res)
    for w in WINDOWS_CELLS:
        r = w // 2
        inner = (slice(r, -r), slice(r, -r))  # away from the replicated edge
        # Heights a u + b v over a square of cells u, v in -r..r: std sqrt((a²+b²) r(r+1)/3).
        ramp_std = np.sqrt((0.2**2 + 0.1**2) * r * (r + 1) / 3.0) * res
        np.testing.assert_allclose(fm.channel(f"std_{w}_m")[inner], ramp_std, atol=1e-7)
        np.testing.assert_allclose(fm.channel(f"slope_x_{w}")[inner], 0.2, atol=1e-9)
        np.testing.assert_allclose(fm.channel(f"slope_y_{w}")[inner], -0.1, atol=1e-9)
        np.testing.assert_allclose(fm.channel(f"max_rel_{w}_m")[inner], 0.3 * r * res, atol=1e-9)
        np.testing.assert_allclose(fm.channel(f"min_rel_{w}_m")[inner], -0.3 * r * res, atol=1e-9)


def test_lookup_nearest_and_bilinear():
    course = make_course("rocks", height_m=0.08, seed=1)
    fm = feature_maps(course)
    j, i = 37, 211
    x, y = course.x_m[i], course.y_m[j]
    np.testing.assert_array_equal(fm.at(x + 0.001, y - 0.001), fm.data[:, j, i])
    np.testing.assert_allclose(fm.at(x, y, bilinear=True), fm.data[:, j, i], atol=1e-12)
    mid = fm.at(x + 0.5 * course.resolution, y, bilinear=True)
    np.testing.assert_allclose(mid, 0.5 * (fm.data[:, j, i] + fm.data[:, j, i + 1]), atol=1e-12)
    assert fm.at(np.zeros((3, 4)), np.zeros((3, 4))).shape == (3, 4, N_FEATURES)


def test_cached_per_map():
    course = make_course("steps", height_m=0.06, seed=2)
    assert feature_maps(course) is feature_maps(course)
    other = make_course("steps", height_m=0.06, seed=2)
    assert feature_maps(other) is not feature_maps(course)


def test_full_map_is_fast():
    course = make_course("rocks", height_m=0.108, seed=0)
    assert course.heights.shape == (160, 440)
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        compute_feature_maps(course.heights, course.resolution, course.origin)
        times.append(time.perf_counter() - t0)
    print(f"feature maps 440x160: median {1e3 * np.median(times):.1f} ms")
    assert np.median(times) < 0.5


def test_foothold_slope_is_the_steepest_grid_step_within_the_radius():
    rng = np.random.default_rng(3)
    h = rng.uniform(0.0, 0.02, (14, 17))
    res, radius = 0.005, 0.011
    got = compute_foothold_slope(h, res, radius)
    ny, nx = h.shape
    for j in range(ny):
        for i in range(nx):
            worst = 0.0
            for jj in range(ny):
                for ii in range(nx):
                    if ((jj - j) ** 2 + (ii - i) ** 2) * res * res > radius * radius + 1e-12:
                        continue
                    for dj, di in ((0, 1), (1, 0), (0, -1), (-1, 0)):
                        a, b = jj + dj, ii + di
                        if 0 <= a < ny and 0 <= b < nx:
                            worst = max(worst, abs(h[a, b] - h[jj, ii]) / res)
            assert got[j, i] == pytest.approx(worst, abs=1e-12)


def test_foothold_slope_of_a_plane_and_a_step():
    x = np.arange(30) * 0.005
    plane = np.tile(0.3 * x, (10, 1))  # a 0.3 slope everywhere
    np.testing.assert_allclose(compute_foothold_slope(plane, 0.005, 0.01), 0.3, atol=1e-12)
    step = np.where(x >= 0.075, 0.02, 0.0)[None].repeat(10, axis=0)
    s = compute_foothold_slope(step, 0.005, 0.01)
    cliff = 0.02 / 0.005
    assert (s[:, 13:17] == cliff).all()  # within 1 cm of the riser
    assert (s[:, :11] == 0.0).all() and (s[:, 19:] == 0.0).all()
    c = make_course("rocks", height_m=0.08, seed=0)
    assert foothold_slope(c, 0.005) is foothold_slope(c, 0.005)  # cached per map


def _grid(h: np.ndarray, res: float) -> HeightMap:
    ny, nx = h.shape
    return HeightMap(
        h,
        res,
        np.zeros(2),
        np.array([0.01, res * ny / 2, 0.0]),
        np.array([res * (nx - 1), res * ny / 2]),
    )


def test_a_resting_sphere_touches_the_grid_and_enters_it_nowhere():
    rng = np.random.default_rng(3)
    res, r = 0.005, 0.0103
    hm = _grid(rng.uniform(0.0, 0.03, (14, 16)), res)
    H = np.asarray(hm.heights)
    x, y = rng.uniform(0.02, 0.055, 200), rng.uniform(0.02, 0.045, 200)
    z = sphere_rest(hm, x, y, r).z
    j, i = np.mgrid[0 : H.shape[0], 0 : H.shape[1]]
    for xk, yk, zk in zip(x, y, z):
        d2 = (res * i - xk) ** 2 + (res * j - yk) ** 2
        near = d2 <= r * r
        gaps = zk - np.sqrt(r * r - d2[near]) - H[near]
        surface_gap = zk - r - float(hm.height(xk, yk))
        assert min(gaps.min(), surface_gap) == pytest.approx(0.0, abs=1e-12)  # touches
        assert gaps.min() >= -1e-12 and surface_gap >= -1e-12  # enters nowhere


def test_beside_a_step_the_foot_rests_on_its_edge():
    res, r = 0.005, 0.0103
    h = np.zeros((9, 12))
    h[:, 6:] = 0.02  # a 2 cm step from x = 3 cm on
    hm = _grid(h, res)
    x = np.array([0.005, 0.0175, 0.02, 0.025, 0.04])
    z = sphere_rest(hm, x, np.full(5, 0.02), r).z
    assert z[0] == pytest.approx(r)  # more than r from the edge: on the low ground
    assert z[1] == pytest.approx(r)  # the edge's node is 1.25 cm off, beyond the radius
    assert z[2] == pytest.approx(0.02 + np.sqrt(r * r - 0.01**2))  # 1 cm off: on the edge
    assert z[3] == pytest.approx(0.02 + np.sqrt(r * r - 0.005**2))
    assert z[4] == pytest.approx(0.02 + r)
