"""A fixed, deterministic drive through a scenario, with the true image motion of each step.

The robot weaves down the corridor on a script of a1–a4 (forward, left, right, back then
turn right: a4 is in the script because its commanded turn is the one that differs most from
the turn the robot makes, so an ego-motion flow must be judged on it too), turns away from a
wall its side sonars see too near and takes a4 when one is too near ahead, so one script
drives every shipped scenario for hundreds of steps; it is started again at the start pose
if it touches a wall.
At each step it yields the camera frame, the action applied since the last frame, the
measured yaw change (what encoders or odometry report) and the ground truth of
:mod:`evofql.perception.groundtruth` between the last frame and this one.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from evofql.perception.groundtruth import CameraPose, GroundTruth, ground_truth
from evofql.sim.backend import apply_action
from evofql.sim.mujoco_backend import MujocoBackend
from evofql.world import robot
from evofql.world.robot import DriveSettings
from evofql.world.scenario import load_scenario

WEAVE = (0, 0, 1, 1, 0, 0, 2, 2, 0, 3)
"""The script when no wall is near: two steps each of a1, a2, a1, a3, then a1 and a4."""
SIDE_SONARS = ((0, 1, 2), (5, 6, 7))
"""Sonars that watch the left and the right (``robot.SONAR_LAYOUT``: ±90°, ±50°, ±30°)."""
FRONT_SONARS = (3, 4)
"""Sonars that watch ahead (±10°)."""
NEAR_M = 0.45
"""A side whose nearest sonar reading is below this is too near: turn away from it."""


@dataclass(frozen=True)
class DriveStep:
    """One step of the drive."""

    frame: np.ndarray
    """Camera frame now, uint8, shape (H, W, 3)."""
    action: int | None
    """The action applied since the last frame; None on the first frame of an attempt."""
    measured_yaw_change_rad: float | None
    """The robot's yaw change since the last frame; None on the first frame of an attempt."""
    truth: GroundTruth | None
    """True motion from the last frame to this one, at the last frame's pixels; None on the
    first frame of an attempt."""


def steer(sonars: np.ndarray, step: int) -> int:
    """The scripted action at ``step``: a4 before a near wall ahead, turn away from a near
    side wall, else weave."""
    if min(sonars[i] for i in FRONT_SONARS) < NEAR_M:
        return 3
    left, right = (min(sonars[i] for i in side) for side in SIDE_SONARS)
    if min(left, right) < NEAR_M:
        return 2 if left < right else 1
    return WEAVE[step % len(WEAVE)]


def drive_with_truth(
    scenario: str,
    steps: int,
    *,
    camera_fov_deg: float = robot.CAMERA_FOV_DEG,
    drive: DriveSettings | None = None,
) -> Iterator[DriveStep]:
    """Drive the script through ``scenario`` in MuJoCo for ``steps`` frames.

    Parameters
    ----------
    scenario : str
        A built-in scenario name or a YAML file.
    steps : int
        Frames to yield (including each attempt's first frame).
    camera_fov_deg : float
        Field of view of the camera.
    drive : DriveSettings, optional
        The wheel commands of the actions.

    Yields
    ------
    DriveStep
    """

    drive = drive or DriveSettings()
    backend = MujocoBackend(load_scenario(scenario), camera_fov_deg=camera_fov_deg)
    textured = backend.textured_geom_ids()
    try:
        previous = None
        for step in range(steps):
            if previous is None or backend.body_contact():
                backend.reset()
                action = None
            else:
                action = steer(backend.sonar_ranges(), step)
                apply_action(backend, action, drive)
            frame, depth = backend.camera_frame(), backend.camera_depth()
            segmentation, pose = backend.camera_segmentation(), CameraPose(*backend.camera_pose())
            yaw = backend.pose().yaw
            if action is None:
                yield DriveStep(frame, None, None, None)
            else:
                truth = ground_truth(previous[0], previous[1], previous[2], pose,
                                     textured_ids=textured, fov_deg=camera_fov_deg,
                                     depth_after=depth)
                turn = math.remainder(yaw - previous[3], 2 * math.pi)
                yield DriveStep(frame, action, turn, truth)
            previous = (depth, segmentation, pose, yaw)
    finally:
        backend.close()
