"""Convex polygons in the horizontal plane as halfplanes n . p >= beta (n unit, inward):
support triangles, their insets and intersections (the double support triangle)."""

from __future__ import annotations

import numpy as np


def triangle_halfplanes(tri_xy: np.ndarray, inset_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(normals (3, 2), beta (3,)) of a triangle (3, 2) inset by `inset_m`: inside n.p >= beta."""
    tri = np.asarray(tri_xy, dtype=float)
    e = tri[[1, 2, 0]] - tri  # edge i: vertex i -> i+1
    area2 = e[0, 0] * e[1, 1] - e[0, 1] * e[1, 0]
    n = np.column_stack([-e[:, 1], e[:, 0]]) * (1.0 if area2 >= 0 else -1.0)
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-15
    return n, np.einsum("ij,ij->i", n, tri) + inset_m


def clip_polygon(normals: np.ndarray, beta: np.ndarray, *, box_m: float = 100.0) -> np.ndarray:
    """Vertices (k, 2), counter-clockwise, of {p : normals p >= beta} (k = 0 when empty).
    Sutherland-Hodgman on plain floats: the polygons here have a handful of vertices."""
    poly = [(-box_m, -box_m), (box_m, -box_m), (box_m, box_m), (-box_m, box_m)]
    for (nx, ny), b in zip(
        np.asarray(normals, dtype=float).tolist(), np.asarray(beta, dtype=float).tolist()
    ):
        if not poly:
            break
        s = [nx * x + ny * y - b for x, y in poly]  # >= 0 inside
        out = []
        for k, (p, sp) in enumerate(zip(poly, s)):
            q, sq = poly[k - len(poly) + 1], s[k - len(poly) + 1]
            if sp >= 0:
                out.append(p)
            if (sp >= 0) != (sq >= 0):
                a = sp / (sp - sq)
                out.append((p[0] + a * (q[0] - p[0]), p[1] + a * (q[1] - p[1])))
        poly = out
    return np.array(poly, dtype=float).reshape(-1, 2)


def polygon_area(verts: np.ndarray) -> float:
    """Area of a polygon (k, 2) (0 for fewer than 3 vertices)."""
    if len(verts) < 3:
        return 0.0
    w = np.concatenate([verts[1:], verts[:1]])
    return 0.5 * abs(float((verts[:, 0] * w[:, 1] - w[:, 0] * verts[:, 1]).sum()))


def polygon_centroid(verts: np.ndarray) -> np.ndarray:
    """Area centroid of a convex polygon (k, 2); the vertex mean when degenerate."""
    v, w = verts, np.concatenate([verts[1:], verts[:1]])
    cross = v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]
    area = cross.sum() / 2.0
    if abs(area) < 1e-12:
        return verts.mean(axis=0)
    return ((v + w) * cross[:, None]).sum(axis=0) / (6.0 * area)


def nearest_in_polygon(p_xy: np.ndarray, verts: np.ndarray) -> np.ndarray:
    """The point of a convex polygon (k, 2), counter-clockwise, nearest to p_xy (2,)."""
    px, py = float(p_xy[0]), float(p_xy[1])
    pts = verts.tolist()
    best, best_d2, inside = None, np.inf, True
    for (ax, ay), (bx, by) in zip(pts, pts[1:] + pts[:1]):
        ex, ey = bx - ax, by - ay
        if ex * (py - ay) - ey * (px - ax) < 0:
            inside = False
        t = min(max(((px - ax) * ex + (py - ay) * ey) / max(ex * ex + ey * ey, 1e-18), 0.0), 1.0)
        cx, cy = ax + t * ex, ay + t * ey
        d2 = (cx - px) ** 2 + (cy - py) ** 2
        if d2 < best_d2:
            best, best_d2 = (cx, cy), d2
    return np.array([px, py] if inside else best)


__all__ = [
    "clip_polygon",
    "nearest_in_polygon",
    "polygon_area",
    "polygon_centroid",
    "triangle_halfplanes",
]
