"""Support-polygon geometry in the horizontal plane: triangles, insets, containment."""

from __future__ import annotations

import numpy as np


def min_jerk(s: float) -> float:
    """Smooth 0 -> 1 blend with zero velocity and acceleration at both ends."""
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


def triangle_margin_m(p_xy: np.ndarray, tri_xy: np.ndarray) -> float:
    """Signed distance (m) from a point to the edges of a triangle (3, 2): > 0 inside."""
    a, b, c = tri_xy
    area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    orient = 1.0 if area2 >= 0 else -1.0
    margins = []
    for p0, p1 in ((a, b), (b, c), (c, a)):
        e = p1 - p0
        n = orient * np.array([-e[1], e[0]]) / (np.linalg.norm(e) + 1e-12)  # inward normal
        margins.append(float(n @ (p_xy - p0)))
    return min(margins)


def incenter(tri_xy: np.ndarray) -> np.ndarray:
    """The point of a triangle (3, 2) farthest from its edges."""
    a, b, c = tri_xy
    la, lb, lc = np.linalg.norm(b - c), np.linalg.norm(c - a), np.linalg.norm(a - b)
    return (la * a + lb * b + lc * c) / (la + lb + lc)
