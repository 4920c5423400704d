"""Stable-Baselines3's PPO as a policy of :func:`evofql.environment.rollout.rollout`.

SB3 normally drives its own loop (``model.learn`` on a VecEnv). Here the project's rollout
loop drives the robot, so that PPO gets the same attempt budget (one attempt = one
episode), the same callbacks, run directory and evaluation as the FQL agent, and
:class:`PPOAgent` does what SB3's ``OnPolicyAlgorithm.collect_rollouts`` does for one env,
step for step:

- :meth:`PPOAgent.act`: the policy network's sampled action, its value and log-probability
  for the current observation (in greedy mode: the most probable action, nothing stored);
- :meth:`PPOAgent.observe`: the step goes into SB3's rollout buffer (observation, action,
  reward × ``reward_scale``, episode start, value, log-probability); a step cut by the time
  limit has its reward bootstrapped by γ V(s') as SB3 does; when the buffer holds
  ``n_steps`` steps, the returns and GAE advantages are computed with the value of the
  observation reached, PPO's update (``model.train()``: ``n_epochs`` epochs of clipped
  surrogate minibatches) runs, and the buffer starts again. An update may fall within an
  attempt, as with SB3's own loop.

SB3's PPO object is built on a stand-in env that only carries the spaces (the real env is
the rollout's), and logs into a logger without outputs. The model is saved with SB3's
``save`` (a zip of its parameters and settings); ``PPO.load`` unpickles parts of that
file, so load only models you made yourself.

With the sonar safety routine (:attr:`~evofql.learners.ppo.config.PPOConfig.safety_distance_m`,
the FQL method's :func:`~evofql.learners.fql.safety.safety_action`), a step the routine takes
over is driven by it and left out of the rollout buffer, as the FQL controller neither acts
nor learns on it: the buffer holds the policy's steps only, each with its own reward (the
steps between two of them in the routine's hands are not bootstrapped across, as SB3's loop
would with no gap: a simplification for both learners alike).

With :attr:`~evofql.learners.ppo.config.PPOSettings.recurrent`, the model is sb3-contrib's
``RecurrentPPO`` (an LSTM policy), driven as its own ``collect_rollouts`` drives it: each
step's LSTM states (actor's and critic's) go into its recurrent rollout buffer with the step,
the value of a cut step and of the last step before an update are taken with the critic's
states, and an attempt's first step is an episode start (the LSTM's states zeroed). The
states an attempt starts from are zeros (sb3-contrib carries the last attempt's, which the
episode start multiplies by 0): so a resumed run, whose checkpoint does not hold them,
goes on bit for bit.

Between two attempts, what the agent's next steps depend on beyond the saved model is the
part of the rollout buffer filled so far, the step and update counts, and the states of the
random streams that PPO draws from (torch's, for the sampled actions; NumPy's global one,
for the minibatches): :meth:`PPOAgent.learning_state` gives them and
:meth:`PPOAgent.restore_learning_state` puts them back, so that a run resumed from its
checkpoint (:mod:`evofql.learners.ppo.checkpoint`) goes on bit for bit.
"""

from __future__ import annotations

import io
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

try:
    import torch
    from sb3_contrib import RecurrentPPO
    from sb3_contrib.common.recurrent.type_aliases import RNNStates
    from stable_baselines3 import PPO
    from stable_baselines3.common.logger import Logger
    from stable_baselines3.common.utils import obs_as_tensor
except ImportError as error:  # the optional extra
    raise ImportError(f"PPO needs Stable-Baselines3, sb3-contrib and torch ({error}); "
                      "install the optional extra: pip install 'evofql[rl]'") from error

from evofql.environment.features import (
    downsampled_gray,
    flow_feature_vector,
    goal_feature_vector,
)
from evofql.environment.perceiving import AgentPerception
from evofql.environment.rollout import Transition
from evofql.learners.fql.safety import safety_action
from evofql.learners.ppo.checkpoint import buffer_fields, numpy_state
from evofql.learners.ppo.config import PPOConfig
from evofql.perception.sonar_sets import near_memberships
from evofql.world import robot


