"""The ingredients of our navigator, the ``evofql`` preset: each one change of a
:class:`~evofql.learners.fql.config.TrainConfig`, applied to the ``paper`` preset.

Each ingredient is a setting the project already has; this module only names the value it
takes in the navigator, so that the preset and its ablation (:mod:`evofql.experiments.ablation`,
``evofql ablate``: each ingredient added to ``paper`` and removed from the whole combination)
are built from the same definitions:

- ``tuned-reward``: R1's d_max capped at the sonar range and its progress term × 500 (the
  ``tuned`` preset, docs/design.md, "Two presets");
- ``translational``: eq. (3) over the flow minus the robot's own rotational flow, so that
  a dense region is a near one (:mod:`evofql.perception.pipeline`: translational densities
  rank nearness about twice as well as total ones);
- ``regions-5``: n = 5 image regions, 32 rules (Section V proposes more regions);
- ``fov-90``: a 90° camera instead of 60° (Section V proposes a wider field of view), so
  that a wall beside the robot in a turn is seen;
- ``safety``: Section V's hybrid sonar safety routine at 0.3 m (a4 instead of the
  controller when a central sonar reads less, neither chosen nor learned by it), twice d_l;
- ``success-patience``: the evolution trigger counts a successful attempt as no decrease
  (:attr:`~evofql.control.evolution.EvolutionSettings.success_resets_patience`): the closest
  approach saturates at the success radius, and without it breeding keeps replacing
  tables that already succeed.

Which of them make up the preset (:data:`EVOFQL_INGREDIENTS`) was chosen by the ablation
(``results/ablation``, 5 seeds × 50 attempts on ``curve`` and ``s-curve``; the rule and the
figures in docs/navigator.md): every one but ``regions-5``.

The navigator for unseen layouts (``evofql ablate --study navigator``) is measured with
:data:`NAVIGATOR_INGREDIENTS`, applied to the ``evofql`` preset learning across the
generated layouts:

- ``bearing-3``: the target's bearing from the robot's odometry in 3 fuzzy sets, left /
  ahead / right, each Table I rule split by them (24 rules; ``perception.bearing_sets``);
- ``stall-mode``: the seek / follow mode of :mod:`evofql.perception.stall`, each rule split
  again (``perception.stall_window_s`` = :data:`STALL_WINDOW_S`): a memory of recent
  progress, so that what to do in a dead end has rules of its own, as Bug2 has a
  boundary-following mode;
- ``safety-ring``: the sonar safety routine watches the side and rear sonars too
  (``safety_ring_m`` = :data:`SAFETY_RING_M`, :mod:`evofql.learners.fql.safety`): learning
  across layouts, nearly every attempt ended with the body touching a wall that no central
  sonar saw;
- ``relative-score``: the evolution scores an attempt by its closest approach over its
  start's distance (``evolution.score = "relative"``), comparable between layouts of other
  sizes, where the paper's closest approach in metres is not;
- ``sonar-3``: the front sonars in the state, left / ahead / right near or far
  (``perception.sonar_sets``, :mod:`evofql.perception.sonar_sets`), each rule split by
  their 8 patterns;
- ``a1-a3``: the controller chooses among a1–a3 only, a4 is the safety routine's reflex
  (``controller_actions`` = 3);
- ``progress-closest``: R1's progress term from the attempt's closest approach
  (``r1.progress_from = "closest"``): only a new record is paid, a detour is not charged.

The first round of the screen (docs/navigator.md) ablated the first four; the second, on
them, ``sonar-3`` and ``a1-a3``; ``progress-closest`` came after (a pilot on the train
split): the third round ablates it on the second round's choice.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

from evofql.environment.rewards import R1Settings
from evofql.learners.fql.config import TrainConfig
from evofql.perception.sonar_sets import SONAR_GROUPS

WIDE_FOV_DEG = 90.0
"""The camera's field of view with ``fov-90`` (the paper's is 60°)."""
SAFETY_DISTANCE_M = 0.3
"""The central-sonar distance below which ``safety`` runs the escape routine (d_l = 0.14 m)."""
NUM_REGIONS = 5
"""n with ``regions-5`` (the paper's is 3)."""
BEARING_SETS = 3
"""The bearing sets of ``bearing-3``: left / ahead / right."""
STALL_WINDOW_S = 5.0
"""The seconds without a new closest distance after which ``stall-mode`` follows: 50 control
steps, about 1 m of driving at a1's speed, or a half turn on the spot; chosen before any run,
as a wall's length in the generated layouts, not measured."""
SONAR_GROUPS_LABEL = "left / ahead / right"
"""The groups of ``sonar-3`` (:data:`evofql.perception.sonar_sets.SONAR_GROUPS`)."""
SAFETY_RING_M = 0.15
"""The side and rear sonars' distance of ``safety-ring``: about 0.1 m of room beyond the body's
side (the side sonars sit 0.055 m inside it), chosen from the geometry, not tuned."""


@dataclass(frozen=True)
class Ingredient:
    """One change of a training configuration, by name."""

    name: str
    """Short name, used in run directories and the ablation table."""
    description: str
    """What it changes, in a few words."""
    apply: Callable[[TrainConfig], TrainConfig]
    """The configuration with the ingredient in it (a new one; the argument is unchanged)."""


def _replace_in(name: str, **values) -> Callable[[TrainConfig], TrainConfig]:
    """A change that replaces ``values`` in the config's nested settings ``name``."""
    def change(config: TrainConfig) -> TrainConfig:
        nested = dataclasses.replace(getattr(config, name), **values)
        return dataclasses.replace(config, **{name: nested})
    return change


def _replace(**values) -> Callable[[TrainConfig], TrainConfig]:
    """A change that replaces top-level ``values`` of the config."""
    return lambda config: dataclasses.replace(config, **values)


INGREDIENTS: tuple[Ingredient, ...] = (
    Ingredient("tuned-reward", "R1: d_max capped at 1 m, progress term x500",
               _replace(r1=R1Settings.tuned())),
    Ingredient("translational", "eq. (3) over the translational flow",
               _replace_in("perception", densities="translational")),
    Ingredient("regions-5", f"{NUM_REGIONS} image regions, {2**NUM_REGIONS} rules",
               _replace_in("perception", num_regions=NUM_REGIONS)),
    Ingredient("fov-90", f"camera field of view {WIDE_FOV_DEG:g} degrees",
               _replace(camera_fov_deg=WIDE_FOV_DEG)),
    Ingredient("safety", f"sonar safety routine below {SAFETY_DISTANCE_M:g} m",
               _replace(safety_distance_m=SAFETY_DISTANCE_M)),
    Ingredient("success-patience", "evolution counts a success as no decrease",
               _replace_in("evolution", success_resets_patience=True)),
)
"""Every ingredient the ablation of the ``evofql`` preset measures, in the order of its table."""

NAVIGATOR_INGREDIENTS: tuple[Ingredient, ...] = (
    Ingredient("bearing-3", f"the target's bearing in {BEARING_SETS} fuzzy sets, "
               f"{8 * BEARING_SETS} rules", _replace_in("perception", bearing_sets=BEARING_SETS)),
    Ingredient("stall-mode", f"seek / follow after {STALL_WINDOW_S:g} s without progress, "
               "rules x2", _replace_in("perception", stall_window_s=STALL_WINDOW_S)),
    Ingredient("safety-ring", f"safety routine also on the side and rear sonars below "
               f"{SAFETY_RING_M:g} m", _replace(safety_ring_m=SAFETY_RING_M)),
    Ingredient("relative-score", "evolution scores closest approach / start distance",
               _replace_in("evolution", score="relative")),
    Ingredient("sonar-3", f"the front sonars' {SONAR_GROUPS_LABEL} near / far sets, "
               "rules x8", _replace_in("perception", sonar_sets=len(SONAR_GROUPS))),
    Ingredient("a1-a3", "the controller chooses a1-a3, a4 is the safety routine's",
               _replace(controller_actions=3)),
    Ingredient("progress-closest", "R1's progress term from the attempt's closest approach",
               _replace_in("r1", progress_from="closest")),
)
"""Every ingredient the navigator's ablation measures, in the order of its table."""

EVOFQL_INGREDIENTS: tuple[str, ...] = ("tuned-reward", "translational", "fov-90", "safety",
                                        "success-patience")
"""The ingredients of the ``evofql`` preset: the ablation's ``drop-regions-5`` variant
(docs/navigator.md). Dropping ``fov-90``, ``tuned-reward`` or ``safety`` from the full
combination cost successes or first successes at p < 0.05 on a scenario; ``translational``
and ``success-patience`` had no significant effect but none against them; ``regions-5``'s
effects in the combination pointed different ways on the two scenarios, and without it the
combination was as good on every figure, with the paper's 3 regions and 8 rules."""


ALL_INGREDIENTS = INGREDIENTS + NAVIGATOR_INGREDIENTS
"""Every ingredient of either ablation, in the order they are applied."""


def ingredient(name: str) -> Ingredient:
    """The ingredient called ``name``."""
    for candidate in ALL_INGREDIENTS:
        if candidate.name == name:
            return candidate
    raise ValueError(f"unknown ingredient {name!r}; the ingredients are "
                     f"{', '.join(i.name for i in ALL_INGREDIENTS)}")


def with_ingredients(config: TrainConfig, names: tuple[str, ...] | list[str]) -> TrainConfig:
    """``config`` with the ingredients ``names`` applied, in :data:`ALL_INGREDIENTS` order."""
    unknown = set(names) - {i.name for i in ALL_INGREDIENTS}
    if unknown:
        raise ValueError(f"unknown ingredients {sorted(unknown)}; the ingredients are "
                         f"{', '.join(i.name for i in ALL_INGREDIENTS)}")
    for candidate in ALL_INGREDIENTS:
        if candidate.name in names:
            config = candidate.apply(config)
    return config
