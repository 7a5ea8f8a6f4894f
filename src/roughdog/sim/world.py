"""A world is the LittleDog plus a course: the MJCF scene and its compiled MjModel.

The course's height map becomes a MuJoCo heightfield whose vertices are the map's cell centres,
so a ray cast at a cell centre returns the map's height there.
"""

from __future__ import annotations

import mujoco
import numpy as np

from roughdog.conventions import PHYSICS_DT_S
from roughdog.robot import mjcf
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.terrain import HeightMap

HFIELD_BASE_M = 0.05  # solid depth below the lowest terrain point
MIN_ELEVATION_M = 1e-4  # MuJoCo needs a positive elevation range, even for flat ground
# Elliptic friction cones, their friction rows 100 times stiffer than the normal row. With
# MuJoCo's defaults (pyramidal, impratio 1) friction is as soft as the contact, and a loaded
# foot creeps well inside its friction cone: 2.4 mm/s at a quarter of the limit, 22 mm/s at
# nine tenths. A stance foot should stay where it was put until its load leaves the cone.
CONTACT_OPTIONS = 'cone="elliptic" impratio="100"'
# Contacts four times stiffer than MuJoCo's default (a time constant of 10 ms, not 20 ms;
# critically damped), on every geom. The heightfield is a union of prisms one cell (5 mm)
# wide: once a foot's centre is pushed below the surface, each prism's shallowest way out is
# sideways, the contact normals turn horizontal and the foot stays sunk for good. With the
# default, a loaded foot that slipped off a 7 cm rock sank 1.5 cm into the floor and stayed
# there; on 32 development boards at 10.5 cm a foot sank like that in 7 of the 12 falls. Now
# a foot falling 11.7 cm onto the floor under half the robot's weight stops above its centre.
CONTACT_SOLREF = "0.01 1"


def scene_xml(course: HeightMap, params: LittleDogParams = LITTLEDOG) -> str:
    """The whole scene as MJCF; heightfield data is filled in after compilation."""
    z_min = float(course.heights.min())
    span = max(float(course.heights.max()) - z_min, MIN_ELEVATION_M)
    rx = 0.5 * (course.nx - 1) * course.resolution
    ry = 0.5 * (course.ny - 1) * course.resolution
    cx = course.origin[0] + rx
    cy = course.origin[1] + ry
    return f"""
<mujoco model="littledog">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{PHYSICS_DT_S}" integrator="implicitfast" {CONTACT_OPTIONS}/>
  <size memory="64M"/>
  {mjcf.robot_defaults_xml(params, geom_attrs=f'solref="{CONTACT_SOLREF}"')}
  <visual>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
    <quality shadowsize="0"/>
    <global offwidth="640" offheight="480"/>
  </visual>
  <asset>
    <hfield name="terrain" nrow="{course.ny}" ncol="{course.nx}"
            size="{rx:.10g} {ry:.10g} {span:.10g} {HFIELD_BASE_M}"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.75 0.85 0.95" rgb2="0.3 0.4 0.5"
             width="64" height="64"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.55 0.5 0.45" rgb2="0.5 0.45 0.4"
             width="64" height="64"/>
    <material name="ground" texture="grid" texrepeat="20 20" texuniform="true"/>
  </asset>
  <worldbody>
    <geom name="terrain" type="hfield" hfield="terrain" pos="{cx:.10g} {cy:.10g} {z_min:.10g}"
          contype="{mjcf.TERRAIN_CONTYPE}" conaffinity="{mjcf.TERRAIN_CONAFFINITY}"
          friction="0.0 0.005 0.0001" material="ground"/>
    {mjcf.robot_body_xml(params)}
  </worldbody>
  <actuator>
    {mjcf.robot_actuator_xml(params)}
  </actuator>
</mujoco>
"""


def build_model(course: HeightMap, params: LittleDogParams = LITTLEDOG) -> mujoco.MjModel:
    """Compile the scene and load the course's heights into the heightfield."""
    model = mujoco.MjModel.from_xml_string(scene_xml(course, params))
    z_min = float(course.heights.min())
    span = float(model.hfield_size[0, 2])
    data = (np.asarray(course.heights, dtype=np.float64) - z_min) / span
    model.hfield_data[:] = np.clip(data, 0.0, 1.0).ravel().astype(np.float32)
    return model
