"""A baseline behind the navigator's sonar safety routine.

The navigator drives with a fixed reflex (:mod:`evofql.learners.fql.safety`: Section V's
escape when a central sonar reads below ``safety_distance_m``, and our ring of it) that no
baseline has. Where a navigator with that routine is compared with a baseline, part of any
difference in collisions is the routine's, not the learning's. :class:`GuardedPolicy` puts
the same routine in front of any baseline: each step the baseline chooses its action as it
would (so a policy with a state of its own, Bug2's mode and hit point, sees every step), and
the routine's reflex, where it has one, is driven instead.

``evofql benchmark --guarded-policy NAME`` benchmarks a baseline so (its label names the
routine's distances); ``--policy NAME`` the baseline alone.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from evofql.environment.rollout import Policy, Transition
from evofql.learners.fql.safety import safety_action


class GuardedPolicy:
    """``policy`` with the safety routine of ``safety_distance_m`` and ``safety_ring_m``
    (:func:`~evofql.learners.fql.safety.safety_action`) taking over where it acts.

    The trajectory's ``safety`` column says which steps were the routine's.
    """

    def __init__(self, policy: Policy, safety_distance_m: float,
                 safety_ring_m: float | None = None):
        if not safety_distance_m > 0 or (safety_ring_m is not None and not safety_ring_m > 0):
            raise ValueError("the safety routine's distances must be > 0 m, got "
                             f"{safety_distance_m} and {safety_ring_m}")
        self.policy = policy
        self.safety_distance_m = safety_distance_m
        self.safety_ring_m = safety_ring_m
        self._reflex = False

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        self.policy.reset(observation, info)

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        chosen = self.policy.act(observation, info)
        reflex = safety_action(observation["sonar"], self.safety_distance_m,
                               self.safety_ring_m)
        self._reflex = reflex is not None
        return chosen if reflex is None else reflex

    def observe(self, transition: Transition) -> None:
        self.policy.observe(transition)

    def step_details(self) -> dict[str, Any]:
        return {**self.policy.step_details(), "safety": int(self._reflex)}
