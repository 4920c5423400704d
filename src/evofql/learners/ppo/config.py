"""Every setting of a PPO run: the environment's (as a FQL run's) and PPO's own.

PPO is the baseline a user would try instead of the paper's method (docs/ppo.md;
Section V proposes "the optical flow as input for ... policy optimization"). A run's
environment is built exactly as a FQL run's (:func:`evofql.learners.fql.run.make_env` of
:meth:`PPOConfig.env_config`): the same scenario, reward, preset (R1's settings), time limit,
camera and d_l. What differs is the learner: Stable-Baselines3's PPO on one of two
observations,

- ``"features"``: the region densities of eq. (3) and the four central sonars
  (:func:`evofql.environment.features.flow_feature_vector`), for an MLP policy; with
  ``perception.sonar_sets``, also the memberships in "near" of the front sonars' left /
  ahead / right groups that the FQL state gets (:mod:`evofql.perception.sonar_sets`);
- ``"features-goal"``: the same, then the goal vector from the robot's odometry, the
  target's bearing and distance (:func:`evofql.environment.features.goal_feature_vector`;
  what a PointNav agent's "GPS+compass" gives), for an MLP policy;
- ``"image"``: the camera frame, gray, downsampled to ``image_size``² pixels
  (:func:`evofql.environment.features.downsampled_gray`), for SB3's CNN policy (NatureCNN).

``config.json`` of a PPO run holds :meth:`PPOConfig.to_dict`, whose ``"learner"`` is
``"ppo"``; :func:`is_ppo_settings` tells the two kinds of run apart.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

from evofql.environment.settings import EnvSettings
from evofql.learners.fql.config import SETTING_RANGES, TrainConfig
from evofql.perception.pipeline import PerceptionSettings
from evofql.training.settings_loader import settings_from_dict

LEARNER = "ppo"
"""The ``"learner"`` of a PPO run's ``config.json``."""
OBSERVATIONS = ("features", "features-goal", "image")
PPO_SETTING_RANGES: dict[str, tuple[float, float]] = {**SETTING_RANGES,
                                                    "num_steps": (1, 10**12)}
"""A FQL run's bounds (:data:`~evofql.learners.fql.config.SETTING_RANGES`), and the step
budget's: 10× a navigator's experience is some millions of control steps."""
ENV_FIELDS = (*(f.name for f in dataclasses.fields(EnvSettings)), "preset", "seed",
              "num_attempts", "perception")
"""The fields shared with :class:`~evofql.learners.fql.config.TrainConfig` (their meaning is
the same there): the environment's, and the preset, seed, budget and perception."""


@dataclass(frozen=True)
class PPOSettings:
    """Stable-Baselines3 PPO's hyperparameters; SB3's defaults except ``n_steps``.

    ``n_steps`` is 512 instead of SB3's 2048 so that a budget of 50 attempts (a few
    thousand to some ten thousand steps) holds a useful number of updates; the rest are
    what a user who tries ``PPO("MlpPolicy", env)`` gets.
    """

    learning_rate: float = 3e-4
    """Adam's step size (SB3's default)."""
    n_steps: int = 512
    """Steps between updates (the rollout buffer's length; one env)."""
    batch_size: int = 64
    """Minibatch size of each gradient step."""
    n_epochs: int = 10
    """Passes over the rollout buffer per update."""
    gamma: float = 0.99
    """Discount factor of the returns."""
    gae_lambda: float = 0.95
    """λ of generalised advantage estimation."""
    clip_range: float = 0.2
    """Clipping of the probability ratio in PPO's surrogate objective."""
    ent_coef: float = 0.0
    """Weight of the entropy bonus in the loss."""
    vf_coef: float = 0.5
    """Weight of the value loss."""
    max_grad_norm: float = 0.5
    """Largest norm of the gradient (clipped beyond it)."""
    num_threads: int = 1
    """Torch threads (results are bit-for-bit reproducible for the same number)."""
    recurrent: bool = False
    """sb3-contrib's ``RecurrentPPO`` with an LSTM policy (``MlpLstmPolicy`` /
    ``CnnLstmPolicy``, its defaults: one layer of 256 cells for the actor and one for the
    critic) instead of PPO: a memory of the attempt so far, which the feed-forward policy
    lacks."""
    reward_scale: float = 1.0
    """Factor on every reward before PPO learns from it (not on the rewards recorded).
    R1's unit α is 1e-5 (Table II), so its returns are far below the value network's
    initial error; 1e5 puts them in units of α, as SB3's advice to normalise rewards would."""

    def __post_init__(self) -> None:
        if self.n_steps < 2 or self.batch_size < 2:
            raise ValueError(f"PPO's n_steps and batch_size must be >= 2, got "
                             f"{self.n_steps} and {self.batch_size}")
        if self.n_steps % self.batch_size:
            raise ValueError(f"PPO's n_steps ({self.n_steps}) must be a multiple of its "
                             f"batch_size ({self.batch_size})")
        if not self.reward_scale > 0:
            raise ValueError(f"PPO's reward_scale must be > 0, got {self.reward_scale}")
        if self.num_threads < 1:
            raise ValueError(f"PPO's num_threads must be >= 1, got {self.num_threads}")

    def model_kwargs(self) -> dict[str, Any]:
        """The keyword arguments of ``stable_baselines3.PPO`` or ``RecurrentPPO`` (all but
        ``num_threads``, ``reward_scale`` and ``recurrent``, which the agent applies)."""
        return {k: v for k, v in dataclasses.asdict(self).items()
                if k not in ("num_threads", "reward_scale", "recurrent")}


