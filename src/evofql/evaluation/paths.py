"""The compact path of each episode: the robot's position every few control steps, for the
pictures of where a policy drove (``evofql benchmark``'s figure of paths).

:class:`PathRecorder` wraps the environment an evaluation drives in
(:func:`evofql.evaluation.episodes.evaluate_policy`) and keeps, per episode, the start, the
position after every :data:`PATH_EVERY` th step and the last one; :func:`path_rows` makes
them the rows of a ``paths.csv`` (:data:`PATH_FIELDS`), positions rounded to
:data:`PATH_DECIMALS` decimals of a metre.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym

PATH_EVERY = 10
"""Steps between two recorded positions: 10 control periods of 0.1 s, one point per simulated
second, at most 2 cm × 10 = 0.2 m apart at a1's speed (``world/robot.py``)."""
PATH_DECIMALS = 3
"""Positions in millimetres: finer than a step, small enough for many episodes."""
PATH_FIELDS = ("episode", "point", "x", "y")
"""Columns of ``paths.csv``: the 1-based episode, the 0-based point along its path (0 is the
start) and the position in metres."""
PATHS_FILE = "paths.csv"


class PathRecorder(gym.Wrapper):
    """An environment that records the robot's position every ``every`` steps of each
    episode (from its reset), the episode's last step included.

    Parameters
    ----------
    env : gymnasium.Env
        A :class:`~evofql.environment.navigation_env.NavigationEnv` (its info has ``x`` and
        ``y``, metres).
    every : int
        Steps between two recorded positions.
    """

    def __init__(self, env: gym.Env, every: int = PATH_EVERY):
        if every < 1:
            raise ValueError(f"every must be >= 1, got {every}")
        super().__init__(env)
        self.every = every
        self.paths: list[list[tuple[float, float]]] = []
        self._steps = 0

    def reset(self, **kwargs: Any):
        observation, info = self.env.reset(**kwargs)
        self.paths.append([(info["x"], info["y"])])
        self._steps = 0
        return observation, info

    def step(self, action):
        observation, reward, terminated, truncated, info = self.env.step(action)
        self._steps += 1
        if terminated or truncated or self._steps % self.every == 0:
            self.paths[-1].append((info["x"], info["y"]))
        return observation, reward, terminated, truncated, info


def path_rows(paths: list[list[tuple[float, float]]]) -> list[dict[str, Any]]:
    """The rows of ``paths.csv`` (:data:`PATH_FIELDS`) of the episodes' paths, in order."""
    return [{"episode": episode, "point": point, "x": round(x, PATH_DECIMALS),
             "y": round(y, PATH_DECIMALS)}
            for episode, path in enumerate(paths, start=1)
            for point, (x, y) in enumerate(path)]
