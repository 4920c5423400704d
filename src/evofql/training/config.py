"""Every setting of a training run, and the three presets (DESIGN.md, "Two presets").

- ``paper``: Table II as written (d_max may be 999; the progress term α(pdt − dt)/dt),
  with our defaults only where the paper is silent (DESIGN.md, "What the paper leaves out").
- ``tuned`` (the default): the changes that were measured to make the method learn, each
  also a setting of its own: R1's d_max capped at the sonar range (1 m) and R1's progress
  term × 500 (``--d-max-cap``, ``--progress-gain``).
- ``evofql``: our navigator, ``paper`` with the ingredients of
  :data:`evofql.training.ingredients.EVOFQL_INGREDIENTS` (translational densities, 5
  regions, a 90° camera, the sonar safety routine, the success-aware evolution trigger and
  ``tuned``'s R1). PROVISIONAL until the ablation in results/ablation completes
  (docs/navigator.md, ``evofql ablate``): the choice is all of them, not yet measured.

A run's ``config.json`` records the preset and every value of :class:`TrainConfig`.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from typing import Any

from evofql.control.fql import FQLSettings
from evofql.evolution import EvolutionSettings
from evofql.perception.pipeline import PerceptionSettings
from evofql.rewards import COLLISION_DISTANCE_M, R0Settings, R1Settings
from evofql.robot import CAMERA_FOV_DEG, DriveSettings

PRESETS = ("paper", "tuned", "evofql")
REWARDS = ("r0", "r1")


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

    def reward_settings(self) -> R0Settings | R1Settings:
        return self.r1 if self.reward == "r1" else self.r0

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2, sort_keys=True)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TrainConfig:
        types = {"fql": FQLSettings, "r1": R1Settings, "r0": R0Settings,
                 "evolution": EvolutionSettings, "perception": PerceptionSettings,
                 "drive": DriveSettings}
        unknown = set(data) - {f.name for f in dataclasses.fields(cls)}
        if unknown:
            raise ValueError(f"unknown settings {sorted(unknown)}")
        values = {k: types[k](**v) if k in types else v for k, v in data.items()}
        return cls(**values)


def preset_config(preset: str, **overrides: Any) -> TrainConfig:
    """The :class:`TrainConfig` of ``preset`` with ``overrides`` (top-level fields, which
    replace the preset's own values of those fields)."""
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {', '.join(PRESETS)}, got {preset!r}")
    if preset == "tuned":
        base = TrainConfig(preset="tuned", r1=R1Settings.tuned())
    else:
        base = TrainConfig(preset="paper", r1=R1Settings.paper())
    if preset == "evofql":
        from evofql.training.ingredients import EVOFQL_INGREDIENTS, with_ingredients

        base = dataclasses.replace(with_ingredients(base, EVOFQL_INGREDIENTS), preset="evofql")
    return dataclasses.replace(base, **overrides)
