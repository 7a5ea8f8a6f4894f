"""The gait selector's model of the ground (paper sec. 3.2's preliminary result, a selector
learned from outcomes): from the height map under the next strides alone, the chance that the
trot fails there.

The ground under a stance is read as the trot's cadence reads it: 4 cm squares round the
present footholds and the home spots of the next two strides (`ground_squares`). Four numbers
describe it (`FEATURES`): the largest departure of a square from its own plane (`roughness_m`),
the slope of one plane over all the squares, the legs' height differential (peak to peak of
the footholds' heights), and the 90th percentile of the local slope over the squares (edges
and risers). A logistic model of those, fitted to trot
runs on development boards (`experiments.gait_data`, `learning.gait_fit`), gives P(the trot
fails within the next strides); the selector trots where that is at most its
`max_trot_risk`. The shipped
model (`SHIPPED`) is remade by `roughdog learn-gait`.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np

from roughdog import RoughdogError
from roughdog.files import write_text_atomic
from roughdog.planning.route import Route
from roughdog.terrain import HeightMap

FEATURES = ("roughness_cm", "plane_slope_deg", "leg_height_diff_cm", "edge_slope_deg")
_SQUARE = np.stack(np.meshgrid(np.linspace(-0.02, 0.02, 5), np.linspace(-0.02, 0.02, 5)), -1)
_SQUARE = _SQUARE.reshape(-1, 2)  # offsets (25, 2) of a 4 cm square's samples
SHIPPED = Path(__file__).with_name("gait_model.json")


def ground_squares(
    course: HeightMap,
    route: Route,
    stance_W: np.ndarray,
    home_B_xy: np.ndarray,
    ahead_m: float,
) -> tuple[np.ndarray, np.ndarray, float]:
    """(xy (12, 25, 2), z (12, 25), the route's heading at the feet): the terrain sampled over
    4 cm squares round the footholds (4, 3), then round the home spots (offsets `home_B_xy`
    (4, 2)) about the route's points `ahead_m` and twice that ahead of the feet's centre."""
    s0, _ = route.nearest(stance_W[:, :2].mean(axis=0))
    spots = [stance_W[:, :2]]
    for k in (1, 2):
        c, s = route.point_at(s0 + k * ahead_m), s0 + k * ahead_m
        yaw = route.heading_at(s)
        R2 = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
        spots.append(c + home_B_xy @ R2.T)
    xy = np.vstack(spots)[:, None, :] + _SQUARE[None]
    z = course.height(xy[..., 0].ravel(), xy[..., 1].ravel()).reshape(xy.shape[:2])
    return xy, z, route.heading_at(s0)


def square_planes(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each square's own least-squares plane: (coefficients (3, 12): z at the square's centre,
    dz/dx, dz/dy; departures (12, 25) of the samples from it)."""
    A = np.column_stack([np.ones(len(_SQUARE)), _SQUARE])  # (25, 3), the same for each square
    coef, *_ = np.linalg.lstsq(A, z.T, rcond=None)
    return coef, (z.T - A @ coef).T


def roughness_m(z: np.ndarray) -> float:
    """The largest peak-to-peak departure (m) of a square's terrain from that square's own
    plane: a uniform or twisted slope, or a V-ditch's crease between the feet, is smooth; a
    rock edge or a riser under a foot is rough."""
    return float(np.ptp(square_planes(z)[1], axis=1).max())


def ground_features(
    course: HeightMap,
    route: Route,
    stance_W: np.ndarray,
    home_B_xy: np.ndarray,
    ahead_m: float,
) -> np.ndarray:
    """The `FEATURES` (4,) of the ground under a stance and its next two strides."""
    xy, z, _ = ground_squares(course, route, stance_W, home_B_xy, ahead_m)
    flat_xy, flat_z = xy.reshape(-1, 2), z.ravel()
    A = np.column_stack([np.ones(len(flat_xy)), flat_xy - flat_xy.mean(axis=0)])
    coef, *_ = np.linalg.lstsq(A, flat_z, rcond=None)  # one plane over every square
    local = np.linalg.norm(course.gradient(flat_xy[:, 0], flat_xy[:, 1]), axis=-1)
    return np.array(
        [
            100.0 * roughness_m(z),
            math.degrees(math.atan(float(np.linalg.norm(coef[1:])))),
            100.0 * float(np.ptp(stance_W[:, 2])),
            math.degrees(math.atan(float(np.percentile(local, 90)))),
        ]
    )


@dataclasses.dataclass(frozen=True)
class GaitModel:
    """P(trot fails) = sigmoid(w . (x - mean) / scale + b)."""

    weights: tuple[float, ...]
    bias: float
    mean: tuple[float, ...]
    scale: tuple[float, ...]
    trained_on: str = ""  # what the model was fitted to, in words

    def p_fail(self, x: np.ndarray) -> float:
        u = (np.asarray(x, dtype=float) - self.mean) / self.scale
        return float(1.0 / (1.0 + math.exp(-float(np.dot(self.weights, u) + self.bias))))

    def save(self, path: str | Path) -> None:
        doc = {"features": list(FEATURES), **dataclasses.asdict(self)}
        write_text_atomic(Path(path), json.dumps(doc, indent=2) + "\n")

    @classmethod
    def load(cls, path: str | Path = SHIPPED) -> GaitModel:
        """A saved model; one that is not one (or names other features) is refused."""
        try:
            doc = json.loads(Path(path).read_text())
            if tuple(doc.pop("features")) != FEATURES:
                raise RoughdogError(f"{path}: a gait model of other features than {FEATURES}")
            model = cls(
                tuple(map(float, doc["weights"])),
                float(doc["bias"]),
                tuple(map(float, doc["mean"])),
                tuple(map(float, doc["scale"])),
                str(doc.get("trained_on", "")),
            )
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise RoughdogError(f"{path}: not a gait model ({exc})") from None
        n = len(FEATURES)
        if not (len(model.weights) == len(model.mean) == len(model.scale) == n):
            raise RoughdogError(f"{path}: a gait model needs {n} weights, means and scales")
        if not all(map(math.isfinite, (*model.weights, model.bias, *model.mean, *model.scale))):
            raise RoughdogError(f"{path}: a gait model's numbers must be finite")
        if min(model.scale) <= 0:
            raise RoughdogError(f"{path}: a gait model's scales must be positive")
        return model


__all__ = [
    "FEATURES",
    "SHIPPED",
    "GaitModel",
    "ground_features",
    "ground_squares",
    "roughness_m",
    "square_planes",
]
