"""The settings of the environment a run drives in, whatever its learner: the scenario (or the
layout families drawn from at every attempt), the reward, the simulator, the time limit, the
camera, d_l and the drive.

:class:`EnvSettings` is what a FQL run (:class:`~evofql.learners.fql.config.TrainConfig`), a
PPO run (:class:`~evofql.learners.ppo.config.PPOConfig`), the evaluation and the baselines
build their :class:`~evofql.environment.navigation_env.NavigationEnv` from
(:func:`make_env`); each learner's settings are an :class:`EnvSettings` with fields of its
own (a run's ``config.json`` keeps them all at its top level). The layout settings
(``layouts``, ``split``) are written into ``config.json`` only when ``layouts`` is set, how
to reach CoppeliaSim (``coppeliasim``) only with that backend, and the perception's bearing
sets (``perception.bearing_sets``, ``perception.bearing_span_deg``), stall mode
(``perception.stall_window_s``, ``perception.stall_margin_m``) and sonar sets
(``perception.sonar_sets``, ``perception.sonar_near_m``, ``perception.sonar_far_m``) only
when they are on
(:func:`without_unset_extensions`),
so that the config of a run from before them is the config of the same run now, and it
resumes (and a committed result still counts as the run of its plan).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Literal

from evofql.environment.navigation_env import NavigationEnv, check_layouts
from evofql.environment.rewards import COLLISION_DISTANCE_M, R0Settings, R1Settings, make_reward
from evofql.sim.backend import Backend
from evofql.sim.factory import CoppeliaSimSettings, make_backend
from evofql.world.layouts import SPLITS, generate_layout
from evofql.world.robot import CAMERA_FOV_DEG, DriveSettings
from evofql.world.scenario import Scenario, load_scenario

REWARDS = ("r0", "r1")
"""The rewards a run may learn from: R0 (the fixed reward of [31]) and R1 (Table II)."""


@dataclass(frozen=True)
class EnvSettings:
    """The environment of a run, whatever its learner: the base of every learner's settings
    (:class:`~evofql.learners.fql.config.TrainConfig`,
    :class:`~evofql.learners.ppo.config.PPOConfig`), which add their own fields."""

    scenario: str = "curve"
    """Built-in scenario name or path of a scenario file."""
    reward: str = "r1"
    """"r1" (Table II) or "r0" (the fixed reward of [31])."""
    backend: str = "mujoco"
    """"mujoco" or "coppeliasim"."""
    coppeliasim: CoppeliaSimSettings = field(default_factory=CoppeliaSimSettings)
    """How to reach CoppeliaSim, with backend "coppeliasim" (written into ``config.json``
    only then)."""
    time_limit_s: float | None = None
    """Simulated seconds before an attempt is truncated; None: the scenario's own."""
    camera_fov_deg: float = CAMERA_FOV_DEG
    """Field of view of the camera (the paper's 60°; Section V proposes a wider one)."""
    collision_distance_m: float = COLLISION_DISTANCE_M
    """d_l of Table II: a central sonar at or below it is a collision. The one owner of d_l:
    the env's collision test, R1's condition 1 and the failure modes all read it here."""
    r1: R1Settings = field(default_factory=R1Settings.tuned)
    r0: R0Settings = field(default_factory=R0Settings)
    drive: DriveSettings = field(default_factory=DriveSettings)
    layouts: str | None = None
    """Comma-separated layout families (corridor, rooms, pillars, maze) that each attempt's
    layout is drawn from, a new one every attempt (docs/layouts.md); None: every attempt in
    the scenario."""
    split: Literal["train", "validation", "test"] = "train"
    """The split of the layouts' seeds: train (learning), validation (choosing), test (the
    benchmark only)."""

    def __post_init__(self) -> None:
        if self.reward not in REWARDS:
            raise ValueError(f"reward must be one of {', '.join(REWARDS)}, got {self.reward!r}")
        if not self.collision_distance_m >= 0:
            raise ValueError(
                f"collision_distance_m must be >= 0, got {self.collision_distance_m}")
        if self.layouts is not None:
            check_layouts(self.layout_families, self.split)
        elif self.split != "train":
            raise ValueError(f"split: {self.split!r} goes with layouts (none are set)")

    def to_dict(self) -> dict[str, Any]:
        """The settings as plain data (a run's ``config.json``), without the layout settings
        when there are no layouts, nor the bearing sets' without them
        (:func:`without_unset_extensions`)."""
        return without_unset_extensions(dataclasses.asdict(self))

    def reward_settings(self) -> R0Settings | R1Settings:
        """The settings of the reward learnt from."""
        return self.r1 if self.reward == "r1" else self.r0

    @property
    def layout_families(self) -> tuple[str, ...]:
        """:attr:`layouts` as a tuple; () without layouts."""
        if self.layouts is None:
            return ()
        return tuple(family.strip() for family in self.layouts.split(","))

    @classmethod
    def of(cls, settings: EnvSettings) -> EnvSettings:
        """The environment alone of any learner's settings (its fields of this class)."""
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
                                      coppeliasim=settings.coppeliasim,
                                      camera_fov_deg=settings.camera_fov_deg)
    reward = make_reward(settings.reward, **dataclasses.asdict(settings.reward_settings()))
    return NavigationEnv(scenario, reward=reward, backend=backend, drive=settings.drive,
                         collision_distance_m=settings.collision_distance_m,
                         layouts=settings.layout_families, split=settings.split,
                         time_limit_s=settings.time_limit_s)


LAYOUT_FIELDS = ("layouts", "split")
"""The settings of layout runs, left out of a settings dict without layouts."""


PERCEPTION_EXTENSIONS = {"bearing_sets": ("bearing_sets", "bearing_span_deg"),
                         "stall_window_s": ("stall_window_s", "stall_margin_m"),
                         "sonar_sets": ("sonar_sets", "sonar_near_m", "sonar_far_m")}
"""The perception's settings of the goal in the state, by the one that switches them on:
left out of a settings dict where that one is off (0)."""
LATER_DEFAULTS = {("evolution", "score"): "closest", ("r1", "success_bonus"): 0.0,
                  ("r1", "approach_range_m"): None, ("r1", "progress_from"): "previous"}
"""Settings added after runs were committed, by (section, name): left out of a settings dict
where they hold this, their default, so those runs' configs stay what they were."""


def without_unset_extensions(settings: dict[str, Any]) -> dict[str, Any]:
    """``settings`` (a learner's ``to_dict()``) less :data:`LAYOUT_FIELDS` where ``layouts``
    is None, less ``coppeliasim`` where the backend is another, less each group of the
    perception's :data:`PERCEPTION_EXTENSIONS` that is off,
    and less each of :data:`LATER_DEFAULTS` at its default."""
    if settings.get("layouts") is None:
        settings = {k: v for k, v in settings.items() if k not in LAYOUT_FIELDS}
    if settings.get("backend") != "coppeliasim":
        settings = {k: v for k, v in settings.items() if k != "coppeliasim"}
    perception = settings.get("perception")
    if isinstance(perception, dict):
        off = {name for switch, names in PERCEPTION_EXTENSIONS.items()
               if not perception.get(switch) for name in names}
        settings = {**settings, "perception": {k: v for k, v in perception.items()
                                               if k not in off}}
    for (section, name), default in LATER_DEFAULTS.items():
        nested = settings.get(section)
        if isinstance(nested, dict) and nested.get(name, default) == default:
            settings = {**settings, section: {k: v for k, v in nested.items() if k != name}}
    return settings
