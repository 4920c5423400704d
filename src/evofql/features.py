"""Flow features as a Gymnasium observation, for other learners (Section V's proposal of
"the optical flow as input for another machine learning model such as [proximal] policy
optimization").

:class:`FlowFeatures` wraps a :class:`~evofql.env.NavigationEnv` so that each observation
is the vector the FQL controller sees, plus the central sonars: the region densities of
eq. (3) (left to right, in [0, 1]) followed by the four central sonar ranges divided by the
sonar range (1 = nothing within range). Any library that speaks Gymnasium can learn on it,
e.g. Stable-Baselines3::

    import gymnasium as gym, evofql
    from evofql.features import FlowFeatures
    from stable_baselines3 import PPO

    env = FlowFeatures(gym.make("evofql/Curve-v0", reward="r1"))
    PPO("MlpPolicy", env).learn(100_000)
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from evofql import robot
from evofql.agents.perceiving import AgentPerception
from evofql.perception.pipeline import PerceptionSettings
from evofql.rollout import Transition


class FlowFeatures(gym.Wrapper):
    """Observations: ``num_regions`` flow densities, then 4 central sonars / range, float32.

    Parameters
    ----------
    env : gymnasium.Env
        A navigation environment with ``{"image", "sonar"}`` observations.
    settings : PerceptionSettings, optional
        The perception (flow, number of regions) used for the densities; it is told each
        step's action and yaw change, as the FQL agent's is.
    """

    def __init__(self, env: gym.Env, settings: PerceptionSettings | None = None):
        super().__init__(env)
        self.perception = AgentPerception(settings)
        size = self.perception.settings.num_regions + len(robot.CENTRAL_SONARS)
        self.observation_space = spaces.Box(0.0, 1.0, (size,), np.float32)

    def _features(self, observation: dict[str, np.ndarray]) -> np.ndarray:
        densities = self.perception.seen.densities
        sonar = observation["sonar"][list(robot.CENTRAL_SONARS)]
        near = np.minimum(sonar, robot.SONAR_RANGE_M) / robot.SONAR_RANGE_M
        return np.concatenate((densities, near)).astype(np.float32)

    def reset(self, **kwargs):
        observation, info = self.env.reset(**kwargs)
        self.perception.start(observation, info)
        return self._features(observation), info

    def step(self, action):
        observation, reward, terminated, truncated, info = self.env.step(action)
        self.perception.update(Transition(int(action), float(reward), observation, info,
                                          bool(terminated), bool(truncated)))
        return self._features(observation), reward, terminated, truncated, info
