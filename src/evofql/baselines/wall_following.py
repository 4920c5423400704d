"""Boundary following with the sonars, the wall always on the robot's left: Bug2's second
behaviour (:mod:`~evofql.baselines.bug2`).

The boundary is kept on the left because Table I's only turn that does not drive forward,
a4 (back then turn right), turns away from a wall on that side: when the robot gets too
close ahead it can back off without sweeping its body into the wall it follows.

Each period the follower takes the nearest echo among the sonars that look at the left
and ahead, :data:`BOUNDARY_SONARS`, as *the wall point*, in the odometry frame, and steers
its reference point (:data:`REFERENCE_X_M`: on the robot's axis, abreast of the left front
sonar) to circle it anticlockwise (keeping it on the left) at
:attr:`WallFollowSettings.distance_m`: the wanted heading is the tangent of that circle,
turned towards the point by ``gain_rad_per_m`` per metre the robot is too far from it
(away when too near), at most ``max_correction_rad``. Along a straight wall the tangent is
the wall's direction; at a wall ahead (a concave corner, or the hit of Bug2) it is a right
turn; when no sonar sees anything any more (the end of a wall, a convex corner) the last
wall point is kept and the robot circles round it, which is the way round the corner. The
circle's radius (0.45 m) is larger than the arcs' 0.28 m, so the arcs can always follow it,
alternating with a1; a wall end circled on it passes 0.26 m from the body's side.

Before the wall point, the front: a central sonar (:data:`~evofql.world.robot.CENTRAL_SONARS`)
nearer than ``escape_m`` backs the robot off with a4, one nearer than ``front_m`` turns it
right with a3 (at a concave corner the nearest echo may still be the wall beside the robot,
which would not turn it off the wall ahead in time).

The sonars are single rays reaching 1 m (:data:`~evofql.world.robot.SONAR_RANGE_M`), 40°
apart at the sides, so the wall point is the nearest *seen* point, not always the nearest
point of the wall; and a boundary more than 1 m away is not seen at all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from evofql.baselines.goal_seeking import (
    ESCAPE,
    LEFT,
    RIGHT,
    sonar_points,
    steer_action,
    to_odometry_frame,
)
from evofql.world import robot
from evofql.world.robot import Pose, wrapped_angle

REFERENCE_X_M = robot.SONAR_LAYOUT[0][0]
"""x (m, robot frame) of the follower's reference point on the robot's axis: abreast of the
left front sonar (90°), whose echo of a wall alongside is then straight to its left."""
BOUNDARY_SONARS = (0, 1, 2, 3, 4, 14, 15)
"""The sonars whose echoes may be the followed boundary: the left side (90° front and rear,
50°, 130°) and ahead (30°, ±10°); not the right side, whose walls are not the boundary."""


@dataclass(frozen=True)
class WallFollowSettings:
    """How :class:`WallFollower` keeps the wall on its left."""

    distance_m: float = 0.45
    """Wanted distance (m) from the reference point to the wall point: 0.26 m between a
    straight wall and the body's side (half its width is 0.19 m), the left front sonar
    then reading 0.31 m."""
    gain_rad_per_m: float = 2.0
    """Heading correction (rad) towards the wall point per metre too far from it."""
    max_correction_rad: float = math.pi / 4
    """Largest correction: at most 45° off the tangent, so the robot never heads straight
    into the wall or straight away from it."""
    front_m: float = 0.35
    """A central sonar reading below this (m) turns the robot right with a3, whatever the
    wall point says: the wall ahead becomes the wall on the left. Along a straight wall at
    ``distance_m`` the nearest central sonar (30° left) reads 0.74 m."""
    escape_m: float = 0.22
    """A central sonar reading below this (m) backs the robot off with a4: 0.08 m more than
    the collision distance d_l = 0.14 m, some six periods of a4, which backs the robot by
    0.01–0.015 m a period in MuJoCo."""
    deadband_rad: float = 0.05
    """Largest heading error (rad) still driven straight with a1: about one arc period's
    turn (0.044 rad)."""


def orbit_turn_rad(position: tuple[float, float], yaw: float, wall: tuple[float, float],
                   settings: WallFollowSettings) -> float:
    """The heading change (rad, > 0 left) that circles ``wall`` anticlockwise at
    ``settings.distance_m`` from the reference point at ``position`` heading ``yaw`` (module
    docstring)."""
    rx, ry = position[0] - wall[0], position[1] - wall[1]
    tangent = math.atan2(rx, -ry)
    correction = np.clip(settings.gain_rad_per_m * (math.hypot(rx, ry) - settings.distance_m),
                         -settings.max_correction_rad, settings.max_correction_rad)
    return wrapped_angle(tangent + float(correction) - yaw)


def nearest_echo(sonar: np.ndarray, pose: Pose,
                 sonars: tuple[int, ...] = BOUNDARY_SONARS) -> tuple[float, float] | None:
    """The echo of ``sonars`` nearest the reference point, in the odometry frame (m), or None
    where none of them detects anything."""
    points = sonar_points(sonar)[list(sonars)]
    seen = points[~np.isnan(points[:, 0])]
    if not len(seen):
        return None
    nearest = seen[np.argmin(np.hypot(seen[:, 0] - REFERENCE_X_M, seen[:, 1]))]
    x, y = to_odometry_frame(nearest[None, :], pose.x, pose.y, pose.yaw)[0]
    return (float(x), float(y))


class WallFollower:
    """Follows the boundary on the robot's left (module docstring): :meth:`start` at the
    hit, then :meth:`act` every period."""

    def __init__(self, settings: WallFollowSettings | None = None):
        self.settings = settings or WallFollowSettings()
        self.wall_point: tuple[float, float] | None = None
        """The wall point of the latest period, odometry frame (m)."""

    def start(self, sonar: np.ndarray, pose: Pose) -> None:
        """Start on a new boundary at a hit: its first wall point is the nearest echo of the
        central sonars (the obstacle ahead, wherever it lies within ±30°)."""
        self.wall_point = nearest_echo(sonar, pose, robot.CENTRAL_SONARS)

    def act(self, sonar: np.ndarray, pose: Pose) -> int:
        """The action that follows the boundary from ``pose`` with these sonar ranges."""
        sonar = np.asarray(sonar, dtype=np.float64)
        self.wall_point = nearest_echo(sonar, pose) or self.wall_point
        ahead = sonar[list(robot.CENTRAL_SONARS)].min()
        if ahead < self.settings.escape_m:
            return ESCAPE
        if ahead < self.settings.front_m:
            return RIGHT
        if self.wall_point is None:
            return LEFT  # nothing seen since the start: turn to the side the wall is kept on
        reference = (pose.x + REFERENCE_X_M * math.cos(pose.yaw),
                     pose.y + REFERENCE_X_M * math.sin(pose.yaw))
        turn = orbit_turn_rad(reference, pose.yaw, self.wall_point, self.settings)
        return steer_action(turn, self.settings.deadband_rad)