class FeatureObservation:
    """The flow features (densities + central sonars) of each observation, perceived as the
    FQL agent perceives (:class:`~evofql.environment.perceiving.AgentPerception`); with the
    perception's ``sonar_sets``, followed by the sonar groups' memberships in "near" that the
    FQL state has (:func:`~evofql.perception.sonar_sets.near_memberships`: left, ahead,
    right); with ``goal``, followed by the goal vector
    (:func:`~evofql.environment.features.goal_feature_vector`)."""

    policy = "MlpPolicy"

    def __init__(self, config: PPOConfig, *, goal: bool = False):
        self.perception = AgentPerception(config.perception, drive=config.drive,
                                          camera_fov_deg=config.camera_fov_deg)
        self.goal = goal
        settings = self.perception.settings
        size = (settings.num_regions + len(robot.CENTRAL_SONARS) + settings.sonar_sets
                + (3 if goal else 0))
        self.space = spaces.Box(0.0, 1.0, (size,), np.float32)

    def _features(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> np.ndarray:
        settings = self.perception.settings
        parts = [flow_feature_vector(self.perception.seen.densities, observation["sonar"])]
        if settings.sonar_sets:
            parts.append(near_memberships(observation["sonar"], settings.sonar_near_m,
                                          settings.sonar_far_m).astype(np.float32))
        if self.goal:
            parts.append(goal_feature_vector(info["target_bearing"], info["target_distance"]))
        return np.concatenate(parts)

    def start(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> np.ndarray:
        self.perception.start(observation, info)
        return self._features(observation, info)

    def update(self, transition: Transition) -> np.ndarray:
        self.perception.update(transition)
        return self._features(transition.observation, transition.info)

    def details(self) -> dict[str, Any]:
        return {"densities": self.perception.seen.densities}


class ImageObservation:
    """The camera frame, gray, downsampled to ``image_size``² (channel first, uint8)."""

    policy = "CnnPolicy"

    def __init__(self, config: PPOConfig):
        self.size = config.image_size
        self.space = spaces.Box(0, 255, (1, self.size, self.size), np.uint8)

    def start(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> np.ndarray:
        return downsampled_gray(observation["image"], self.size)

    def update(self, transition: Transition) -> np.ndarray:
        return downsampled_gray(transition.observation["image"], self.size)

    def details(self) -> dict[str, Any]:
        return {}


def make_observation(config: PPOConfig) -> FeatureObservation | ImageObservation:
    """The observation encoder of ``config.observation``."""
    if config.observation == "image":
        return ImageObservation(config)
    return FeatureObservation(config, goal=config.observation == "features-goal")


class _SpacesOnly(gym.Env):
    """What SB3's constructor needs of an env: its spaces. The rollout steps the real one."""

    def __init__(self, observation_space: spaces.Space):
        self.observation_space = observation_space
        self.action_space = spaces.Discrete(robot.NUM_ACTIONS)

    def reset(self, *, seed=None, options=None):
        raise RuntimeError("a PPOAgent's model is driven by evofql.environment.rollout, "
                           "not model.learn")

    def step(self, action):
        raise RuntimeError("a PPOAgent's model is driven by evofql.environment.rollout, "
                           "not model.learn")


class PPOAgent:
    """SB3 PPO behind :class:`evofql.environment.rollout.Policy`, learning as it drives.

    Parameters
    ----------
    config : PPOConfig
        The observation and PPO's settings (``config.seed`` seeds torch, NumPy's global
        stream that SB3's minibatches draw from, and the action space).
    greedy : bool
        Take the most probable action and learn nothing (evaluation).
    model : bytes, optional
        A model saved by :meth:`save_model` to start from (default: a new one).
    """

    def __init__(self, config: PPOConfig, *, greedy: bool = False, model: bytes | None = None):
        torch.set_num_threads(config.ppo.num_threads)
        self.config = config
        self.greedy = greedy
        self.recurrent = config.ppo.recurrent
        self.encoder = make_observation(config)
        algorithm = RecurrentPPO if self.recurrent else PPO
        self.fields = buffer_fields(self.recurrent)
        """The rollout buffer's fields that :meth:`learning_state` keeps."""
        if model is None:
            policy = (self.encoder.policy.replace("Policy", "LstmPolicy") if self.recurrent
                      else self.encoder.policy)
            self.model = algorithm(policy, _SpacesOnly(self.encoder.space),
                                   seed=config.seed, device="cpu", verbose=0,
                                   **config.ppo.model_kwargs())
        else:
            self.model = algorithm.load(io.BytesIO(model), device="cpu")
            if self.model.observation_space != self.encoder.space:
                raise ValueError(f"the saved PPO model observes {self.model.observation_space}"
                                 f", the config's observation is {self.encoder.space}")
        self.model.set_logger(Logger(folder=None, output_formats=[]))
        self.model.policy.set_training_mode(False)
        self.buffer = self.model.rollout_buffer
        self.num_updates = 0
        """PPO updates done (one per ``n_steps`` steps)."""
        self._obs: np.ndarray | None = None
        self._episode_start = True
        self._pending: tuple[Any, torch.Tensor, torch.Tensor] | None = None
        self._lstm: RNNStates | None = None
        """A recurrent policy's states after the last step (None: not recurrent)."""
        self._lstm_before: RNNStates | None = None
        """Its states before the last step: what the buffer stores with it."""
        self._reflex = False
        """Whether the safety routine took the last step."""

    def _tensor(self, obs: np.ndarray) -> torch.Tensor:
        return obs_as_tensor(obs[None], self.model.device)

    def _zero_states(self) -> RNNStates:
        lstm = self.model.policy.lstm_actor
        shape = (lstm.num_layers, 1, lstm.hidden_size)
        return RNNStates(*((torch.zeros(shape), torch.zeros(shape)) for _ in range(2)))

    def value(self, obs: np.ndarray, *, episode_start: bool = False) -> float:
        """The value network's V of one encoded observation (a recurrent critic's from its
        states after the last step; ``episode_start`` zeroes them)."""
        with torch.no_grad():
            return float(self._values(obs, episode_start)[0, 0])

    def _values(self, obs: np.ndarray, episode_start: bool) -> torch.Tensor:
        if not self.recurrent:
            return self.model.policy.predict_values(self._tensor(obs))
        starts = torch.tensor([float(episode_start)])
        return self.model.policy.predict_values(self._tensor(obs), self._lstm.vf, starts)

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        self._obs = self.encoder.start(observation, info)
        self._episode_start = True
        if self.recurrent:
            self._lstm = self._zero_states()

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        reflex = safety_action(observation["sonar"], self.config.safety_distance_m,
                               self.config.safety_ring_m)
        self._reflex = reflex is not None
        if self._reflex:
            return reflex
        with torch.no_grad():
            if self.recurrent:
                starts = torch.tensor([float(self._episode_start)])
                self._lstm_before = self._lstm
                actions, values, log_probs, self._lstm = self.model.policy(
                    self._tensor(self._obs), self._lstm, starts, deterministic=self.greedy)
                if self.greedy:
                    return int(actions[0])
            elif self.greedy:
                return int(self.model.policy._predict(self._tensor(self._obs),
                                                      deterministic=True)[0])
            else:
                actions, values, log_probs = self.model.policy(self._tensor(self._obs))
        self._pending = (actions.cpu().numpy().reshape(-1, 1), values, log_probs)
        return int(self._pending[0][0, 0])

    def observe(self, transition: Transition) -> None:
        reached = self.encoder.update(transition)
        if self._reflex:  # the routine's step: perceived, not the policy's, not learned
            self._obs = reached
            return
        if not self.greedy:
            self._store(transition, reached)
        self._obs = reached
        self._episode_start = False

    def _store(self, transition: Transition, reached: np.ndarray) -> None:
        actions, values, log_probs = self._pending
        reward = transition.reward * self.config.ppo.reward_scale
        if transition.truncated and not transition.terminated:
            reward += self.model.gamma * self.value(reached)
        recurrent = {"lstm_states": self._lstm_before} if self.recurrent else {}
        self.buffer.add(self._obs[None], actions, np.array([reward], np.float32),
                        np.array([self._episode_start]), values, log_probs, **recurrent)
        self.model.num_timesteps += 1
        if self.buffer.full:
            self._update(reached, transition.terminated or transition.truncated)

    def _update(self, reached: np.ndarray, done: bool) -> None:
        with torch.no_grad():
            last_values = self._values(reached, done)
        self.buffer.compute_returns_and_advantage(last_values=last_values,
                                                  dones=np.array([done]))
        self.model.train()
        self.model.policy.set_training_mode(False)
        self.buffer.reset()
        self.num_updates += 1

    def step_details(self) -> dict[str, Any]:
        return {**self.encoder.details(), "safety": int(self._reflex)}

    def learning_state(self) -> dict[str, Any]:
        """Between attempts, all that the next attempt depends on beyond the model: the
        filled part of the rollout buffer (:attr:`fields`, NumPy arrays; the observations
        in the observation space's type), the counts
        (``num_updates``, ``num_timesteps``) and the random streams' states (``torch_rng``,
        a uint8 array; ``numpy_rng``, NumPy's legacy global state as a JSON-able dict)."""
        filled = self.buffer.pos
        # SB3's minibatches draw from NumPy's legacy global stream, so that is what to keep.
        kind, keys, position, has_gauss, cached = np.random.get_state()  # noqa: NPY002
        return {
            "buffer": {name: getattr(self.buffer, name)[:filled].astype(self._dtype(name))
                       for name in self.fields},
            "num_updates": self.num_updates, "num_timesteps": self.model.num_timesteps,
            "torch_rng": torch.get_rng_state().numpy().copy(),
            "numpy_rng": {"kind": kind, "keys": keys.tolist(), "position": int(position),
                          "has_gauss": int(has_gauss), "cached_gaussian": float(cached)},
        }

    def _dtype(self, name: str) -> np.dtype:
        """The type a buffer field is saved as: the observation space's for the observations
        (SB3 holds them as float32; an image's are bytes, a quarter of the size, exactly),
        SB3's own for the others."""
        return self.encoder.space.dtype if name == "observations" \
            else getattr(self.buffer, name).dtype

    def restore_learning_state(self, state: dict[str, Any]) -> None:
        """Put back what :meth:`learning_state` gave (after ``PPO.load``, which reseeds the
        streams). Raises ValueError if the buffer's arrays do not fit this agent's."""
        self.buffer.reset()
        missing = [name for name in self.fields if name not in state["buffer"]]
        if missing:
            raise ValueError(f"the saved rollout buffer lacks {', '.join(missing)}")
        lengths = {len(state["buffer"][name]) for name in self.fields}
        if len(lengths) != 1 or lengths.pop() >= self.buffer.buffer_size:
            raise ValueError(f"the saved rollout buffer's fields differ in length or fill "
                             f"it (n_steps is {self.buffer.buffer_size})")
        for name in self.fields:
            saved, mine = state["buffer"][name], getattr(self.buffer, name)
            if saved.shape[1:] != mine.shape[1:] or saved.dtype != self._dtype(name):
                raise ValueError(f"the saved rollout buffer's {name} are {saved.dtype} "
                                 f"{saved.shape[1:]}, this agent's {self._dtype(name)} "
                                 f"{mine.shape[1:]}")
            mine[:len(saved)] = saved
        self.buffer.pos = len(state["buffer"]["rewards"])
        self.num_updates = state["num_updates"]
        self.model.num_timesteps = state["num_timesteps"]
        torch.set_rng_state(torch.from_numpy(state["torch_rng"]))
        np.random.set_state(numpy_state(state["numpy_rng"]))  # noqa: NPY002

    def save_model(self) -> bytes:
        """The model as SB3's ``save`` writes it (a zip; without the rollout buffer)."""
        data = io.BytesIO()
        self.model.save(data)
        return data.getvalue()
