"""Footstep cost C(s) = w . phi(s) over 25 named features (paper sec. 6).

phi for a candidate foothold of a moving leg:
  * the 20 local terrain features at the foothold (`terrain.features`), with the slopes turned
    into the route frame and mirrored per foot: `slope_out_x_w` = fore_sign * (forward slope),
    `slope_out_y_w` = side_sign * (leftward slope), i.e. how fast the ground rises *away from the
    body centre*, for every foot alike. The robot is left/right symmetric, so one weight must
    treat a left foot on ground rising to the left like a right foot on ground rising to the
    right; fore/aft the same reading keeps "rising outward" (the ground normal tips inward:
    feet pinch, a stable stance) apart from "rising inward" (feet splay, as on a rock top).
    Heights, stds and max/min are direction-free and are not mirrored.
  * `collision`: 1 where the nominal body pose over the new stance collides (`feasibility`);
  * `dist_nominal_m`: xy distance from the nominal foot spot;
  * `support_area_m2`, `support_inradius_m`: the support triangle of the three feet that stay
    down during the *next* step (the new foothold and the two others that are not the next
    leg of the cycle) *(reading: the triangle of the current step's stationary feet does not
    depend on the candidate at all)*;
  * `const`: 1.
Features are SI (m, m^2, dimensionless slopes), so weights are "cost per unit".
"""

from __future__ import annotations

import dataclasses
import json
import math
import pathlib
from collections.abc import Mapping

import numpy as np

from roughdog import RoughdogError
from roughdog.conventions import Leg
from roughdog.files import read_json, write_text_atomic
from roughdog.terrain.features import FEATURE_NAMES as TERRAIN_NAMES
from roughdog.terrain.features import FeatureMaps

_MIRRORED = {n: n.replace("slope_", "slope_out_") for n in TERRAIN_NAMES if n.startswith("slope_")}
FOOTSTEP_FEATURES: tuple[str, ...] = tuple(_MIRRORED.get(n, n) for n in TERRAIN_NAMES) + (
    "collision",
    "dist_nominal_m",
    "support_area_m2",
    "support_inradius_m",
    "const",
)
N_FOOTSTEP_FEATURES = len(FOOTSTEP_FEATURES)
_SLOPE_X = np.array([n.startswith("slope_x") for n in TERRAIN_NAMES])
_SLOPE_Y = np.array([n.startswith("slope_y") for n in TERRAIN_NAMES])

DEFAULT_WEIGHTS: dict[str, float] = {
    # Rough spots: residual height std in the foot's neighbourhood (per m).
    "std_5_m": 100.0,
    "std_7_m": 60.0,
    "std_11_m": 20.0,
    # Walls or rocks rising next to the foot (toe/shin strikes), per m above the foot.
    "max_rel_5_m": 15.0,
    "max_rel_7_m": 8.0,
    # Edges and rock tops: ground dropping away near the foot (min_rel <= 0, so w < 0 costs).
    "min_rel_5_m": -40.0,
    "min_rel_7_m": -25.0,
    "min_rel_11_m": -10.0,
    # Mild preference for ground that rises outward over ground that rises inward.
    "slope_out_x_11": -0.2,
    "slope_out_y_11": -0.2,
    "collision": 5.0,
    "dist_nominal_m": 20.0,  # 4 cm off nominal costs 0.8
    "support_area_m2": -40.0,  # ~0.01 m^2 triangles: +-20 % is +-0.08
    "support_inradius_m": -10.0,  # ~4 cm in-radius
    # Shifts every footstep alike (no effect on the footstep search); in the route cost it is
    # the price of distance, per m of body travel.
    "const": 1.0,
}


