"""The image motion the robot causes by turning, predicted from its own wheels.

A turn of the robot by a yaw angle θ (counter-clockwise seen from above, i.e. to the left)
turns the camera about its vertical axis by θ. Its image motion does not depend on depth:
a point seen at azimuth a (x / (−z) = tan a, to the right) appears at azimuth a + θ, and its
elevation over the horizontal plane is kept, so in image-plane coordinates

    x′ = tan(a + θ),    y′ = y · cos a / cos(a + θ),

and u = f (x′ − x), v = −f (y′ − y) in pixels (rows grow downwards; camera model as in
:mod:`evofql.perception.groundtruth`). This is exact for a rotation about the optical
centre; the camera sits ahead of the wheel axle (``robot.CAMERA_POSITION_M``), so a turn also
moves it sideways, which is part of the translational, depth-dependent flow.

The yaw change of one control period comes either from the commanded action, through the
differential-drive kinematics of :class:`~evofql.world.robot.DriveSettings` (θ = Σ r (ω_R − ω_L)
/ L · Δt over the wheel commands of the action), or from the measured wheel speeds
(encoders, odometry), which also see the wheel servos' lag.
"""

from __future__ import annotations

import math

import numpy as np

from evofql.perception.groundtruth import focal_length_px, normalized_coordinates
from evofql.world import robot
from evofql.world.robot import DriveSettings

RECENT_YAW_CHANGES = 8
"""How many yaw changes' flows :class:`RotationalFlow` keeps (more than the four actions')."""


def commanded_yaw_change(action: int, drive: DriveSettings) -> float:
    """The yaw change (rad, counter-clockwise) that ``action`` commands over one period.

    Parameters
    ----------
    action : int
        0 = a1 … 3 = a4 (Table I).
    drive : DriveSettings
        The wheel speeds and durations of the actions.

    Returns
    -------
    float
        Σ r (ω_R − ω_L) / L · Δt over the action's wheel commands: 0 for a1, > 0 for a2
        (left), < 0 for a3 and a4.
    """
    return sum(
        robot.WHEEL_RADIUS_M * (c.right_rad_s - c.left_rad_s) / robot.AXLE_LENGTH_M * c.duration_s
        for c in drive.commands(action)
    )


class RotationalFlow:
    """Predicts the image motion of a camera yaw on a fixed grid (module docstring).

    Parameters
    ----------
    shape : (int, int)
        (rows, columns) of the flow grid.
    fov_deg : float
        Vertical field of view of the full camera frame.
    factor : int
        The grid is the full frame downsampled by this factor (flow stays in full-frame px).
    """

    def __init__(self, shape: tuple[int, int], *, fov_deg: float, factor: int = 1):
        self.shape = tuple(shape)
        x, y = normalized_coordinates(self.shape, fov_deg, factor=factor)
        self._f = focal_length_px(fov_deg, self.shape[0] * factor)
        self._x, self._y = x, y
        self._azimuth = np.arctan(x)
        self._recent: dict[float, np.ndarray] = {}

    def __call__(self, yaw_change_rad: float) -> np.ndarray:
        """The rotational flow of a yaw change.

        The flows of the last few yaw changes are kept: the commanded turns of the four
        actions are four values, so from the second step on "ego" perception looks its start
        up instead of computing the 128² grid's trigonometry at every step.

        Parameters
        ----------
        yaw_change_rad : float
            Counter-clockwise yaw of the camera between the two frames, radians.

        Returns
        -------
        ndarray, float32, shape (2, rows, columns), read-only
            (u, v) in full-frame px per frame; exactly zero for a zero yaw change.
        """
        yaw = float(yaw_change_rad)
        flow = self._recent.get(yaw)
        if flow is None:
            if len(self._recent) >= RECENT_YAW_CHANGES:
                self._recent.clear()
            flow = self._recent[yaw] = self._compute(yaw)
            flow.flags.writeable = False
        return flow

    def _compute(self, yaw_change_rad: float) -> np.ndarray:
        flow = np.zeros((2, *self.shape), dtype=np.float32)
        if yaw_change_rad == 0:
            return flow
        turned = self._azimuth + yaw_change_rad
        if np.abs(turned).max() >= math.pi / 2:
            raise ValueError(f"a yaw change of {yaw_change_rad} rad turns pixels out of view")
        x_after = np.tan(turned)
        stretch = np.cos(self._azimuth) / np.cos(turned)
        flow[0] = (self._f * (x_after - self._x))[None, :]
        flow[1] = -self._f * np.outer(self._y, stretch - 1.0)
        return flow
