"""Braitenberg sonar avoidance, as in the stock CoppeliaSim Pioneer P3-DX demo script.

The demo (the child script of CoppeliaSim's ``Pioneer_p3dx`` model) reads the 16 sonars
each step; a sonar that detects something nearer than ``noDetectionDist`` = 0.5 m gives
``detect = 1 − (d − 0.2) / (0.5 − 0.2)`` with d clipped below at ``maxDetectionDist`` =
0.2 m (0 for no detection, 1 at 0.2 m and nearer), and the wheel speeds are

    v_L = v0 + Σᵢ braitenbergL[i] · detect[i],    v_R = v0 + Σᵢ braitenbergR[i] · detect[i],

with v0 = 2 rad/s and the weights of :data:`BRAITENBERG_LEFT` / :data:`BRAITENBERG_RIGHT`
(front sonars 1–8, left to right; the rear ring weighs 0). An obstacle on the left slows the
right wheel more than the left one, so the robot turns right, away from it; one straight
ahead slows both, down to reversing.

Our robot has Table I's four discrete actions, not continuous wheel speeds, and the
comparison is between controllers of the same robot, so the demo's command is mapped onto
the action that drives most like it (:func:`braitenberg_action`): by the curvature
κ = (v_R − v_L) / ((v_R + v_L) / 2) of its path (turn per distance; independent of the
speed, which a discrete action cannot match anyway). a2 / a3's arcs have κ = ±(2.0 − 0.5)
/ 1.25 = ±1.2 (:class:`~evofql.world.robot.DriveSettings`), a1's κ = 0; the nearest of the three
is taken (|κ| < 0.6: a1). When the demo would not move forward at all (v_R + v_L ≤ 0: it
reverses or spins in place), the action is a4, back then turn right, the only action that
backs away. Our v0 equals a1's wheel speed (2 rad/s), and our sonars have the demo's layout
(:data:`evofql.world.robot.SONAR_LAYOUT`, ARIA order) and report ranges from the sensor, like
CoppeliaSim's proximity sensors.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from evofql.environment.rollout import Transition
from evofql.world import robot
from evofql.world.robot import DriveSettings

BRAITENBERG_LEFT = (-0.2, -0.4, -0.6, -0.8, -1.0, -1.2, -1.4, -1.6,
                    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
"""The demo's ``braitenbergL``: weight of each sonar's detection on the left wheel."""
BRAITENBERG_RIGHT = (-1.6, -1.4, -1.2, -1.0, -0.8, -0.6, -0.4, -0.2,
                     0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
"""The demo's ``braitenbergR``: weight of each sonar's detection on the right wheel."""
NO_DETECTION_DIST_M = 0.5
"""The demo's ``noDetectionDist``: farther obstacles are ignored."""
MAX_DETECTION_DIST_M = 0.2
"""The demo's ``maxDetectionDist``: nearer obstacles count as at this distance (detect = 1)."""
BASE_SPEED_RAD_S = 2.0
"""The demo's ``v0``: both wheels' speed with nothing detected."""


def detections(sonar: np.ndarray) -> np.ndarray:
    """The demo's ``detect`` of each sonar: 0 beyond 0.5 m (or no detection), rising
    linearly to 1 at 0.2 m and nearer."""
    sonar = np.asarray(sonar, dtype=np.float64)
    if sonar.shape != (robot.NUM_SONARS,):
        raise ValueError(f"sonar must have shape ({robot.NUM_SONARS},), got {sonar.shape}")
    near = np.maximum(sonar, MAX_DETECTION_DIST_M)
    detect = 1.0 - (near - MAX_DETECTION_DIST_M) / (NO_DETECTION_DIST_M - MAX_DETECTION_DIST_M)
    return np.where(sonar < NO_DETECTION_DIST_M, detect, 0.0)


def braitenberg_wheel_speeds(sonar: np.ndarray) -> tuple[float, float]:
    """The demo's (v_L, v_R) in rad/s for the 16 sonar ranges (m; 999 = no detection)."""
    detect = detections(sonar)
    return (BASE_SPEED_RAD_S + float(np.dot(BRAITENBERG_LEFT, detect)),
            BASE_SPEED_RAD_S + float(np.dot(BRAITENBERG_RIGHT, detect)))


def arc_curvature(left_rad_s: float, right_rad_s: float) -> float:
    """κ = (v_R − v_L) / ((v_R + v_L) / 2): turn (rad) per wheel-radian of forward travel,
    > 0 to the left."""
    return (right_rad_s - left_rad_s) / ((right_rad_s + left_rad_s) / 2)


def braitenberg_action(left_rad_s: float, right_rad_s: float,
                       drive: DriveSettings | None = None) -> int:
    """The discrete action that drives most like the wheel speeds (module docstring)."""
    if left_rad_s + right_rad_s <= 0:
        return 3
    drive = drive or DriveSettings()
    arc = arc_curvature(drive.turn_inner_rad_s, drive.turn_outer_rad_s)
    curvature = arc_curvature(left_rad_s, right_rad_s)
    choices = {0: 0.0, 1: arc, 2: -arc}
    return min(choices, key=lambda action: abs(curvature - choices[action]))


class BraitenbergPolicy:
    """The stock P3-DX demo's Braitenberg avoidance on our four actions; no learning.

    Parameters
    ----------
    drive : DriveSettings, optional
        For the curvature of a2 / a3's arcs.
    """

    def __init__(self, *, drive: DriveSettings | None = None):
        self.drive = drive or DriveSettings()
        self._details: dict[str, Any] = {}

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        self._details = {}

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        left, right = braitenberg_wheel_speeds(observation["sonar"])
        self._details = {"left_rad_s": left, "right_rad_s": right}
        return braitenberg_action(left, right, self.drive)

    def observe(self, transition: Transition) -> None:
        """Nothing to learn."""

    def step_details(self) -> dict[str, Any]:
        return dict(self._details)
