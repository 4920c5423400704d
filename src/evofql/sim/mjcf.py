"""The MuJoCo model of a scenario: floor, textured walls, the target disc and the P3-DX.

Builds MJCF text from a :class:`~evofql.world.scenario.Scenario` and the robot constants of
:mod:`evofql.world.robot`. The camera needs only what optical flow needs (Section II.B): textured
walls under steady light; shadows, reflections, the skybox, multisampling and the drawing of
sites and rangefinder rays are all off, which keeps software rendering cheap.

The floor is plain grey on purpose: a textured floor would fill the lower half of every
frame with flow from the robot's own motion, which says nothing about the walls.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

from evofql.world import robot
from evofql.world.scenario import Scenario

PHYSICS_TIMESTEP_S = 0.005
"""MuJoCo integration step; one 0.1 s control period is 20 of them. Twice as long would
about halve the physics' cost of a period (``evofql bench step``) but not keep the motion: a
fixed sequence of actions on the curve drifts 5 mm and 0.7° from this step's trajectory
within 10 periods, 32 mm and 7° within 50."""
WHEEL_WIDTH_M = 0.04
WHEEL_MASS_KG = 0.5
CASTER_RADIUS_M = 0.04
WHEEL_VELOCITY_GAIN = 10.0
"""kv of the wheels' velocity servos (N·m per rad/s of error)."""
WHEEL_TORQUE_LIMIT_NM = 2.0
"""Largest torque a wheel's servo may apply. Without a limit the stiff servo stops the inner
wheel of an arc almost at once when a2/a3 follows a1; the tyre cannot pass that on to the
floor, the body skids, and in the first period of the turn it yawed 0.145 rad where the wheel
kinematics give 0.044 (and the wheel angles 0.036), then 0.013 in the next. At 2 N·m the body
yaws as the wheels say (0.034 then 0.043 rad, ±0.002 of the wheel angles) and a1 still covers
0.191 m in its first second from rest (0.195 m at full speed). Measured with MuJoCo 3 at the
0.005 s step; ``tests/sim/test_mujoco_backend.py`` checks it."""
BODY_CLEARANCE_M = 0.05
"""Height of the body box's underside above the floor."""
FLOOR_MARGIN_M = 10.0
"""How far the floor reaches beyond the walls (metres)."""
SENSOR_GROUP = 4
"""MJCF group of sites, which the camera does not draw."""

_TEXTURES = """
    <texture name="tex_noise" type="2d" builtin="flat" mark="random" random="0.5"
             rgb1="0.85 0.8 0.65" rgb2="0.15 0.15 0.2" width="64" height="64"/>
    <texture name="tex_checker" type="2d" builtin="checker" rgb1="0.85 0.85 0.85"
             rgb2="0.2 0.25 0.3" width="64" height="64"/>
    <material name="mat_noise" texture="tex_noise" texrepeat="0.5 0.5" texuniform="true"
              specular="0" shininess="0" reflectance="0"/>
    <material name="mat_checker" texture="tex_checker" texrepeat="5 5" texuniform="true"
              specular="0" shininess="0" reflectance="0"/>
    <material name="mat_flat" rgba="0.7 0.7 0.72 1" specular="0" shininess="0" reflectance="0"/>
    <material name="mat_floor" rgba="0.5 0.5 0.5 1" specular="0" shininess="0" reflectance="0"/>
    <material name="mat_target" rgba="0.1 0.8 0.1 1" specular="0" reflectance="0"/>
    <material name="mat_robot" rgba="0.75 0.1 0.1 1" specular="0.2"/>
    <material name="mat_wheel" rgba="0.1 0.1 0.1 1"/>
"""

_MATERIAL_BY_TEXTURE = {"noise": "mat_noise", "checker": "mat_checker", "flat": "mat_flat"}


def _f(*values: float) -> str:
    return " ".join(f"{v:.6g}" for v in values)


