"""Leg forward/inverse kinematics and foot Jacobians in the body frame B (and W).

Chain per leg: p_B_foot = p_B_hip + Rx(q0) [o_ry + Ry(q1) (o_knee + Ry(q2) o_foot)], with the
offsets from `LittleDogParams`. In the sagittal (x-z) plane of the hip_ry frame a vector of
length l at "down angle" g is l (sin g, -cos g); Ry(theta) maps the down angle g to g - theta.
The upper leg is l1 at angle a1 - q1, the lower leg l2 at b - q1 - q2 (b: the lower leg's fixed
angle offset), so the knee bend relative to the upper leg is delta = b - a1 - q2. Front knees
bend with delta > 0, hind knees with delta < 0 (the branch of the home pose); the IK always
returns that branch, with the foot below the hip in the leg plane (wz < 0).

All functions are vectorised over the four legs (arrays (4, 3) in the order FL, FR, BL, BR);
the per-leg functions reuse the same code on one row.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog.conventions import JOINT_NAMES, LEGS, Leg
from roughdog.robot.params import LITTLEDOG, LittleDogParams

_TWO_PI = 2.0 * np.pi
_REACH_TOL = 1e-12  # relative slack on cos(knee) before "out of reach"
_LIMIT_TOL = 1e-9  # rad slack on joint limits


@dataclasses.dataclass(frozen=True, eq=False)
class LegConstants:
    """Per-leg constants derived once from params, each stacked over the 4 legs."""

    p_B_hip: np.ndarray  # (4, 3)
    dy: np.ndarray  # (4,) signed hip_rx -> hip_ry lateral offset
    l1: np.ndarray  # (4,) upper leg length
    a1: np.ndarray  # (4,) upper leg down angle at q1 = 0
    l2: np.ndarray  # (4,) effective lower leg length sqrt(fx^2 + fz^2)
    b: np.ndarray  # (4,) lower leg down angle at q2 = 0 (the fixed angle offset)
    branch: np.ndarray  # (4,) +1 front (delta > 0), -1 hind: sign of the home knee bend
    q_min: np.ndarray  # (4, 3)
    q_max: np.ndarray  # (4, 3)
    r_min: np.ndarray  # (4,) min |p_foot - p_hip| (knee at its limit)
    r_max: np.ndarray  # (4,) max |p_foot - p_hip| (knee straight)
    # Hot-path combinations, (4,) each.
    dy2: np.ndarray
    l_sq_sum: np.ndarray  # l1^2 + l2^2
    inv_2l1l2: np.ndarray
    b_minus_a1: np.ndarray
    l1_sin_a1: np.ndarray
    l1_cos_a1: np.ndarray
    l2_sin_a1: np.ndarray
    l2_cos_a1: np.ndarray


_CONSTS: dict[int, tuple[LittleDogParams, LegConstants]] = {}


def leg_constants(params: LittleDogParams = LITTLEDOG) -> LegConstants:
    """The cached `LegConstants` of `params` (identity-keyed, so a hot-path lookup is cheap)."""
    hit = _CONSTS.get(id(params))
    if hit is not None and hit[0] is params:
        return hit[1]
    rows = []
    for leg in LEGS:
        o_ry, o_knee, o_foot = (
            params.hip_ry_offset(leg),
            params.knee_offset(),
            params.foot_offset(leg),
        )
        if o_ry[0] != 0.0 or o_ry[2] != 0.0 or o_knee[1] != 0.0 or o_foot[1] != 0.0:
            raise ValueError("kinematics assumes a lateral hip_ry offset and sagittal leg links")
        l1, a1 = np.hypot(o_knee[0], o_knee[2]), np.arctan2(o_knee[0], -o_knee[2])
        l2, b = np.hypot(o_foot[0], o_foot[2]), np.arctan2(o_foot[0], -o_foot[2])
        q_min, q_max = params.q_limits(leg)
        branch = np.sign(b - params.q_home(leg)[2] - a1)
        # Knee limit nearest to straight-in-the-wrong-direction bounds the shortest leg.
        delta_lim = b - a1 - (q_min[2] if branch > 0 else q_max[2])
        delta_max = min(abs(delta_lim), np.pi)
        d_min = np.sqrt(l1**2 + l2**2 + 2 * l1 * l2 * np.cos(delta_max))
        rows.append(
            (
                params.p_B_hip(leg),
                o_ry[1],
                l1,
                a1,
                l2,
                b,
                branch,
                q_min,
                q_max,
                np.hypot(d_min, o_ry[1]),
                np.hypot(l1 + l2, o_ry[1]),
                o_ry[1] ** 2,
                l1**2 + l2**2,
                1.0 / (2 * l1 * l2),
                b - a1,
                l1 * np.sin(a1),
                l1 * np.cos(a1),
                l2 * np.sin(a1),
                l2 * np.cos(a1),
            )
        )
    cols = [np.array(c, dtype=float) for c in zip(*rows)]
    consts = LegConstants(*cols)
    for arr in cols:
        arr.setflags(write=False)
    if len(_CONSTS) >= 32:  # params variants come and go; keep the cache small
        _CONSTS.clear()
    _CONSTS[id(params)] = (params, consts)
    return consts


# ----------------------------------------------------------------------------- forward


def _fk_parts(q: np.ndarray, c: LegConstants, sl):
    """Sines/cosines and the sagittal upper/lower leg vectors for rows `sl` of q (n, 3)."""
    ang = np.empty_like(q)
    ang[:, 0] = q[:, 0]
    ang[:, 1] = c.a1[sl] - q[:, 1]  # upper leg down angle
    ang[:, 2] = c.b[sl] - q[:, 1] - q[:, 2]  # lower leg down angle
    s, co = np.sin(ang), np.cos(ang)
    ux, uz = c.l1[sl] * s[:, 1], -c.l1[sl] * co[:, 1]
    lx, lz = c.l2[sl] * s[:, 2], -c.l2[sl] * co[:, 2]
    return s[:, 0], co[:, 0], ux, uz, lx, lz


def _fk_rows(q: np.ndarray, c: LegConstants, sl) -> np.ndarray:
    s0, c0, ux, uz, lx, lz = _fk_parts(q, c, sl)
    wz, dy = uz + lz, c.dy[sl]
    p = np.empty_like(q)
    p[:, 0] = ux + lx
    p[:, 1] = c0 * dy - s0 * wz
    p[:, 2] = s0 * dy + c0 * wz
    p += c.p_B_hip[sl]
    return p


def foot_position_B(q_leg: np.ndarray, leg: Leg, params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """Foot centre of one leg in B (m), shape (3,)."""
    i = int(leg)
    q = np.asarray(q_leg, dtype=float).reshape(1, 3)
    return _fk_rows(q, leg_constants(params), slice(i, i + 1))[0]


def feet_positions_B(q: np.ndarray, params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """Foot centres of all legs in B (m), shape (4, 3), from joint angles q (4, 3)."""
    return _fk_rows(np.asarray(q, dtype=float), leg_constants(params), slice(None))


def feet_positions_W(
    p_WB: np.ndarray, R_WB: np.ndarray, q: np.ndarray, params: LittleDogParams = LITTLEDOG
) -> np.ndarray:
    """Foot centres in W, shape (4, 3), for body pose (p_WB, R_WB)."""
    return feet_positions_B(q, params) @ np.asarray(R_WB).T + p_WB


def lower_leg_rotations_B(q: np.ndarray) -> np.ndarray:
    """Orientations (4, 3, 3) of the lower legs (and so of the ball feet) in B: Rx(q0) Ry(q1 + q2).

    A stance foot rolls: its centre moves by r (dphi x n) as its lower leg turns by dphi."""
    q = np.asarray(q, dtype=float)
    a, b = q[:, 0], q[:, 1] + q[:, 2]
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    R = np.empty((len(q), 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 0, 2] = cb, 0.0, sb
    R[:, 1, 0], R[:, 1, 1], R[:, 1, 2] = sa * sb, ca, -sa * cb
    R[:, 2, 0], R[:, 2, 1], R[:, 2, 2] = -ca * sb, sa, ca * cb
    return R


def _jac_rows(q: np.ndarray, c: LegConstants, sl) -> np.ndarray:
    s0, c0, ux, uz, lx, lz = _fk_parts(q, c, sl)
    wx, wz, dy = ux + lx, uz + lz, c.dy[sl]
    J = np.zeros((q.shape[0], 3, 3))
    # d/dq0: e_x x r
    J[:, 1, 0] = -(s0 * dy + c0 * wz)
    J[:, 2, 0] = c0 * dy - s0 * wz
    # d/dq1 = Rx(q0) (e_y x w); d/dq2 = Rx(q0) (e_y x w_lower); e_y x (x, 0, z) = (z, 0, -x)
    J[:, 0, 1], J[:, 1, 1], J[:, 2, 1] = wz, s0 * wx, -c0 * wx
    J[:, 0, 2], J[:, 1, 2], J[:, 2, 2] = lz, s0 * lx, -c0 * lx
    return J


def foot_jacobian_B(q_leg: np.ndarray, leg: Leg, params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """d p_B_foot / d q_leg, shape (3, 3) (rows xyz, columns hip_rx, hip_ry, knee_ry)."""
    i = int(leg)
    q = np.asarray(q_leg, dtype=float).reshape(1, 3)
    return _jac_rows(q, leg_constants(params), slice(i, i + 1))[0]


def feet_jacobians_B(q: np.ndarray, params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """Foot Jacobians of all legs, shape (4, 3, 3)."""
    return _jac_rows(np.asarray(q, dtype=float), leg_constants(params), slice(None))


# ----------------------------------------------------------------------------- inverse


@dataclasses.dataclass(frozen=True)
class IkResult:
    """Joint angles (3,), whether they reach the target within joint limits, and why not."""

    q: np.ndarray
    ok: bool
    reason: str


def _ik_rows(r: np.ndarray, c: LegConstants, sl) -> tuple[np.ndarray, np.ndarray]:
    """IK for foot positions relative to the hip r (n, 3): (q (n, 3) clamped, ok (n,))."""
    rx, ry, rz = r[:, 0], r[:, 1], r[:, 2]
    dy = c.dy[sl]
    q = np.empty_like(r)
    # Roll: (ry, rz) = Rx(q0) (dy, wz) with wz < 0 (foot below the hip in the leg plane);
    # q0 is the angle from (dy, wz) to (ry, rz).
    wz2 = ry * ry + rz * rz - c.dy2[sl]
    wz = -np.sqrt(np.maximum(wz2, 0.0))
    q[:, 0] = np.arctan2(dy * rz - wz * ry, dy * ry + wz * rz)
    # Planar 2-link problem in the hip_ry frame: knee bend delta from the law of cosines.
    k = (rx * rx + wz * wz - c.l_sq_sum[sl]) * c.inv_2l1l2[sl]
    ok = (wz2 >= 0.0) & (np.abs(k) <= 1.0 + _REACH_TOL)
    k = np.clip(k, -1.0, 1.0)
    delta = np.arccos(k)
    delta *= c.branch[sl]
    q[:, 2] = c.b_minus_a1[sl] - delta
    # Hip: angle from the foot direction (rx, -wz) to the inner-leg direction (gx, gy).
    sd = np.sin(delta)
    gy = c.l1_sin_a1[sl] + c.l2_sin_a1[sl] * k + c.l2_cos_a1[sl] * sd
    gx = c.l1_cos_a1[sl] + c.l2_cos_a1[sl] * k - c.l2_sin_a1[sl] * sd
    q[:, 1] = np.arctan2(gy * -wz - gx * rx, gx * -wz + gy * rx)
    lo, hi = c.q_min[sl], c.q_max[sl]
    inside = (q >= lo - _LIMIT_TOL) & (q <= hi + _LIMIT_TOL)
    if not inside.all():
        q1 = q[:, 1]
        alt = q1 - np.copysign(_TWO_PI, q1)  # the same hip angle one turn away
        use_alt = ~inside[:, 1] & (alt >= lo[:, 1] - _LIMIT_TOL) & (alt <= hi[:, 1] + _LIMIT_TOL)
        q[:, 1] = np.where(use_alt, alt, q1)
        inside[:, 1] |= use_alt
        ok &= inside.all(axis=1)
        np.clip(q, lo, hi, out=q)
    return q, ok


def feet_ik_B(
    p_B_feet: np.ndarray, params: LittleDogParams = LITTLEDOG
) -> tuple[np.ndarray, np.ndarray]:
    """IK of all legs: (q (4, 3), ok (4,) bool). Failed legs get clamped, finite angles."""
    c = leg_constants(params)
    return _ik_rows(np.asarray(p_B_feet, dtype=float) - c.p_B_hip, c, slice(None))


def feet_ik_W(
    p_WB: np.ndarray, R_WB: np.ndarray, p_W_feet: np.ndarray, params: LittleDogParams = LITTLEDOG
) -> tuple[np.ndarray, np.ndarray]:
    """IK of all legs for world-frame foot targets (4, 3) and body pose (p_WB, R_WB)."""
    return feet_ik_B((np.asarray(p_W_feet) - p_WB) @ np.asarray(R_WB), params)


def leg_ik_B(p_B_foot: np.ndarray, leg: Leg, params: LittleDogParams = LITTLEDOG) -> IkResult:
    """Analytic IK of one leg in the home-pose knee branch; `ok=False` with a reason if the
    target is out of reach or needs angles outside the joint limits (q is then clamped)."""
    i = int(leg)
    c = leg_constants(params)
    r = (np.asarray(p_B_foot, dtype=float) - c.p_B_hip[i]).reshape(1, 3)
    q, ok = _ik_rows(r, c, slice(i, i + 1))
    if ok[0]:
        return IkResult(q[0], True, "ok")
    return IkResult(q[0], False, _reason(r[0], i, c))


def leg_ik_rows_B(
    p_B_feet: np.ndarray, leg: int, params: LittleDogParams = LITTLEDOG
) -> tuple[np.ndarray, np.ndarray]:
    """IK of one leg for many foot centres (n, 3) in B: (q (n, 3), ok (n,))."""
    c = leg_constants(params)
    i = int(leg)
    return _ik_rows(
        np.atleast_2d(np.asarray(p_B_feet, dtype=float)) - c.p_B_hip[i], c, slice(i, i + 1)
    )


def _reason(r: np.ndarray, i: int, c: LegConstants) -> str:
    parts = []
    wz2 = r[1] ** 2 + r[2] ** 2 - c.dy2[i]
    k = (r[0] ** 2 + max(wz2, 0.0) - c.l_sq_sum[i]) * c.inv_2l1l2[i]
    if wz2 < 0.0:
        parts.append(f"out of reach: target within {abs(c.dy[i]) * 100:.2f} cm of the hip_rx axis")
    if k > 1.0 + _REACH_TOL:
        parts.append(
            f"out of reach: {np.linalg.norm(r) * 100:.2f} cm from the hip, "
            f"max {c.r_max[i] * 100:.2f} cm"
        )
    if k < -1.0 - _REACH_TOL:
        parts.append(
            f"out of reach: {np.linalg.norm(r) * 100:.2f} cm from the hip, "
            f"min {c.r_min[i] * 100:.2f} cm"
        )
    # Angles of the (reach-clamped) solution without joint limits, to name offending joints.
    wide = dataclasses.replace(c, q_min=np.full((4, 3), -np.inf), q_max=np.full((4, 3), np.inf))
    q_raw = _ik_rows(r.reshape(1, 3), wide, slice(i, i + 1))[0][0]
    alt = q_raw[1] - np.copysign(_TWO_PI, q_raw[1])
    if not c.q_min[i, 1] <= q_raw[1] <= c.q_max[i, 1] and c.q_min[i, 1] <= alt <= c.q_max[i, 1]:
        q_raw[1] = alt
    for j, name in enumerate(JOINT_NAMES):
        lo, hi = c.q_min[i, j], c.q_max[i, j]
        if not lo - _LIMIT_TOL <= q_raw[j] <= hi + _LIMIT_TOL:
            parts.append(f"joint limit: {name} {q_raw[j]:+.3f} rad outside [{lo:+.2f}, {hi:+.2f}]")
    return "; ".join(parts) or "unknown"


__all__ = [
    "IkResult",
    "LegConstants",
    "feet_ik_B",
    "feet_ik_W",
    "feet_jacobians_B",
    "feet_positions_B",
    "lower_leg_rotations_B",
    "feet_positions_W",
    "foot_jacobian_B",
    "foot_position_B",
    "leg_constants",
    "leg_ik_B",
    "leg_ik_rows_B",
]
