"""Support-polygon geometry against brute force."""

import numpy as np
import pytest

from roughdog.control.support import (
    convex_polygon,
    incenter,
    min_jerk,
    polygon_margin_m,
    project_into_polygon,
    triangle_margin_m,
)


def _inside(p, poly):
    from matplotlib.path import Path

    return Path(poly).contains_point(p)


def test_margin_sign_matches_containment_for_triangles_and_quads():
    rng = np.random.default_rng(0)
    for _ in range(200):
        pts = rng.uniform(-0.1, 0.1, (rng.integers(3, 5), 2))
        poly = convex_polygon(pts)
        p = rng.uniform(-0.12, 0.12, 2)
        m = polygon_margin_m(p, pts)
        if abs(m) > 1e-9:
            assert (m > 0) == _inside(p, poly)
        if len(pts) == 3:
            assert m == pytest.approx(triangle_margin_m(p, pts), abs=1e-12)


def test_projection_lands_inside_the_inset_polygon_and_is_nearest():
    rng = np.random.default_rng(1)
    tri = np.array([[0.0, 0.0], [0.12, 0.0], [0.0, 0.14]])
    for _ in range(200):
        p = rng.uniform(-0.1, 0.2, 2)
        q = project_into_polygon(p, tri, inset_m=0.01)
        assert polygon_margin_m(q, tri) >= 0.01 - 1e-9
        # Brute force: no sampled point of the inset region is nearer.
        samples = rng.uniform(-0.01, 0.15, (4000, 2))
        ok = np.array([polygon_margin_m(s, tri) >= 0.01 for s in samples])
        d = np.linalg.norm(samples[ok] - p, axis=1)
        assert np.linalg.norm(q - p) <= d.min() + 1e-9
    inside = np.array([0.03, 0.03])
    np.testing.assert_array_equal(project_into_polygon(inside, tri, inset_m=0.01), inside)


def test_incenter_is_equidistant_from_the_edges_and_min_jerk_is_smooth():
    tri = np.array([[0.0, 0.0], [0.12, 0.0], [0.0, 0.14]])
    c = incenter(tri)
    poly = convex_polygon(tri)
    e = np.roll(poly, -1, axis=0) - poly
    n = np.column_stack([-e[:, 1], e[:, 0]]) / np.linalg.norm(e, axis=1, keepdims=True)
    d = np.einsum("ij,ij->i", n, c - poly)
    assert np.allclose(d, d[0]) and d[0] > 0
    assert min_jerk(0.0) == 0.0 and min_jerk(1.0) == 1.0 and min_jerk(0.5) == pytest.approx(0.5)
