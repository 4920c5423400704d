"""Every setting of a FQL training run, :class:`TrainConfig`.

Its three presets (``paper``, ``tuned``, ``evofql``) are built by
:func:`evofql.learners.fql.presets.preset_config`.

A run's ``config.json`` records the preset and every value of :class:`TrainConfig`;
:meth:`TrainConfig.from_dict` checks every value read back (its type, that it is finite and
within :data:`SETTING_RANGES` or :data:`MAX_MAGNITUDE`) and names the key of a bad one.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from typing import Any, Literal

from evofql.control.evolution import EvolutionSettings
from evofql.control.fuzzy_q import FQLSettings
from evofql.environment.rewards import COLLISION_DISTANCE_M, R0Settings, R1Settings
from evofql.environment.settings import EnvSettings, without_unset_layouts
from evofql.learners.preset_names import PRESETS
from evofql.perception.pipeline import PerceptionSettings
from evofql.training.files import RunFileError
from evofql.training.run_dir import RunDir
from evofql.training.settings_loader import MAX_MAGNITUDE, settings_from_dict
from evofql.world.robot import CAMERA_FOV_DEG, DriveSettings

REWARDS = ("r0", "r1")
SETTING_RANGES: dict[str, tuple[float, float]] = {
    "seed": (0, 2**63 - 1),
    "num_attempts": (1, 1_000_000),
    "time_limit_s": (1e-3, MAX_MAGNITUDE),
    "camera_fov_deg": (1.0, 179.0),
    "collision_distance_m": (0.0, 10.0),
    "safety_distance_m": (0.0, 10.0),
    "perception.num_regions": (1, 8),
    "perception.num_iter": (1, 10_000),
    "perception.pyramid_levels": (1, 8),
    "perception.downsample": (1, 64),
    "evolution.parents": (1, 1000),
    "evolution.patience": (1, 1_000_000),
    "drive.control_period_s": (1e-3, 10.0),
    "drive.a4_reverse_fraction": (0.0, 1.0),
}
"""Inclusive bounds of the settings that need tighter ones than :data:`MAX_MAGNITUDE` (a
``num_regions`` of 30 would mean 2**30 rules), by dotted key."""


@dataclass(frozen=True)
class TrainConfig:
    """One training run: a scenario, a reward, a preset, a seed and a budget of attempts."""

    scenario: str = "curve"
    """Built-in scenario name or path of a scenario file."""
    reward: str = "r1"
    """"r1" (Table II) or "r0" (the fixed reward of [31])."""
    preset: str = "tuned"
    """"paper", "tuned" or "evofql": which preset the run started from (recorded, see module)."""
    seed: int = 0
    """Root seed; the controller and the evolution draw from streams spawned from it."""
    num_attempts: int = 50
    """Number of attempts (episodes) in the run."""
    init_qtable: str | None = None
    """Q-table file to start from (transfer, Table V); None: every q = initial_q."""
    backend: str = "mujoco"
    """"mujoco" or "coppeliasim"."""
    time_limit_s: float | None = None
    """Simulated seconds before an attempt is truncated; None: the scenario's own."""
    camera_fov_deg: float = CAMERA_FOV_DEG
    """Field of view of the camera (the paper's 60°; Section V proposes a wider one)."""
    collision_distance_m: float = COLLISION_DISTANCE_M
    """d_l of Table II: a central sonar at or below it is a collision. The one owner of d_l:
    the env's collision test, R1's condition 1 and the failure modes all read it here."""
    safety_distance_m: float | None = None
    """Section V's hybrid extension: when a central sonar reads below this distance, the
    robot runs the escape routine (a4) instead of the controller's action, and the
    controller neither acts nor learns on that step; None (the paper): off."""
    fql: FQLSettings = field(default_factory=FQLSettings)
    r1: R1Settings = field(default_factory=R1Settings.tuned)
    r0: R0Settings = field(default_factory=R0Settings)
    evolution: EvolutionSettings = field(default_factory=EvolutionSettings)
    perception: PerceptionSettings = field(default_factory=PerceptionSettings)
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
        if self.preset not in PRESETS:
            raise ValueError(f"preset must be one of {', '.join(PRESETS)}, got {self.preset!r}")
        if self.num_attempts < 1:
            raise ValueError(f"num_attempts must be >= 1, got {self.num_attempts}")
        if not self.collision_distance_m >= 0:
            raise ValueError(
                f"collision_distance_m must be >= 0, got {self.collision_distance_m}")
        EnvSettings.of(self)  # checks the layouts

    def reward_settings(self) -> R0Settings | R1Settings:
        return self.r1 if self.reward == "r1" else self.r0

    def to_dict(self) -> dict[str, Any]:
        """The settings as plain data (``config.json``), without the layout settings when
        there are no layouts (:func:`~evofql.environment.settings.without_unset_layouts`)."""
        return without_unset_layouts(dataclasses.asdict(self))

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2, sort_keys=True)

    @classmethod
    def from_dict(cls, data: Any) -> TrainConfig:
        """The config that :meth:`to_dict` wrote; ``ValueError`` naming the key of any value
        of the wrong type, not finite, out of range, or unknown."""
        return settings_from_dict(cls, data, "", _SECTIONS, SETTING_RANGES)


_SECTIONS = {"fql": FQLSettings, "r1": R1Settings, "r0": R0Settings,
             "evolution": EvolutionSettings, "perception": PerceptionSettings,
             "drive": DriveSettings}
"""The fields of :class:`TrainConfig` that are settings dataclasses of their own."""


def read_train_config(run_dir: RunDir) -> TrainConfig | None:
    """The :class:`TrainConfig` of the FQL run in ``run_dir``, None if it has no config;
    :class:`~evofql.training.files.RunFileError` naming the file and the key of a bad
    setting."""
    settings = run_dir.read_settings()
    if settings is None:
        return None
    try:
        return TrainConfig.from_dict(settings)
    except ValueError as error:
        raise RunFileError(f"{run_dir.file(RunDir.CONFIG)}: {error}") from None
