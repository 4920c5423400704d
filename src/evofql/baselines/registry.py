"""The baselines that need no learning, by name: does learning beat them?

- ``flow-balance``: :class:`~evofql.baselines.flow_balance.FlowBalancePolicy`, the bees'
  centring response on the ego-motion-compensated flow, with a time-to-contact escape;
- ``braitenberg``: :class:`~evofql.baselines.braitenberg.BraitenbergPolicy`, the stock
  CoppeliaSim P3-DX demo's sonar avoidance;
- ``random``, ``forward``: :mod:`evofql.baselines.floors`;
- ``bug2``: :class:`~evofql.baselines.bug2.Bug2Policy`, Bug2 (Lumelsky & Stepanov 1987) on
  the sonars and the odometry: to the goal along the start–goal line, round an obstacle with
  the wall on the left;
- ``potential-field``: :class:`~evofql.baselines.potential_field.PotentialFieldPolicy`, an
  attraction to the goal and Khatib's (1986) repulsion from each sonar's echo.

``bug2`` and ``potential-field`` seek the goal: they read the odometry and the target's
distance and bearing from the env's info; the others only avoid walls.

Any of them can drive behind the navigator's sonar safety routine
(:mod:`evofql.evaluation.guarded`, ``evofql benchmark --guarded-policy NAME``).

``evofql evaluate --policy NAME --scenario S`` evaluates one like a trained run.
"""

from __future__ import annotations

import numpy as np

from evofql.baselines.braitenberg import BraitenbergPolicy
from evofql.baselines.bug2 import Bug2Policy
from evofql.baselines.floors import ForwardPolicy, RandomPolicy
from evofql.baselines.flow_balance import FlowBalancePolicy
from evofql.baselines.potential_field import PotentialFieldPolicy
from evofql.environment.rollout import Policy
from evofql.world import robot
from evofql.world.robot import DriveSettings

BASELINES = ("flow-balance", "braitenberg", "random", "forward", "bug2", "potential-field")
"""Names of the baselines, for ``evofql evaluate --policy``."""


def make_baseline(name: str, *, seed: int = 0, drive: DriveSettings | None = None,
                  camera_fov_deg: float = robot.CAMERA_FOV_DEG) -> Policy:
    """The baseline ``name`` (:data:`BASELINES`); ``seed`` seeds ``random``'s draws."""
    if name == "flow-balance":
        return FlowBalancePolicy(drive=drive, camera_fov_deg=camera_fov_deg)
    if name == "braitenberg":
        return BraitenbergPolicy(drive=drive)
    if name == "random":
        return RandomPolicy(np.random.default_rng(seed))
    if name == "forward":
        return ForwardPolicy()
    if name == "bug2":
        return Bug2Policy()
    if name == "potential-field":
        return PotentialFieldPolicy()
    raise ValueError(f"unknown baseline policy {name!r}; choose one of {', '.join(BASELINES)}")
