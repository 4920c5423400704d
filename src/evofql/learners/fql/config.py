"""Every setting of a FQL training run, :class:`TrainConfig`.

Its three presets (``paper``, ``tuned``, ``evofql``) are built by
:func:`evofql.learners.fql.presets.preset_config`.

A run's ``config.json`` records the preset and every value of :class:`TrainConfig`;
:meth:`TrainConfig.from_dict` checks every value read back (its type, that it is finite and
within :data:`SETTING_RANGES` or :data:`MAX_MAGNITUDE`) and names the key of a bad one.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Literal

from evofql.control.evolution import EvolutionSettings
from evofql.control.fuzzy_q import FQLSettings
from evofql.environment.rewards import R0Settings, R1Settings
from evofql.environment.settings import EnvSettings
from evofql.learners.preset_names import PRESETS
from evofql.perception.pipeline import PerceptionSettings
from evofql.training.files import RunFileError
from evofql.training.run_dir import RunDir
from evofql.training.settings_loader import MAX_MAGNITUDE, settings_from_dict
from evofql.world.robot import NUM_ACTIONS, DriveSettings

ACTOR_UPDATES = ("sum", "replay", "lockstep")
"""The values of :attr:`TrainConfig.actor_updates`."""
SETTING_RANGES: dict[str, tuple[float, float]] = {
    "seed": (0, 2**63 - 1),
    "num_attempts": (1, 1_000_000),
    "time_limit_s": (1e-3, MAX_MAGNITUDE),
    "camera_fov_deg": (1.0, 179.0),
    "collision_distance_m": (0.0, 10.0),
    "safety_distance_m": (0.0, 10.0),
    "safety_ring_m": (0.0, 1.0),
    "perception.num_regions": (1, 8),
    "perception.bearing_sets": (0, 5),
    "perception.sonar_sets": (0, 3),
    "perception.num_iter": (1, 10_000),
    "perception.pyramid_levels": (1, 8),
    "perception.downsample": (1, 64),
    "evolution.parents": (1, 1000),
    "evolution.patience": (1, 1_000_000),
    "actors": (1, 64),
    "controller_actions": (3, 4),
    "drive.control_period_s": (1e-3, 10.0),
    "drive.a4_reverse_fraction": (0.0, 1.0),
}
"""Inclusive bounds of the settings that need tighter ones than :data:`MAX_MAGNITUDE` (a
``num_regions`` of 30 would mean 2**30 rules), by dotted key."""


@dataclass(frozen=True)
class TrainConfig(EnvSettings):
    """One training run: its environment (a scenario, a reward ...: :class:`EnvSettings`), a
    preset, a seed, a budget of attempts and the controller's settings."""

    preset: str = "tuned"
    """"paper", "tuned" or "evofql": which preset the run started from (recorded, see module)."""
    seed: int = 0
    """Root seed; the controller and the evolution draw from streams spawned from it."""
    num_attempts: int = 50
    """Number of attempts (episodes) in the run."""
    init_qtable: str | None = None
    """Q-table file to start from (transfer, Table V); None: every q = initial_q."""
    safety_distance_m: float | None = None
    """Section V's hybrid extension: when a central sonar reads below this distance, the
    robot runs the escape routine (a4) instead of the controller's action, and the
    controller neither acts nor learns on that step; None (the paper): off."""
    safety_ring_m: float | None = None
    """With the safety routine on, also watch the side and rear sonars: one below this
    distance turns the robot away from it (:mod:`evofql.learners.fql.safety`); None: the
    central sonars only (Section V). Written into ``config.json`` only when set."""
    controller_actions: int = NUM_ACTIONS
    """How many of Table I's actions the controller chooses from, in the table's order: 4
    (a1–a4, the paper) or 3 (a1–a3: a4, back then turn, is left to the safety routine, which
    must be on). Learning across layouts, tables of four actions came to pick a4 in many of
    their rules: R1 pays backing away from a wall ahead at every step (docs/navigator.md).
    The Q-table has this many columns. Written into ``config.json`` only when not 4."""
    fql: FQLSettings = field(default_factory=FQLSettings)
    evolution: EvolutionSettings = field(default_factory=EvolutionSettings)
    perception: PerceptionSettings = field(default_factory=PerceptionSettings)
    actors: int = 1
    """Robots driving attempts in parallel, each in a process of its own, for one shared
    Q-table (in rounds of ``actors`` attempts from the same table, or in lockstep:
    :attr:`actor_updates`); 1: one robot, the paper's loop. Written into ``config.json``
    only when not 1."""
    actor_updates: Literal["sum", "replay", "lockstep"] = "lockstep"
    """How the actors update the shared table: ``"lockstep"``
    (:mod:`evofql.learners.fql.lockstep`), every robot's steps chosen from and learned into
    the shared table as they come, in turns; or in rounds (:mod:`evofql.learners.fql.actors`),
    ``"sum"``, each actor's change of the table added to it, or ``"replay"``, each actor's
    steps learned from again, actor after actor, on the shared table. The default since
    ``results/actors-lockstep`` found lockstep not worse per attempt than one robot (both
    rounds were worse). Written into ``config.json`` with ``actors``, but for ``"sum"``: a
    config with ``actors`` and without it was written when ``"sum"`` was the default, and
    reads so."""

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.preset not in PRESETS:
            raise ValueError(f"preset must be one of {', '.join(PRESETS)}, got {self.preset!r}")
        if self.num_attempts < 1:
            raise ValueError(f"num_attempts must be >= 1, got {self.num_attempts}")
        if self.actor_updates not in ACTOR_UPDATES:
            raise ValueError(f"actor_updates must be one of {', '.join(ACTOR_UPDATES)}, got "
                             f"{self.actor_updates!r}")
        if self.safety_ring_m is not None and self.safety_distance_m is None:
            raise ValueError("safety_ring_m extends the safety routine: set "
                             "safety_distance_m too")
        if self.controller_actions not in (3, NUM_ACTIONS):
            raise ValueError(f"controller_actions must be 3 or {NUM_ACTIONS}, got "
                             f"{self.controller_actions!r}")
        if self.controller_actions < NUM_ACTIONS and self.safety_distance_m is None:
            raise ValueError("controller_actions 3 leaves a4 to the safety routine: set "
                             "safety_distance_m too")

    @property
    def qtable_shape(self) -> tuple[int, int]:
        """(rules, actions) of the run's Q-table: the perception's rules by
        :attr:`controller_actions`."""
        return self.perception.num_rules, self.controller_actions

    def to_dict(self) -> dict[str, Any]:
        """The settings as plain data (a run's ``config.json``); ``actors`` and
        ``controller_actions`` only when not 1 and 4, ``actor_updates`` only when not the
        default (with ``actors``: when not ``"sum"``, the default of the days before
        ``"lockstep"``), and ``safety_ring_m`` only when set, so that the config of a run
        without them is what it was before they existed."""
        document = super().to_dict()
        if self.controller_actions == NUM_ACTIONS:
            del document["controller_actions"]
        if self.actors == 1:
            del document["actors"]
        if self.actor_updates == ("lockstep" if self.actors == 1 else "sum"):
            del document["actor_updates"]  # the default; with actors, "sum" (its old form)
        if self.safety_ring_m is None:
            del document["safety_ring_m"]
        return document

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2, sort_keys=True)

    @classmethod
    def from_dict(cls, data: Any) -> TrainConfig:
        """The config that :meth:`to_dict` wrote; ``ValueError`` naming the key of any value
        of the wrong type, not finite, out of range, or unknown."""
        if isinstance(data, dict) and "actors" in data and "actor_updates" not in data:
            data = {**data, "actor_updates": "sum"}  # written when "sum" was the default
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