@dataclass(frozen=True)
class PPOConfig(EnvSettings):
    """One PPO training run: its environment (:class:`EnvSettings`, as a FQL run's) and PPO's
    own settings."""

    observation: str = "features"
    """One of :data:`OBSERVATIONS`."""
    image_size: int = 64
    """Side of the downsampled gray image of the ``"image"`` observation."""
    ppo: PPOSettings = field(default_factory=PPOSettings)
    preset: str = "tuned"
    seed: int = 0
    """Root seed: PPO's (torch, NumPy and the action space's) and the env's resets'."""
    num_attempts: int = 50
    num_steps: int | None = None
    """A budget of control steps beside the attempts': the run ends with the attempt in which
    its steps reach this many (that attempt finished, none cut short), or after
    ``num_attempts`` attempts, whichever comes first; None: the attempts alone. PPO on the
    same terms as a FQL run at N× its experience: N times the steps of the FQL run's
    ``attempts.csv``, ``num_attempts`` a cap above what they take. Written into
    ``config.json`` only when set."""
    perception: PerceptionSettings = field(default_factory=PerceptionSettings)
    """The flow perception of the ``"features"`` observation."""
    safety_distance_m: float | None = None
    """The sonar safety routine of a FQL run (:mod:`evofql.learners.fql.safety`), for PPO on
    the same terms: a central sonar below this distance runs the escape routine instead of
    the policy, and PPO neither chooses nor learns from that step (it is not put into the
    rollout buffer); None: off, whatever the preset's FQL routine (``--safety-distance`` sets
    it for ``--learner ppo``). Written into ``config.json`` only when set."""
    safety_ring_m: float | None = None
    """The routine's side and rear sonars too (FQL's ``safety_ring_m``); None: the central
    sonars only. Written into ``config.json`` only when set."""
    learner: str = LEARNER

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.safety_ring_m is not None and self.safety_distance_m is None:
            raise ValueError("safety_ring_m extends the safety routine: set "
                             "safety_distance_m too")
        if self.learner != LEARNER:
            raise ValueError(f"a PPO config's learner must be {LEARNER!r}, got {self.learner!r}")
        if self.observation not in OBSERVATIONS:
            raise ValueError(f"PPO's observation must be one of {', '.join(OBSERVATIONS)}, "
                             f"got {self.observation!r}")
        if self.num_steps is not None and self.num_steps < 1:
            raise ValueError(f"num_steps must be >= 1 or none, got {self.num_steps}")
        if self.image_size < 36:
            raise ValueError(f"PPO's image_size must be >= 36 (SB3's NatureCNN), "
                             f"got {self.image_size}")
        self.env_config()  # checks the preset and the budget as a FQL run's

    def to_dict(self) -> dict[str, Any]:
        """The settings as plain data (a run's ``config.json``); the safety routine's and
        the step budget only when set, so that a run without them has the config it had
        before PPO could have them."""
        document = super().to_dict()
        for name in ("safety_distance_m", "safety_ring_m", "num_steps"):
            if document[name] is None:
                del document[name]
        return document

    @property
    def learner_name(self) -> str:
        """The run's learner as tables name it: ``ppo-<observation>``, ``ppo-lstm-...`` for
        the recurrent policy."""
        return f"ppo-{'lstm-' if self.ppo.recurrent else ''}{self.observation}"

    @classmethod
    def from_train_config(cls, config: TrainConfig, **ppo_fields: Any) -> PPOConfig:
        """The PPO run of ``config``'s environment (its preset, reward, scenario, seed,
        budget ...), with ``ppo_fields`` (``observation``, ``image_size``, ``ppo``)."""
        return cls(**{name: getattr(config, name) for name in ENV_FIELDS}, **ppo_fields)

    def env_config(self) -> TrainConfig:
        """The :class:`TrainConfig` whose environment this run trains in."""
        return TrainConfig(**{name: getattr(self, name) for name in ENV_FIELDS})

    @classmethod
    def from_dict(cls, data: Any) -> PPOConfig:
        """The inverse of :meth:`to_dict` (e.g. a run's ``config.json``), read through the
        checked loader as :meth:`TrainConfig.from_dict`:
        :class:`~evofql.training.settings_loader.SettingsError` naming the key of a bad value."""
        return settings_from_dict(cls, data, "", ranges=PPO_SETTING_RANGES)


def is_ppo_settings(settings: dict[str, Any]) -> bool:
    """Whether a run's settings (``config.json`` less its provenance) are a PPO run's."""
    return settings.get("learner") == LEARNER


SHARED_WITH_A_RUN = (*(name for name in ENV_FIELDS if name != "num_attempts"),
                     "safety_distance_m", "safety_ring_m")
"""The settings a PPO run on the same terms as another run takes from it
(:func:`settings_shared_with`)."""


def settings_shared_with(settings: dict[str, Any]) -> dict[str, Any]:
    """The settings of a run (its ``config.json`` less its provenance; a FQL run's or a PPO
    run's) that a PPO run on the same terms takes: its environment (scenario or layouts and
    split, reward and its settings, camera, drive, d_l, time limit), its perception, preset
    and seed, and its safety routine where it has one. Not its budget: a PPO run's is
    counted in control steps (``num_steps``, a multiple of the run's), with its attempts a
    cap above what they take; nor the learner's own settings.

    Raises
    ------
    SettingsError
        ``settings`` are no run's (the key of the bad value named).
    """
    config = (PPOConfig.from_dict(settings) if is_ppo_settings(settings)
              else TrainConfig.from_dict(settings))
    document = config.to_dict()
    return {name: document[name] for name in SHARED_WITH_A_RUN
            if document.get(name) is not None}
