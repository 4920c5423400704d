"""The frames of an attempt, as a rollout callback: each observation with the action taken in it.

Frame k (k = 0 … n − 1 for an attempt of n steps) is the observation the agent chose step
k + 1's action from, with that action, the dominant rule of its perception and the path up
to there; frame n is the observation where the attempt ended, with no action. An attempt of
n steps therefore has n + 1 frames. Each frame goes to a sink (a video writer, a PNG).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from evofql.environment.rollout import AttemptResult, Callback, Step
from evofql.learners.fql.agent import FQLAgent
from evofql.visualisation.attempt_frame import FrameState
from evofql.world.robot import Pose


class AttemptFrames(Callback):
    """Hands a :class:`~evofql.visualisation.attempt_frame.FrameState` per frame to ``sink``.

    Parameters
    ----------
    agent : FQLAgent
        The agent in the rollout; its ``seen`` is the perception of the latest observation.
    sink : callable
        Called with each frame's state, in order.
    caption : str
        The attempt's line on every frame; the last frame adds the outcome.
    due : callable, optional
        Asked before each frame but the last; a frame is made only when it returns True
        (a live view makes one every few seconds). Default: every frame.
    """

    def __init__(self, agent: FQLAgent, sink: Callable[[FrameState], Any], *,
                 caption: str = "", due: Callable[[], bool] | None = None):
        self.agent, self.sink, self.caption = agent, sink, caption
        self.due = due or (lambda: True)
        self.num_frames = 0

    def on_attempt_start(self, attempt, observation, info) -> None:
        self.attempt = attempt
        self.path: list[tuple[float, float]] = []
        self._hold(0, observation, info)

    def _hold(self, index: int, observation: dict[str, np.ndarray], info: dict[str, Any]
              ) -> None:
        """Keep the observation just reached until the action taken in it is known."""
        self.path.append((info["x"], info["y"]))
        self._held = (index, observation["image"].copy(), observation["sonar"].copy(),
                      dict(info), self.agent.seen, self.agent.perception.strengths.copy())

    def _emit(self, action: int | None, safety: bool, caption: str) -> None:
        index, image, sonar, info, seen, strengths = self._held
        self.sink(FrameState(
            attempt=self.attempt, step=index, sim_time_s=info["sim_time"], image=image,
            seen=seen, strengths=strengths, sonar=sonar,
            pose=Pose(info["x"], info["y"], info["yaw"]), path_xy=np.array(self.path),
            target_distance_m=info["target_distance"], action=action, safety=safety,
            caption=caption,
        ))
        self.num_frames += 1

    def on_step(self, step: Step) -> None:
        if self.due():
            self._emit(step.transition.action, bool(step.details.get("safety", 0)),
                       self.caption)
        self._hold(step.index, step.transition.observation, step.transition.info)

    def on_attempt_end(self, result: AttemptResult) -> None:
        ending = f"ended: {result.outcome} after {result.num_steps} steps"
        self._emit(None, False, f"{self.caption}, {ending}" if self.caption else ending)
