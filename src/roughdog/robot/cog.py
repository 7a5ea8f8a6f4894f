"""Whole-robot centre of gravity from joint angles (body COM at the origin of B).

Link COMs: hip link in the hip_rx joint frame (after Rx(q0)), upper link in the hip_ry frame
(after Ry(q1)), lower link in the knee frame (after Ry(q2)); masses from `LittleDogParams`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog.conventions import LEGS
from roughdog.robot.params import LITTLEDOG, LittleDogParams


@dataclasses.dataclass(frozen=True, eq=False)
class _MassConstants:
    p_B_hip: np.ndarray  # (4, 3)
    c_hip: np.ndarray  # (4, 3) hip link COM in the hip_rx frame
    o_ry: np.ndarray  # (4, 3)
    c_up: np.ndarray  # (4, 3) upper link COM in the hip_ry frame
    o_knee: np.ndarray  # (4, 3)
    c_low: np.ndarray  # (4, 3) lower link COM in the knee frame
    link_mass: np.ndarray  # (3,) hip, upper, lower
    body_com: np.ndarray  # (3,)
    body_mass: float
    total_mass: float
    # Mass-weighted sums for cog_B: sum over links of m_i * (COM in the hip_rx frame) is
    # k0 + Ry(q1) k1 + Ry(q1 + q2) k2 per leg; const is the q-independent part of the sum.
    k0: np.ndarray  # (4, 3)
    k1: np.ndarray  # (4, 3)
    k2: np.ndarray  # (4, 3)
    const: np.ndarray  # (3,)


_CONSTS: dict[int, tuple[LittleDogParams, _MassConstants]] = {}


def _constants(params: LittleDogParams) -> _MassConstants:
    hit = _CONSTS.get(id(params))
    if hit is not None and hit[0] is params:
        return hit[1]
    p_B_hip = np.stack([params.p_B_hip(leg) for leg in LEGS])
    c_hip = np.stack([params.hip_link.com_for(leg) for leg in LEGS])
    o_ry = np.stack([params.hip_ry_offset(leg) for leg in LEGS])
    c_up = np.stack([params.upper_link.com_for(leg) for leg in LEGS])
    o_knee = np.stack([params.knee_offset() for _ in LEGS])
    c_low = np.stack([params.lower_link.com_for(leg) for leg in LEGS])
    m_h, m_u, m_l = params.hip_link.mass_kg, params.upper_link.mass_kg, params.lower_link.mass_kg
    body_com = np.array(params.body.com_m, dtype=float)
    m = _MassConstants(
        p_B_hip=p_B_hip,
        c_hip=c_hip,
        o_ry=o_ry,
        c_up=c_up,
        o_knee=o_knee,
        c_low=c_low,
        link_mass=np.array([m_h, m_u, m_l]),
        body_com=body_com,
        body_mass=params.body.mass_kg,
        total_mass=params.total_mass_kg,
        k0=m_h * c_hip + (m_u + m_l) * o_ry,
        k1=m_u * c_up + m_l * o_knee,
        k2=m_l * c_low,
        const=(m_h + m_u + m_l) * p_B_hip.sum(axis=0) + params.body.mass_kg * body_com,
    )
    if len(_CONSTS) >= 32:  # params variants come and go; keep the cache small
        _CONSTS.clear()
    _CONSTS[id(params)] = (params, m)
    return m


def _ry(s: np.ndarray, c: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Ry(theta) applied row-wise: rows of v (n, 3), angles given by sin/cos (n,)."""
    out = np.empty_like(v)
    out[:, 0] = c * v[:, 0] + s * v[:, 2]
    out[:, 1] = v[:, 1]
    out[:, 2] = c * v[:, 2] - s * v[:, 0]
    return out


def link_coms_B(q: np.ndarray, params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """COMs of the hip, upper and lower links of every leg in B, shape (4, 3, 3) [leg, link,
    xyz]."""
    m = _constants(params)
    q = np.asarray(q, dtype=float)
    ang = np.empty_like(q)
    ang[:, 0] = q[:, 0]
    ang[:, 1] = q[:, 1]
    ang[:, 2] = q[:, 1] + q[:, 2]
    s, c = np.sin(ang), np.cos(ang)
    # In the hip_rx frame (before Rx(q0)): links stacked as (4*3, 3) rows.
    v = np.empty((4, 3, 3))
    v[:, 0] = m.c_hip
    v[:, 1] = m.o_ry + _ry(s[:, 1], c[:, 1], m.c_up)
    v[:, 2] = m.o_ry + _ry(s[:, 1], c[:, 1], m.o_knee) + _ry(s[:, 2], c[:, 2], m.c_low)
    s0, c0 = s[:, 0, None], c[:, 0, None]
    out = np.empty_like(v)
    out[:, :, 0] = v[:, :, 0]
    out[:, :, 1] = c0 * v[:, :, 1] - s0 * v[:, :, 2]
    out[:, :, 2] = s0 * v[:, :, 1] + c0 * v[:, :, 2]
    out += m.p_B_hip[:, None, :]
    return out


def cog_B(q: np.ndarray, params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """Whole-robot centre of mass in B (m), shape (3,), for joint angles q (4, 3)."""
    m = _constants(params)
    q = np.asarray(q, dtype=float)
    ang = np.empty_like(q)
    ang[:, :2] = q[:, :2]
    ang[:, 2] = q[:, 1] + q[:, 2]
    s, c = np.sin(ang), np.cos(ang)
    s1, c1, s12, c12 = s[:, 1], c[:, 1], s[:, 2], c[:, 2]
    k0, k1, k2 = m.k0, m.k1, m.k2
    vx = k0[:, 0] + c1 * k1[:, 0] + s1 * k1[:, 2] + c12 * k2[:, 0] + s12 * k2[:, 2]
    vy = k0[:, 1] + k1[:, 1] + k2[:, 1]
    vz = k0[:, 2] + c1 * k1[:, 2] - s1 * k1[:, 0] + c12 * k2[:, 2] - s12 * k2[:, 0]
    s0, c0 = s[:, 0], c[:, 0]
    total = np.array([vx.sum(), (c0 * vy - s0 * vz).sum(), (s0 * vy + c0 * vz).sum()])
    return (total + m.const) / m.total_mass


def cog_W(
    p_WB: np.ndarray, R_WB: np.ndarray, q: np.ndarray, params: LittleDogParams = LITTLEDOG
) -> np.ndarray:
    """Whole-robot centre of mass in W (m), shape (3,)."""
    return np.asarray(R_WB) @ cog_B(q, params) + p_WB


__all__ = ["cog_B", "cog_W", "link_coms_B"]
