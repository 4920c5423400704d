"""The Pioneer P3-DX as the paper uses it (Section II.A, Fig. 1a), and its four actions.

Geometry follows the stock robot (CoppeliaSim's model, the ARIA ``p3dx`` parameter file):
the origin of the robot frame is the middle of the wheel axle, x points forward, y to the
left, z up; yaw is measured from the world x axis, counter-clockwise.

The actions are Table I's a1–a4 (forward, left, right, back then turn right). The paper
names them only; the wheel speeds and the shape of the a4 macro action are our defaults
(docs/design.md, "What the paper leaves open"), all held in :class:`DriveSettings`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

WHEEL_RADIUS_M = 0.0975
"""Radius of each drive wheel."""
AXLE_LENGTH_M = 0.331
"""Distance between the two drive wheels' contact points."""
BODY_SIZE_M = (0.455, 0.381, 0.237)
"""Length, width and height of the body box."""
BODY_CENTER_X_M = -0.045
"""x of the body box's centre in the robot frame (the axle is ahead of the body's middle)."""
BODY_MASS_KG = 9.0

SONAR_RANGE_M = 1.0
"""Largest distance a sonar reports; beyond it the sonar detects nothing."""
NO_DETECTION = 999.0
"""What a sonar reads when it detects nothing (the paper's convention, Section III.A)."""
SONAR_HEIGHT_M = 0.21
"""Height of the sonar ring above the floor (above the wheels, so rays never hit them)."""

# (x, y, heading) of the 16 sonars in the robot frame: metres, metres, degrees.
# Front ring 0-7 from left to right, rear ring 8-15 from right to left (ARIA p3dx.p).
SONAR_LAYOUT = (
    (0.069, 0.136, 90.0),
    (0.114, 0.119, 50.0),
    (0.148, 0.078, 30.0),
    (0.166, 0.027, 10.0),
    (0.166, -0.027, -10.0),
    (0.148, -0.078, -30.0),
    (0.114, -0.119, -50.0),
    (0.069, -0.136, -90.0),
    (-0.157, -0.136, -90.0),
    (-0.203, -0.119, -130.0),
    (-0.237, -0.078, -150.0),
    (-0.255, -0.027, -170.0),
    (-0.255, 0.027, 170.0),
    (-0.237, 0.078, 150.0),
    (-0.203, 0.119, 130.0),
    (-0.157, 0.136, 90.0),
)
NUM_SONARS = len(SONAR_LAYOUT)
CENTRAL_SONARS = (2, 3, 4, 5)
"""The "four central ultrasonic sensors" of Section III.A: ±30° and ±10°."""

CAMERA_RESOLUTION = (256, 256)
"""Height and width of the camera image in pixels (Section II.A)."""
CAMERA_FOV_DEG = 60.0
"""Field of view of the camera (Section II.A); the image is square, so both axes."""
CAMERA_POSITION_M = (0.19, 0.0, 0.30)
"""Camera position in the robot frame: on the front of the body, looking ahead."""

NUM_ACTIONS = 4
ACTION_NAMES = ("a1 forward", "a2 left", "a3 right", "a4 back then turn right")


def wrapped_angle(angle_rad: float) -> float:
    """``angle_rad`` in [−π, π)."""
    return (angle_rad + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class Pose:
    """A planar pose: position in metres and yaw in radians (counter-clockwise from x)."""

    x: float
    y: float
    yaw: float

    def distance_to(self, point: tuple[float, float]) -> float:
        """Euclidean distance from this pose's position to ``point`` (metres)."""
        return math.hypot(point[0] - self.x, point[1] - self.y)


@dataclass(frozen=True)
class WheelCommand:
    """Hold both wheels at angular velocities (rad/s, positive drives forward) for a time."""

    left_rad_s: float
    right_rad_s: float
    duration_s: float


@dataclass(frozen=True)
class DriveSettings:
    """How the four discrete actions of Table I drive the wheels (our defaults)."""

    control_period_s: float = 0.1
    """Simulated time of one control step; one camera frame is taken per step."""
    forward_rad_s: float = 2.0
    """a1: both wheels at this speed (0.195 m/s)."""
    turn_outer_rad_s: float = 2.0
    """a2/a3: the outer wheel of the arc turn."""
    turn_inner_rad_s: float = 0.5
    """a2/a3: the inner wheel of the arc turn (slower, so the robot arcs, not spins)."""
    reverse_rad_s: float = 2.0
    """a4: both wheels backwards at this speed, then the right turn in place at it."""
    a4_reverse_fraction: float = 0.5
    """a4: the share of the control period spent reversing; the rest rotates right."""

    def commands(self, action: int) -> tuple[WheelCommand, ...]:
        """The wheel commands that make up ``action`` (0 = a1 … 3 = a4) over one period."""
        period = self.control_period_s
        if action == 0:
            return (WheelCommand(self.forward_rad_s, self.forward_rad_s, period),)
        if action == 1:
            return (WheelCommand(self.turn_inner_rad_s, self.turn_outer_rad_s, period),)
        if action == 2:
            return (WheelCommand(self.turn_outer_rad_s, self.turn_inner_rad_s, period),)
        if action == 3:
            back = period * self.a4_reverse_fraction
            speed = self.reverse_rad_s
            return (
                WheelCommand(-speed, -speed, back),
                WheelCommand(speed, -speed, period - back),
            )
        raise ValueError(f"action must be 0..{NUM_ACTIONS - 1} (a1..a4), got {action!r}")


def sonar_world_rays(pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """Origins (16, 2) and unit directions (16, 2) of the sonar rays in the world plane."""
    layout = np.asarray(SONAR_LAYOUT)
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    origins = np.column_stack(
        (pose.x + c * layout[:, 0] - s * layout[:, 1], pose.y + s * layout[:, 0] + c * layout[:, 1])
    )
    angles = pose.yaw + np.radians(layout[:, 2])
    return origins, np.column_stack((np.cos(angles), np.sin(angles)))
