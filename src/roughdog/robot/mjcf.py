"""MJCF text for the LittleDog, generated from `LittleDogParams` so no number is typed twice.

Pure string generation (no simulator import): `sim/world.py` splices these fragments into a
scene with a terrain. Names: body `trunk`; per leg `{LEG}_hip`, `{LEG}_upper`, `{LEG}_lower`;
joints `{LEG}_hip_rx`, `{LEG}_hip_ry`, `{LEG}_knee_ry`; geoms `trunk_geom`, `{LEG}_shin`,
`{LEG}_foot`; actuators `{joint}_pd` (PD servo) and `{joint}_ff` (feed-forward torque).
The joint's `actuatorfrcrange` clamps the sum of both to the motor's torque limit.
"""

from __future__ import annotations

from roughdog.conventions import JOINT_NAMES, LEGS, Leg
from roughdog.robot.params import LITTLEDOG, LinkInertia, LittleDogParams

# Collision filtering: robot geoms collide with the terrain, never with each other.
ROBOT_CONTYPE, ROBOT_CONAFFINITY = 2, 1
TERRAIN_CONTYPE, TERRAIN_CONAFFINITY = 1, 2
ROBOT_GEOM_GROUP = 1  # the terrain stays in group 0, so rays and renderers can tell them apart


def _v(x) -> str:
    return " ".join(f"{float(c):.10g}" for c in x)


def _inertial(link: LinkInertia, leg: Leg | None = None) -> str:
    com = link.com_m if leg is None else link.com_for(leg)
    return (
        f'<inertial pos="{_v(com)}" mass="{link.mass_kg:.10g}" '
        f'diaginertia="{_v(link.inertia_kg_m2)}"/>'
    )


def joint_names(leg: Leg) -> list[str]:
    return [f"{leg.name}_{j}" for j in JOINT_NAMES]


def _leg_xml(p: LittleDogParams, leg: Leg) -> str:
    lo, hi = p.q_limits(leg)
    names = joint_names(leg)
    tau = p.torque_limit_nm

    def joint(i: int, axis: str) -> str:
        return (
            f'<joint name="{names[i]}" axis="{axis}" range="{lo[i]:.10g} {hi[i]:.10g}" '
            f'actuatorfrclimited="true" actuatorfrcrange="{-tau[i]:.10g} {tau[i]:.10g}"/>'
        )

    foot = p.foot_offset(leg)
    shin_from, shin_to = 0.15 * foot, 0.6 * foot
    geom = f'contype="{ROBOT_CONTYPE}" conaffinity="{ROBOT_CONAFFINITY}" group="{ROBOT_GEOM_GROUP}"'
    return f"""
    <body name="{leg.name}_hip" pos="{_v(p.p_B_hip(leg))}">
      {_inertial(p.hip_link, leg)}
      {joint(0, "1 0 0")}
      <body name="{leg.name}_upper" pos="{_v(p.hip_ry_offset(leg))}">
        {_inertial(p.upper_link, leg)}
        {joint(1, "0 1 0")}
        <geom name="{leg.name}_thigh" type="capsule" size="0.009" fromto="0 0 0 {_v(p.knee_offset())}"
              contype="0" conaffinity="0" group="{ROBOT_GEOM_GROUP}" mass="0" rgba="0.55 0.55 0.6 1"/>
        <body name="{leg.name}_lower" pos="{_v(p.knee_offset())}">
          {_inertial(p.lower_link, leg)}
          {joint(2, "0 1 0")}
          <geom name="{leg.name}_shin" type="capsule" size="{p.shin_capsule_radius_m:.10g}"
                fromto="{_v(shin_from)} {_v(shin_to)}" {geom} mass="0" rgba="0.3 0.3 0.35 1"/>
          <geom name="{leg.name}_foot" type="sphere" size="{p.foot_radius_m:.10g}"
                pos="{_v(foot)}" {geom} mass="0" friction="{p.foot_friction:.10g} 0.005 0.0001"
                rgba="0.1 0.1 0.1 1"/>
          <site name="{leg.name}_foot_site" pos="{_v(foot)}" size="0.004"/>
        </body>
      </body>
    </body>"""


def robot_defaults_xml(p: LittleDogParams = LITTLEDOG, *, geom_attrs: str = "") -> str:
    """The `<default>` block: joint armature and damping, and `geom_attrs` for every geom
    (the world's contact settings)."""
    geom = f"<geom {geom_attrs}/>" if geom_attrs else ""
    return (
        f'<default><joint armature="{p.armature_kg_m2:.10g}" '
        f'damping="{p.joint_damping_nm_s_per_rad:.10g}"/>{geom}</default>'
    )


def robot_body_xml(p: LittleDogParams = LITTLEDOG) -> str:
    """The trunk body with its free joint and four legs, for `<worldbody>`."""
    legs = "".join(_leg_xml(p, leg) for leg in LEGS)
    geom = f'contype="{ROBOT_CONTYPE}" conaffinity="{ROBOT_CONAFFINITY}" group="{ROBOT_GEOM_GROUP}"'
    return f"""
  <body name="trunk" pos="0 0 0.3">
    <freejoint name="root"/>
    {_inertial(p.body)}
    <geom name="trunk_geom" type="box" size="{_v(p.body_box_half_m)}" {geom} mass="0"
          friction="0.8 0.005 0.0001" rgba="0.75 0.2 0.15 1"/>
    <site name="imu" pos="0 0 0" size="0.005"/>
    {legs}
  </body>"""


def robot_actuator_xml(p: LittleDogParams = LITTLEDOG) -> str:
    """PD servo and feed-forward torque actuators, for `<actuator>`, in leg-major order."""
    rows = []
    for leg in LEGS:
        for i, name in enumerate(joint_names(leg)):
            rows.append(
                f'<position name="{name}_pd" joint="{name}" kp="{p.kp_nm_per_rad[i]:.10g}" '
                f'kv="{p.kd_nm_s_per_rad[i]:.10g}"/>'
            )
    for leg in LEGS:
        for i, name in enumerate(joint_names(leg)):
            tau = p.torque_limit_nm[i]
            rows.append(
                f'<motor name="{name}_ff" joint="{name}" ctrllimited="true" '
                f'ctrlrange="{-tau:.10g} {tau:.10g}"/>'
            )
    return "\n    ".join(rows)
