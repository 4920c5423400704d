"""The baselines that need no learning, by name (issue 15): does learning beat them?

- ``flow-balance``: :class:`~evofql.agents.flow_balance.FlowBalancePolicy`, the bees'
  centring response on the ego-motion-compensated flow, with a time-to-contact escape;
- ``braitenberg``: :class:`~evofql.agents.braitenberg.BraitenbergPolicy`, the stock
  CoppeliaSim P3-DX demo's sonar avoidance;
- ``random``, ``forward``: :mod:`evofql.agents.floors`.

``evofql evaluate --policy NAME --scenario S`` evaluates one like a trained run.
"""

from __future__ import annotations

import numpy as np

from evofql import robot
from evofql.agents.braitenberg import BraitenbergPolicy
from evofql.agents.floors import ForwardPolicy, RandomPolicy
from evofql.agents.flow_balance import FlowBalancePolicy
from evofql.robot import DriveSettings
from evofql.rollout import Policy

BASELINES = ("flow-balance", "braitenberg", "random", "forward")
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
    raise ValueError(f"unknown baseline policy {name!r}; choose one of {', '.join(BASELINES)}")
