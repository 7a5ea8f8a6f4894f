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


def convex_polygon(points_xy: np.ndarray) -> np.ndarray:
    """The convex hull of a few points (k, 2), counter-clockwise."""
    pts = np.asarray(points_xy, dtype=float)
    if len(pts) <= 2:
        return pts
    if len(pts) == 3:  # a support triangle: only its orientation to settle
        turn = _cross(pts[0], pts[1], pts[2])
        if turn != 0:
            return pts if turn > 0 else pts[::-1]
    c = pts.mean(axis=0)
    order = np.argsort(np.arctan2(pts[:, 1] - c[1], pts[:, 0] - c[0]))
    hull: list[np.ndarray] = []
    for p in pts[order]:  # a few points: drop any reflex vertex
        while len(hull) >= 2 and _cross(hull[-2], hull[-1], p) <= 0:
            hull.pop()
        hull.append(p)
    while len(hull) >= 3 and _cross(hull[-2], hull[-1], hull[0]) <= 0:
        hull.pop()
    return np.array(hull)


def _cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))


def _edges(poly: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inward unit normals (k, 2) and offsets (k,) with n . p >= c inside."""
    e = np.concatenate((poly[1:], poly[:1])) - poly
    n = np.empty_like(e)
    n[:, 0], n[:, 1] = -e[:, 1], e[:, 0]
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-12
    return n, np.einsum("ij,ij->i", n, poly)


def polygon_margin_m(p_xy: np.ndarray, points_xy: np.ndarray) -> float:
    """Signed distance (m) from a point to the edges of the support polygon: > 0 inside."""
    poly = convex_polygon(points_xy)
    if len(poly) < 3:
        return -float("inf")
    n, c = _edges(poly)
    return float(np.min(n @ np.asarray(p_xy) - c))


def project_into_polygon(
    p_xy: np.ndarray, points_xy: np.ndarray, *, inset_m: float = 0.0
) -> np.ndarray:
    """The nearest point to p inside the support polygon shrunk by `inset_m`."""
    p = np.asarray(p_xy, dtype=float)
    poly = convex_polygon(points_xy)
    if len(poly) < 3:
        return poly.mean(axis=0) if len(poly) else p
    n, c = _edges(poly)
    c = c + inset_m
    if np.all(n @ p - c >= -1e-12):
        return p
    # Vertices of the inset polygon: intersections of consecutive shifted edges.
    k = len(poly)
    verts = []
    for i in range(k):
        j = (i + 1) % k
        A = np.vstack([n[i], n[j]])
        if abs(np.linalg.det(A)) < 1e-12:
            continue
        verts.append(np.linalg.solve(A, np.array([c[i], c[j]])))
    verts = [v for v in verts if np.all(n @ v - c >= -1e-9)]
    if len(verts) == 0:  # the polygon is thinner than twice the inset
        return poly.mean(axis=0)
    best, best_d = verts[0], np.inf
    cands = list(verts)
    for i in range(k):  # projections onto each shifted edge line
        q = p - (n[i] @ p - c[i]) * n[i]
        cands.append(q)
    for q in cands:
        if np.all(n @ q - c >= -1e-9):
            d = float(np.linalg.norm(q - p))
            if d < best_d:
                best, best_d = q, d
    return np.asarray(best)