def _yaw_quat(yaw: float) -> str:
    return _f(math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def _upright_quat(yaw: float) -> str:
    """Yaw about z after a quarter turn about x: the box's local y axis points up.

    MuJoCo maps a 2D texture onto a box in the box's local x-y plane, so a wall stands with
    its length along local x, its height along local y and its thickness along local z;
    then both faces of the wall carry the texture undistorted.
    """
    half = math.sqrt(0.5)
    c, s = math.cos(yaw / 2), math.sin(yaw / 2)
    return _f(c * half, c * half, s * half, s * half)


def _walls(scenario: Scenario) -> str:
    lines = []
    for index, wall in enumerate(scenario.walls):
        lines.append(
            f'    <geom name="wall{index}" type="box" class="wall" '
            f'material="{_MATERIAL_BY_TEXTURE[wall.texture]}" '
            f'pos="{_f(wall.center[0], wall.center[1], wall.height / 2)}" '
            f'size="{_f(wall.length / 2, wall.height / 2, wall.thickness / 2)}" '
            f'quat="{_upright_quat(wall.yaw)}"/>'
        )
    return "\n".join(lines)


def _sonars() -> str:
    lines = []
    for index, (x, y, heading_deg) in enumerate(robot.SONAR_LAYOUT):
        heading = math.radians(heading_deg)
        lines.append(
            f'      <site name="sonar{index}" pos="{_f(x, y, robot.SONAR_HEIGHT_M)}" '
            f'zaxis="{_f(math.cos(heading), math.sin(heading), 0)}" size="0.01" '
            f'group="{SENSOR_GROUP}"/>'
        )
    return "\n".join(lines)


def _wheel(side: str, y: float) -> str:
    radius = robot.WHEEL_RADIUS_M
    return f"""
      <body name="{side}_wheel" pos="{_f(0, y, radius)}">
        <joint name="{side}_wheel" type="hinge" axis="0 1 0" damping="0.01"/>
        <geom name="{side}_wheel" type="cylinder" size="{_f(radius, WHEEL_WIDTH_M / 2)}"
              quat="0.707107 0.707107 0 0" mass="{WHEEL_MASS_KG}" material="mat_wheel"
              friction="1.5 0.02 0.001"/>
      </body>"""


def build_mjcf(scenario: Scenario, *, camera_fov_deg: float = robot.CAMERA_FOV_DEG) -> str:
    """MJCF text for ``scenario`` with the P3-DX at its start pose."""
    length, width, height = robot.BODY_SIZE_M
    start = scenario.start
    half_axle = robot.AXLE_LENGTH_M / 2
    cam = robot.CAMERA_POSITION_M
    sensors = "\n".join(
        f'    <rangefinder name="sonar{i}" site="sonar{i}"/>' for i in range(robot.NUM_SONARS)
    )
    target = scenario.target
    # A finite floor with one grid cell: MuJoCo draws an infinite or finely gridded plane
    # as many quads, which triples the software render time.
    xmin, xmax, ymin, ymax = scenario.bounds(margin=FLOOR_MARGIN_M)
    model_name = quoteattr(f"evofql-{scenario.name}")  # a name from a file is data, not XML
    return f"""<mujoco model={model_name}>
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{PHYSICS_TIMESTEP_S}" integrator="implicitfast"/>
  <visual>
    <global offwidth="{robot.CAMERA_RESOLUTION[1]}" offheight="{robot.CAMERA_RESOLUTION[0]}"/>
    <quality shadowsize="0" offsamples="0"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0 0 0" specular="0 0 0"/>
    <map znear="0.01" zfar="30"/>
  </visual>
  <default>
    <default class="wall">
      <geom contype="1" conaffinity="1" friction="0.6 0.005 0.0001"/>
    </default>
  </default>
  <asset>{_TEXTURES}  </asset>
  <worldbody>
    <light name="sun" directional="true" castshadow="false" pos="0 0 5" dir="0.4 0.3 -1"
           diffuse="0.55 0.55 0.55" specular="0 0 0"/>
    <geom name="floor" type="plane" material="mat_floor"
          pos="{_f((xmin + xmax) / 2, (ymin + ymax) / 2, 0)}"
          size="{_f((xmax - xmin) / 2, (ymax - ymin) / 2, max(xmax - xmin, ymax - ymin))}"/>
{_walls(scenario)}
    <geom name="target" type="cylinder" size="{_f(target.radius, 0.001)}"
          pos="{_f(target.x, target.y, 0.001)}" material="mat_target" contype="0"
          conaffinity="0"/>
    <body name="robot" pos="{_f(start.x, start.y, 0)}" quat="{_yaw_quat(start.yaw)}">
      <freejoint name="robot"/>
      <geom name="chassis" type="box" material="mat_robot" mass="{robot.BODY_MASS_KG}"
            pos="{_f(robot.BODY_CENTER_X_M, 0, BODY_CLEARANCE_M + height / 2)}"
            size="{_f(length / 2, width / 2, height / 2)}"/>
      <geom name="caster" type="sphere" size="{CASTER_RADIUS_M}" condim="1" priority="1"
            mass="0.1"
            pos="{_f(robot.BODY_CENTER_X_M - length / 2 + CASTER_RADIUS_M + 0.02, 0,
                     CASTER_RADIUS_M)}" material="mat_wheel"/>
      <camera name="front" pos="{_f(*cam)}" xyaxes="0 -1 0 0 0 1"
              fovy="{camera_fov_deg}"/>
{_sonars()}{_wheel("left", half_axle)}{_wheel("right", -half_axle)}
    </body>
  </worldbody>
  <actuator>
    <velocity name="left_wheel" joint="left_wheel" kv="{WHEEL_VELOCITY_GAIN}"
              forcerange="{_f(-WHEEL_TORQUE_LIMIT_NM, WHEEL_TORQUE_LIMIT_NM)}"/>
    <velocity name="right_wheel" joint="right_wheel" kv="{WHEEL_VELOCITY_GAIN}"
              forcerange="{_f(-WHEEL_TORQUE_LIMIT_NM, WHEEL_TORQUE_LIMIT_NM)}"/>
  </actuator>
  <sensor>
{sensors}
  </sensor>
</mujoco>
"""
