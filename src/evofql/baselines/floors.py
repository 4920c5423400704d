"""The floors of a comparison: policies that do not look at all.

- :class:`RandomPolicy`: each step an action drawn uniformly from a1–a4 (seeded);
- :class:`ForwardPolicy`: a1 every step.

A navigator that does no better than these has learned nothing useful.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from evofql.environment.rollout import Transition
from evofql.world import robot


class RandomPolicy:
    """Uniform over a1–a4 each step, drawn from ``rng``."""

    def __init__(self, rng: np.random.Generator):
        self.rng = rng

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        """Nothing to start."""

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        return int(self.rng.integers(robot.NUM_ACTIONS))

    def observe(self, transition: Transition) -> None:
        """Nothing to learn."""

    def step_details(self) -> dict[str, Any]:
        return {}


class ForwardPolicy:
    """a1, forward, every step."""

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        """Nothing to start."""

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        return 0

    def observe(self, transition: Transition) -> None:
        """Nothing to learn."""

    def step_details(self) -> dict[str, Any]:
        return {}
