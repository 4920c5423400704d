"""A policy that plays a fixed sequence of actions and perceives every frame.

For ``view-flow``, the report's flow figure and recorded drives: the robot's motion is
chosen in advance, and the perception is the FQL agent's, so :attr:`ScriptedAgent.seen`
is what the controller would have seen.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from evofql.environment.perceiving import AgentPerception
from evofql.environment.rollout import Callback, Step, Transition, rollout
from evofql.perception.pipeline import PerceptionOutput, PerceptionSettings


class ScriptedAgent:
    """Plays ``actions`` in order (then repeats the last one), perceiving each frame.

    Parameters
    ----------
    actions : sequence of int
        0 = a1 … 3 = a4.
    perception : PerceptionSettings, optional
    """

    def __init__(self, actions: Sequence[int], *, perception: PerceptionSettings | None = None):
        if not actions:
            raise ValueError("a scripted drive needs at least one action")
        self.actions = [int(a) for a in actions]
        self.perception = AgentPerception(perception)
        self._next = 0

    @property
    def seen(self) -> PerceptionOutput | None:
        """The perception of the latest observation."""
        return self.perception.seen

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        self.perception.start(observation, info)
        self._next = 0

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        action = self.actions[min(self._next, len(self.actions) - 1)]
        self._next += 1
        return action

    def observe(self, transition: Transition) -> None:
        self.perception.update(transition)

    def step_details(self) -> dict[str, Any]:
        return {"densities": self.seen.densities}


class _LastFrame(Callback):
    def __init__(self, num_steps: int):
        self.num_steps = num_steps
        self.frame: np.ndarray | None = None

    def on_attempt_start(self, attempt, observation, info) -> None:
        self.frame = observation["image"]

    def on_step(self, step: Step) -> bool:
        self.frame = step.transition.observation["image"]
        return step.index < self.num_steps


def drive_and_perceive(env, actions: Sequence[int], *,
                       perception: PerceptionSettings | None = None
                       ) -> tuple[np.ndarray, PerceptionOutput]:
    """Play ``actions`` from the start of ``env``'s scenario (one attempt of
    :func:`evofql.environment.rollout.rollout`, cut short if it ends first); return the last camera
    frame and what the perception saw in it."""
    agent = ScriptedAgent(actions, perception=perception)
    last = _LastFrame(len(actions))
    rollout(env, agent, num_attempts=1, callbacks=[last])
    return last.frame, agent.seen
