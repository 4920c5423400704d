"""What the goal-seeking baselines (:mod:`~evofql.baselines.bug2`,
:mod:`~evofql.baselines.potential_field`) share: the goal in the odometry frame, the sonars'
echoes as points, and a steering angle driven as one of Table I's actions.

They know of the world only what :class:`~evofql.environment.navigation_env.NavigationEnv`
gives a policy: the 16 sonar ranges of the observation (m from each sensor, 999 = nothing
within :data:`~evofql.world.robot.SONAR_RANGE_M`) and the info's odometry (``x``, ``y``,
``yaw``: noise-free, like a PointNav agent's "GPS+compass") with the target's
``target_distance`` and ``target_bearing`` (rad, > 0 to the left). Never the walls.

The robot cannot steer continuously: a1 drives straight (0.0195 m a period), a2 / a3 arc
left / right on a radius of 0.28 m (0.044 rad a period, by the wheel speeds of
:class:`~evofql.world.robot.DriveSettings`), and a4 backs off. :func:`steer_action`
turns a wanted change of heading into a1, a2 or a3 with a dead band; a sequence of them
then approximates any gentler curve.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from evofql.world import robot
from evofql.world.robot import wrapped_angle

FORWARD, LEFT, RIGHT, ESCAPE = 0, 1, 2, 3
"""a1 forward, a2 left arc, a3 right arc, a4 back then turn right, as action indices."""

SONAR_HEADINGS_RAD = np.radians([heading for _, _, heading in robot.SONAR_LAYOUT])
"""Each sonar's direction in the robot frame (rad, > 0 to the left)."""
_SONAR_ORIGINS_M = np.array([(x, y) for x, y, _ in robot.SONAR_LAYOUT])


def goal_position(info: dict[str, Any]) -> tuple[float, float]:
    """The target's position (m) in the odometry frame, from the pose and the target's
    distance and bearing in ``info``."""
    heading = info["yaw"] + info["target_bearing"]
    distance = info["target_distance"]
    return (info["x"] + distance * math.cos(heading), info["y"] + distance * math.sin(heading))


def sonar_points(sonar: np.ndarray) -> np.ndarray:
    """The echo of each sonar as a point in the robot frame (m; x ahead, y left), shape
    (16, 2); NaN where the sonar detects nothing."""
    sonar = np.asarray(sonar, dtype=np.float64)
    if sonar.shape != (robot.NUM_SONARS,):
        raise ValueError(f"sonar must have shape ({robot.NUM_SONARS},), got {sonar.shape}")
    detected = np.where(sonar <= robot.SONAR_RANGE_M, sonar, np.nan)
    directions = np.column_stack((np.cos(SONAR_HEADINGS_RAD), np.sin(SONAR_HEADINGS_RAD)))
    return _SONAR_ORIGINS_M + detected[:, None] * directions


def to_odometry_frame(points: np.ndarray, x: float, y: float, yaw: float) -> np.ndarray:
    """Points (n, 2) of the robot frame at pose (``x``, ``y``, ``yaw``) in the odometry frame."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.column_stack((x + c * points[:, 0] - s * points[:, 1],
                            y + s * points[:, 0] + c * points[:, 1]))


def sonars_towards(bearing_rad: float, half_angle_rad: float) -> np.ndarray:
    """Indices of the sonars whose heading lies within ``half_angle_rad`` of ``bearing_rad``
    (both rad in the robot frame)."""
    offsets = np.array([wrapped_angle(h - bearing_rad) for h in SONAR_HEADINGS_RAD])
    return np.flatnonzero(np.abs(offsets) <= half_angle_rad)


def steer_action(turn_rad: float, deadband_rad: float) -> int:
    """a1 for a wanted heading change (rad, > 0 left) within ± ``deadband_rad``, else the arc
    towards it: a2 left, a3 right."""
    if abs(turn_rad) <= deadband_rad:
        return FORWARD
    return LEFT if turn_rad > 0 else RIGHT
