"""The settings of the environment a run drives in, whatever its learner: the scenario, the
reward, the simulator, the time limit, the camera, d_l and the drive.

:class:`EnvSettings` is what a FQL run (:class:`~evofql.learners.fql.config.TrainConfig`), a
PPO run (:class:`~evofql.learners.ppo.config.PPOConfig`), the evaluation and the baselines
build their :class:`~evofql.environment.navigation_env.NavigationEnv` from
(:func:`make_env`); each learner's settings hold these fields under the same names (a run's
``config.json`` keeps them at its top level) and give them with ``env_settings()``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from evofql.environment.navigation_env import NavigationEnv
from evofql.environment.rewards import COLLISION_DISTANCE_M, R0Settings, R1Settings, make_reward
from evofql.sim.backend import Backend
from evofql.sim.factory import make_backend
from evofql.world.robot import CAMERA_FOV_DEG, DriveSettings
from evofql.world.scenario import Scenario, load_scenario


@dataclass(frozen=True)
class EnvSettings:
    """The environment of a run (the meaning of each field: the learners' settings)."""

    scenario: str = "curve"
    """Built-in scenario name or path of a scenario file."""
    reward: str = "r1"
    """"r1" (Table II) or "r0" (the fixed reward of [31])."""
    backend: str = "mujoco"
    """"mujoco" or "coppeliasim"."""
    time_limit_s: float | None = None
    """Simulated seconds before an attempt is truncated; None: the scenario's own."""
    camera_fov_deg: float = CAMERA_FOV_DEG
    """Field of view of the camera (the paper's 60°)."""
    collision_distance_m: float = COLLISION_DISTANCE_M
    """d_l of Table II: a central sonar at or below it is a collision."""
    r1: R1Settings = field(default_factory=R1Settings.tuned)
    r0: R0Settings = field(default_factory=R0Settings)
    drive: DriveSettings = field(default_factory=DriveSettings)

    @classmethod
    def of(cls, settings) -> EnvSettings:
        """The environment fields of any learner's settings (the fields of this class that
        ``settings`` has under the same names)."""
        return cls(**{f.name: getattr(settings, f.name) for f in dataclasses.fields(cls)})

    def load_scenario(self) -> Scenario:
        """The scenario, with its time limit replaced where :attr:`time_limit_s` sets one."""
        scenario = load_scenario(self.scenario)
        if self.time_limit_s is not None:
            scenario = dataclasses.replace(scenario, time_limit_s=self.time_limit_s)
        return scenario


def make_env(settings: EnvSettings, backend: Backend | None = None, *,
             scenario: Scenario | None = None) -> NavigationEnv:
    """The environment of ``settings``: its scenario (or ``scenario``), reward, d_l, drive and
    camera, on ``backend`` or a new one of :attr:`EnvSettings.backend`."""
    scenario = scenario or settings.load_scenario()
    backend = backend or make_backend(settings.backend, scenario,
                                      camera_fov_deg=settings.camera_fov_deg)
    reward_settings = settings.r1 if settings.reward == "r1" else settings.r0
    reward = make_reward(settings.reward, **dataclasses.asdict(reward_settings))
    return NavigationEnv(scenario, reward=reward, backend=backend, drive=settings.drive,
                         collision_distance_m=settings.collision_distance_m)
