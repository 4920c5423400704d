"""The one interface every simulator backend implements (MuJoCo, CoppeliaSim).

A backend owns a simulated P3-DX in one scenario and knows nothing of learning: it resets
the robot to the scenario's start, holds wheel speeds for a while, and reads the sensors
(the camera frame, the 16 sonars, the pose, wall contacts, simulated time). The discrete
actions a1–a4 of Table I become wheel commands in :mod:`evofql.world.robot`;
:func:`apply_action` runs one of them for one control period on any backend.
"""

from __future__ import annotations

import math
from typing import Protocol, runtime_checkable

import numpy as np

from evofql.world.robot import DriveSettings, Pose, WheelCommand
from evofql.world.scenario import Scenario


@runtime_checkable
class Backend(Protocol):
    """A simulated P3-DX in a scenario."""

    scenario: Scenario
    """The scenario the robot is in now."""

    def reset(self, scenario: Scenario | None = None, *, start: Pose | None = None) -> None:
        """Put the robot at the start pose of ``scenario`` (default: the current one), or at
        ``start`` when given (a jittered start), at rest, with simulated time at 0. A new
        scenario rebuilds the world."""

    def drive(self, command: WheelCommand) -> None:
        """Hold the wheel speeds of ``command`` for its duration of simulated time."""

    def camera_frame(self) -> np.ndarray:
        """The camera image now: uint8, shape (256, 256, 3), RGB, row 0 at the top."""

    def sonar_ranges(self) -> np.ndarray:
        """The 16 sonar readings in metres, float64, shape (16,), in the stock order; a
        sonar that detects nothing within its range reads 999 (``robot.NO_DETECTION``)."""

    def pose(self) -> Pose:
        """The robot's planar pose in the world frame."""

    def body_contact(self) -> bool:
        """Whether any part of the robot touches a wall now."""

    def sim_time(self) -> float:
        """Simulated seconds since the last reset."""

    def close(self) -> None:
        """Release the simulator (renderer, connection)."""


def physics_steps(duration_s: float, timestep_s: float) -> int:
    """The whole number of physics steps of ``timestep_s`` that make up ``duration_s``.

    Every backend holds a wheel command for exactly this many steps (MuJoCo's
    ``opt.timestep``, CoppeliaSim's simulation time step), so one control period is the
    same simulated time on both. A duration that is not a whole multiple of the time step
    (to 1e-6 of a step) is refused rather than rounded silently.
    """
    if not (timestep_s > 0 and math.isfinite(timestep_s)):
        raise ValueError(f"the physics time step must be a positive number, got {timestep_s}")
    steps = duration_s / timestep_s
    whole = round(steps)
    if whole < 1 or abs(steps - whole) > 1e-6:
        raise ValueError(
            f"a wheel command of {duration_s} s is not a whole number of the simulator's "
            f"{timestep_s} s physics steps; choose a control period (and a4 fraction) that is")
    return whole


def apply_action(backend: Backend, action: int, drive: DriveSettings) -> None:
    """Run discrete action ``action`` (0 = a1 … 3 = a4) for one control period."""
    for command in drive.commands(action):
        backend.drive(command)
