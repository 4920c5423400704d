"""Every setting of a training run, and the three presets (DESIGN.md, "Two presets").

- ``paper``: Table II as written (d_max may be 999; the progress term α(pdt − dt)/dt),
  with our defaults only where the paper is silent (DESIGN.md, "What the paper leaves out").
- ``tuned`` (the default): the changes that were measured to make the method learn, each
  also a setting of its own: R1's d_max capped at the sonar range (1 m) and R1's progress
  term × 500 (``--d-max-cap``, ``--progress-gain``).
- ``evofql``: our navigator, ``paper`` with the ingredients of
  :data:`evofql.training.ingredients.EVOFQL_INGREDIENTS` (translational densities, a 90°
  camera, the sonar safety routine, the success-aware evolution trigger and ``tuned``'s
  R1; the paper's 3 regions), chosen by the ablation in results/ablation
  (docs/navigator.md, ``evofql ablate``).

A run's ``config.json`` records the preset and every value of :class:`TrainConfig`;
:meth:`TrainConfig.from_dict` checks every value read back (its type, that it is finite and
within :data:`SETTING_RANGES` or :data:`MAX_MAGNITUDE`) and names the key of a bad one.
"""

from __future__ import annotations

import dataclasses
import json
import math
import types
import typing
from dataclasses import dataclass, field
from typing import Any

from evofql.control.fql import FQLSettings
from evofql.evolution import EvolutionSettings
from evofql.perception.pipeline import PerceptionSettings
from evofql.rewards import COLLISION_DISTANCE_M, R0Settings, R1Settings
from evofql.robot import CAMERA_FOV_DEG, DriveSettings

PRESETS = ("paper", "tuned", "evofql")
REWARDS = ("r0", "r1")
MAX_MAGNITUDE = 1e6
"""The largest size of a number setting read from a file, where no range says otherwise."""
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
    def from_dict(cls, data: Any) -> TrainConfig:
        """The config that :meth:`to_dict` wrote; ``ValueError`` naming the key of any value
        of the wrong type, not finite, out of range, or unknown."""
        return settings_from_dict(cls, data, "", _SECTIONS)


_SECTIONS = {"fql": FQLSettings, "r1": R1Settings, "r0": R0Settings,
             "evolution": EvolutionSettings, "perception": PerceptionSettings,
             "drive": DriveSettings}
"""The fields of :class:`TrainConfig` that are settings dataclasses of their own."""


def settings_from_dict(cls: type, data: Any, prefix: str = "",
                       sections: dict[str, type] | None = None) -> Any:
    """``cls(**data)`` for a settings dataclass, every value checked against ``cls``'s
    annotations (and :data:`SETTING_RANGES`) first; ``ValueError`` naming the key
    (``prefix`` + name) otherwise. ``sections`` maps fields that are settings of their own
    to their classes."""
    sections = sections or {}
    where = prefix.rstrip(".") or "settings"
    if not isinstance(data, dict):
        raise ValueError(f"{where}: expected a mapping, got {type(data).__name__}")
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(k if k.isprintable() else repr(k) for k in data if k not in names)
    if unknown:
        raise ValueError(f"{prefix}{unknown[0][:60]}: unknown setting")
    values = {}
    for name, value in data.items():
        key = f"{prefix}{name}"
        if name in sections:
            values[name] = settings_from_dict(sections[name], value, f"{key}.")
        else:
            values[name] = _checked_value(key, value, hints[name])
    try:
        return cls(**values)
    except ValueError as error:
        raise ValueError(f"{where}: {error}") from None


def _checked_value(key: str, value: Any, annotation: Any) -> Any:
    """``value`` if it fits ``annotation`` (and the key's range), ints as floats where
    floats are expected; else ``ValueError`` naming ``key``."""
    options = typing.get_args(annotation) if _is_union(annotation) else (annotation,)
    if value is None:
        if type(None) in options:
            return None
        raise ValueError(f"{key}: expected {_describe(options)}, got null")
    for option in options:
        if typing.get_origin(option) is typing.Literal:
            if isinstance(value, str) and value in typing.get_args(option):
                return value
        elif option is bool:
            if isinstance(value, bool):
                return value
        elif option is str:
            if isinstance(value, str):
                return value
        elif option is int:
            if isinstance(value, int) and not isinstance(value, bool):
                return _in_range(key, value)
        elif option is float and isinstance(value, int | float) and not isinstance(value, bool):
            if not (abs(value) <= 1e300 and math.isfinite(value)):  # a huge int: no float
                shown = repr(value) if len(repr(value)) <= 40 else repr(value)[:37] + "..."
                raise ValueError(f"{key}: must be a finite number, got {shown}")
            return _in_range(key, float(value))
    shown = repr(value) if len(repr(value)) <= 40 else repr(value)[:37] + "..."
    raise ValueError(f"{key}: expected {_describe(options)}, got {shown}")


def _in_range(key: str, value: int | float) -> int | float:
    low, high = SETTING_RANGES.get(key, (-MAX_MAGNITUDE, MAX_MAGNITUDE))
    if not low <= value <= high:
        shown = f"{value:.6g}" if isinstance(value, float) else (
            str(value) if len(str(value)) <= 20 else f"a number of {len(str(value))} digits")
        raise ValueError(f"{key}: must be from {low:g} to {high:g}, got {shown}")
    return value


def _is_union(annotation: Any) -> bool:
    return typing.get_origin(annotation) in (typing.Union, types.UnionType)


def _describe(options: tuple[Any, ...]) -> str:
    names = []
    for option in options:
        if typing.get_origin(option) is typing.Literal:
            names.append("one of " + ", ".join(map(str, typing.get_args(option))))
        elif option is type(None):
            names.append("null")
        else:
            names.append({bool: "true or false", int: "an integer", float: "a number",
                          str: "a string"}.get(option, str(option)))
    return " or ".join(names)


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
