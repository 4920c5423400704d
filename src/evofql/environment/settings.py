"""The settings of the environment a run drives in, whatever its learner: the scenario (or the
layout families drawn from at every attempt), the reward, the simulator, the time limit, the
camera, d_l and the drive.

:class:`EnvSettings` is what a FQL run (:class:`~evofql.learners.fql.config.TrainConfig`), a
PPO run (:class:`~evofql.learners.ppo.config.PPOConfig`), the evaluation and the baselines
build their :class:`~evofql.environment.navigation_env.NavigationEnv` from
(:func:`make_env`); each learner's settings hold these fields under the same names (a run's
``config.json`` keeps them at its top level) and give them with ``env_settings()``. The
layout settings (``layouts``, ``split``) are written into ``config.json`` only when
``layouts`` is set (:func:`without_unset_layouts`), so that the config of a run from before
layouts is the config of the same run now, and it resumes.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Literal

from evofql.environment.navigation_env import NavigationEnv, check_layouts
from evofql.environment.rewards import COLLISION_DISTANCE_M, R0Settings, R1Settings, make_reward
from evofql.sim.backend import Backend
from evofql.sim.factory import make_backend
from evofql.world.layouts import SPLITS, generate_layout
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
    layouts: str | None = None
    """Comma-separated layout families (corridor, rooms, pillars, maze) that each attempt's
    layout is drawn from (a new one every attempt); None: every attempt in the scenario."""
    split: Literal["train", "validation", "test"] = "train"
    """The split of seeds the layouts are drawn from: train, validation or test."""

    def __post_init__(self) -> None:
        if self.layouts is not None:
            check_layouts(self.layout_families, self.split)
        elif self.split != "train":
            raise ValueError(f"split: {self.split!r} goes with layouts (none are set)")

    @property
    def layout_families(self) -> tuple[str, ...]:
        """:attr:`layouts` as a tuple; () without layouts."""
        if self.layouts is None:
            return ()
        return tuple(family.strip() for family in self.layouts.split(","))

    @classmethod
    def of(cls, settings) -> EnvSettings:
        """The environment fields of any learner's settings (the fields of this class that
        ``settings`` has under the same names)."""
        return cls(**{f.name: getattr(settings, f.name) for f in dataclasses.fields(cls)})

    def load_scenario(self) -> Scenario:
        """The scenario, with its time limit replaced where :attr:`time_limit_s` sets one;
        with layouts, the layout the environment is built in before its first draw."""
        if self.layouts is not None:
            scenario = generate_layout(self.layout_families[0], SPLITS[self.split].start)
        else:
            scenario = load_scenario(self.scenario)
        return self.with_time_limit(scenario)

    def with_time_limit(self, scenario: Scenario) -> Scenario:
        """``scenario`` with the time limit of :attr:`time_limit_s` where it sets one."""
        if self.time_limit_s is None:
            return scenario
        return dataclasses.replace(scenario, time_limit_s=self.time_limit_s)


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
                         collision_distance_m=settings.collision_distance_m,
                         layouts=settings.layout_families, split=settings.split,
                         time_limit_s=settings.time_limit_s)


LAYOUT_FIELDS = ("layouts", "split")
"""The settings of layout runs, left out of a settings dict without layouts."""


def without_unset_layouts(settings: dict[str, Any]) -> dict[str, Any]:
    """``settings`` (a learner's ``to_dict()``) less :data:`LAYOUT_FIELDS` where ``layouts``
    is None."""
    if settings.get("layouts") is not None:
        return settings
    return {k: v for k, v in settings.items() if k not in LAYOUT_FIELDS}
