"""Flow features as a Gymnasium observation, for other learners (Section V's proposal of
"the optical flow as input for another machine learning model such as [proximal] policy
optimization"), and the downsampled camera image that an image-based learner sees instead.

:class:`FlowFeatures` wraps a :class:`~evofql.environment.navigation_env.NavigationEnv` so that
each observation
is the vector the FQL controller sees, plus the central sonars: the region densities of
eq. (3) (left to right, in [0, 1]) followed by the four central sonar ranges divided by the
sonar range (1 = nothing within range). Any library that speaks Gymnasium can learn on it,
e.g. Stable-Baselines3::

    import gymnasium as gym, evofql
    from evofql.environment.features import FlowFeatures
    from stable_baselines3 import PPO

    env = FlowFeatures(gym.make("evofql/Curve-v0", reward="r1"))
    PPO("MlpPolicy", env).learn(100_000)
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from evofql.environment.perceiving import AgentPerception
from evofql.environment.rollout import Transition
from evofql.perception.horn_schunck import to_gray
from evofql.perception.pipeline import PerceptionSettings
from evofql.world import robot


def flow_feature_vector(densities: np.ndarray, sonar: np.ndarray) -> np.ndarray:
    """The features of one observation: the region densities, then the central sonars.

    Parameters
    ----------
    densities : ndarray, shape (num_regions,)
        Eq. (3)'s densities, left to right, in [0, 1].
    sonar : ndarray, shape (16,)
        All sonar ranges in metres (:data:`evofql.world.robot.CENTRAL_SONARS` are taken).

    Returns
    -------
    ndarray, float32, shape (num_regions + 4,)
        The densities followed by ``min(range, SONAR_RANGE_M) / SONAR_RANGE_M`` of each
        central sonar (1 = nothing within range).
    """
    central = np.asarray(sonar)[list(robot.CENTRAL_SONARS)]
    near = np.minimum(central, robot.SONAR_RANGE_M) / robot.SONAR_RANGE_M
    return np.concatenate((np.asarray(densities), near)).astype(np.float32)


GOAL_DISTANCE_SCALE_M = 10.0
"""The target distance at and beyond which the goal feature's distance reads 1."""


def goal_feature_vector(bearing_rad: float, distance_m: float) -> np.ndarray:
    """The goal vector as features in [0, 1]: ``(1 + sin b)/2``, ``(1 + cos b)/2`` of the
    target's bearing b (> 0 to the left) and ``min(d, GOAL_DISTANCE_SCALE_M) /
    GOAL_DISTANCE_SCALE_M`` of its distance d, from the robot's odometry (the env's
    ``target_bearing`` and ``target_distance``).

    Returns
    -------
    ndarray, float32, shape (3,)
    """
    return np.array([(1 + np.sin(bearing_rad)) / 2, (1 + np.cos(bearing_rad)) / 2,
                     min(distance_m, GOAL_DISTANCE_SCALE_M) / GOAL_DISTANCE_SCALE_M],
                    dtype=np.float32)


def downsampled_gray(image: np.ndarray, size: int) -> np.ndarray:
    """The camera frame as a small gray image, channel first, for a CNN policy.

    Parameters
    ----------
    image : ndarray, shape (H, W, 3) or (H, W)
        The camera frame (uint8); H and W must be multiples of ``size``.
    size : int
        Side of the result; each output pixel is the mean of an (H/size) × (W/size) block
        of the BT.601 gray image (:func:`~evofql.perception.horn_schunck.to_gray`).

    Returns
    -------
    ndarray, uint8, shape (1, size, size)
        Rounded block means, 0–255.
    """
    gray = to_gray(image)
    height, width = gray.shape
    if size < 1 or height % size or width % size:
        raise ValueError(f"image size {size} must divide the camera frame's "
                         f"{height} × {width} pixels")
    blocks = gray.reshape(size, height // size, size, width // size).mean(axis=(1, 3))
    return np.clip(np.rint(blocks), 0, 255).astype(np.uint8)[None]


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
        return flow_feature_vector(self.perception.seen.densities, observation["sonar"])

    def reset(self, **kwargs):
        observation, info = self.env.reset(**kwargs)
        self.perception.start(observation, info)
        return self._features(observation), info

    def step(self, action):
        observation, reward, terminated, truncated, info = self.env.step(action)
        self.perception.update(Transition(int(action), float(reward), observation, info,
                                          bool(terminated), bool(truncated)))
        return self._features(observation), reward, terminated, truncated, info