@dataclasses.dataclass(frozen=True)
class CostWeights:
    """One weight per name of `FOOTSTEP_FEATURES` (a read-only mapping name -> weight)."""

    values: tuple[float, ...] = tuple(DEFAULT_WEIGHTS.get(n, 0.0) for n in FOOTSTEP_FEATURES)

    def __post_init__(self) -> None:
        vals = tuple(float(v) for v in self.values)
        if len(vals) != N_FOOTSTEP_FEATURES:
            raise RoughdogError(f"weights: expected {N_FOOTSTEP_FEATURES} values, got {len(vals)}")
        if not all(math.isfinite(v) for v in vals):
            raise RoughdogError("weights: contains NaN or infinite values")
        object.__setattr__(self, "values", vals)

    @classmethod
    def from_mapping(
        cls, weights: Mapping[str, float], *, default: float | None = None
    ) -> CostWeights:
        """From name -> weight; names missing take `default` (None: a missing name is an error)."""
        unknown = sorted(set(weights) - set(FOOTSTEP_FEATURES))
        if unknown:
            raise RoughdogError(
                f"weights: unknown feature(s) {', '.join(unknown)}; "
                f"known: {', '.join(FOOTSTEP_FEATURES)}"
            )
        missing = [n for n in FOOTSTEP_FEATURES if n not in weights]
        if missing and default is None:
            raise RoughdogError(f"weights: missing feature(s) {', '.join(missing)}")
        for n, v in weights.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise RoughdogError(f"weights: {n} must be a finite number, got {v!r}")
        return cls(tuple(float(weights.get(n, default)) for n in FOOTSTEP_FEATURES))

    @classmethod
    def only(cls, **weights: float) -> CostWeights:
        """These weights, every other one zero (e.g. `only(dist_nominal_m=1.0)`)."""
        return cls.from_mapping(weights, default=0.0)

    @classmethod
    def from_vector(cls, w: np.ndarray) -> CostWeights:
        return cls(tuple(np.asarray(w, dtype=float).ravel()))

    def to_vector(self) -> np.ndarray:
        return np.array(self.values)

    def as_dict(self) -> dict[str, float]:
        return dict(zip(FOOTSTEP_FEATURES, self.values))

    def __getitem__(self, name: str) -> float:
        return self.values[FOOTSTEP_FEATURES.index(name)]

    def replace(self, **weights: float) -> CostWeights:
        return CostWeights.from_mapping({**self.as_dict(), **weights})

    def cost(self, phi: np.ndarray) -> np.ndarray:
        """w . phi for features (..., 25)."""
        return np.asarray(phi) @ self.to_vector()


def save_weights(weights: CostWeights, path: str | pathlib.Path) -> None:
    """Write `{"weights": {name: value}}` as JSON, atomically."""
    write_text_atomic(path, json.dumps({"weights": weights.as_dict()}, indent=2) + "\n")


def load_weights(path: str | pathlib.Path) -> CostWeights:
    """Read weights written by `save_weights` (all 25 names); refuses anything malformed."""
    p = pathlib.Path(path)
    doc = read_json(p, max_bytes=1 << 20)  # a weights file is a few hundred bytes
    if not isinstance(doc, dict) or not isinstance(doc.get("weights"), dict):
        raise RoughdogError(f"{p}: expected an object with a 'weights' object of name: number")
    try:
        return CostWeights.from_mapping(doc["weights"])
    except RoughdogError as exc:
        raise RoughdogError(f"{p}: {exc}") from exc


def terrain_features(fm: FeatureMaps, leg: Leg, p_W_xy: np.ndarray, yaw_rad: float) -> np.ndarray:
    """The 20 terrain features (N, 20) at footholds (N, 2), slopes in the route frame, mirrored."""
    f = fm.at(p_W_xy[:, 0], p_W_xy[:, 1]).copy()
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    gx, gy = f[:, _SLOPE_X], f[:, _SLOPE_Y]
    f[:, _SLOPE_X] = leg.fore_sign * (c * gx + s * gy)
    f[:, _SLOPE_Y] = leg.side_sign * (-s * gx + c * gy)
    return f


def triangle_area_inradius(tri_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(area m^2, in-radius m) of triangles (N, 3, 2)."""
    a, b, c = tri_xy[:, 0], tri_xy[:, 1], tri_xy[:, 2]
    ab, ac = b - a, c - a
    area = 0.5 * np.abs(ab[:, 0] * ac[:, 1] - ab[:, 1] * ac[:, 0])
    perim = np.linalg.norm(ab, axis=1) + np.linalg.norm(ac, axis=1) + np.linalg.norm(c - b, axis=1)
    return area, 2.0 * area / np.maximum(perim, 1e-12)


def footstep_features(
    fm: FeatureMaps,
    leg: Leg,
    p_W_cand: np.ndarray,
    p_W_nominal: np.ndarray,
    yaw_rad: float,
    support_xy: np.ndarray,
    collides: np.ndarray,
) -> np.ndarray:
    """phi (N, 25) for candidates (N, 3) of `leg`; `support_xy` (N, 3, 2) is each candidate's
    next-step support triangle, `collides` (N,) its default-pose collision."""
    n = len(p_W_cand)
    phi = np.empty((n, N_FOOTSTEP_FEATURES))
    phi[:, :20] = terrain_features(fm, leg, p_W_cand[:, :2], yaw_rad)
    phi[:, 20] = collides
    phi[:, 21] = np.linalg.norm(p_W_cand[:, :2] - p_W_nominal[:2], axis=1)
    phi[:, 22], phi[:, 23] = triangle_area_inradius(support_xy)
    phi[:, 24] = 1.0
    return phi


__all__ = [
    "DEFAULT_WEIGHTS",
    "FOOTSTEP_FEATURES",
    "N_FOOTSTEP_FEATURES",
    "CostWeights",
    "footstep_features",
    "load_weights",
    "save_weights",
    "terrain_features",
    "triangle_area_inradius",
]
