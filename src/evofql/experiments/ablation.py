"""The ablation that chooses the ``evofql`` preset: which training runs it needs, and where.

Design (docs/navigator.md): the base is the ``paper`` preset; the full combination is the
base with every ingredient of :data:`evofql.learners.fql.ingredients.INGREDIENTS`. Each
ingredient is measured twice, *added* to the base alone and *dropped* from the full
combination, so that an ingredient that helps only with (or only without) the others shows.
Variants, in the order of the table: ``base``, ``add-<ingredient>`` for each, ``full``,
``drop-<ingredient>`` for each; with k ingredients, 2k + 2 variants.

One run per scenario × variant × seed, of ``num_attempts`` attempts, in
``runs/<scenario>/<variant>/seed-NN``. Every run records preset ``paper`` (the base) and
every value it changes in its ``config.json``; the variant is its directory. Only the
``curve`` and ``s-curve`` scenarios are ablated: the maze judges the chosen preset and is
kept out of the choice, and so are scenario files the project has never seen.

The jobs are :class:`~evofql.experiments.jobs.Job` s, run by the executor of ``evofql
reproduce`` (:mod:`~evofql.experiments.executor`): finished runs are skipped, so rerunning
the same command resumes an ablation.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from evofql.experiments.jobs import Job
from evofql.learners.fql.ingredients import INGREDIENTS, with_ingredients
from evofql.learners.fql.presets import preset_config
from evofql.training.provenance import provenance

ABLATION_SCENARIOS = ("curve", "s-curve")
"""The scenarios the preset is chosen on (the maze judges it, and is not among them)."""
BASE_PRESET = "paper"
"""The preset every variant starts from."""
PLAN_FILE = "ablation.json"
"""The :class:`AblationSettings` of an ablation directory, beside its runs."""


def ingredient_names() -> tuple[str, ...]:
    """The names of every ingredient, in the order of their table."""
    return tuple(i.name for i in INGREDIENTS)


@dataclass(frozen=True)
class AblationSettings:
    """What ``evofql ablate`` runs; saved as ``ablation.json`` beside the runs."""

    scenarios: tuple[str, ...] = ABLATION_SCENARIOS
    num_seeds: int = 5
    num_attempts: int = 50
    """Attempts per run (the budget)."""
    time_limit_s: float | None = None
    """Simulated seconds per attempt; None: the scenario's."""
    ingredients: tuple[str, ...] | None = None
    """The ingredients ablated; None: every one."""

    def __post_init__(self) -> None:
        if min(self.num_seeds, self.num_attempts) < 1:
            raise ValueError("the ablation's numbers of seeds and attempts must be >= 1, got "
                             f"{self.num_seeds} and {self.num_attempts}")
        unknown = set(self.scenarios) - set(ABLATION_SCENARIOS)
        if unknown or not self.scenarios:
            raise ValueError(f"the ablation runs on {', '.join(ABLATION_SCENARIOS)} only, got "
                             f"{', '.join(self.scenarios) or 'none'}")
        if self.ingredients is not None:
            unknown = set(self.ingredients) - set(ingredient_names())
            if unknown or not self.ingredients:
                raise ValueError(f"unknown ingredients {sorted(unknown)}; the ingredients "
                                 f"are {', '.join(ingredient_names())}")

    @property
    def ablated(self) -> tuple[str, ...]:
        """The ingredients ablated, in table order."""
        chosen = ingredient_names() if self.ingredients is None else self.ingredients
        return tuple(name for name in ingredient_names() if name in chosen)

    def to_dict(self) -> dict[str, Any]:
        return {"scenarios": list(self.scenarios), "num_seeds": self.num_seeds,
                "num_attempts": self.num_attempts, "time_limit_s": self.time_limit_s,
                "ingredients": list(self.ablated)}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> AblationSettings:
        """The settings of an ``ablation.json`` document (``provenance`` is ignored)."""
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()
                      if k != "provenance"})


@dataclass(frozen=True)
class Variant:
    """One configuration of the ablation: the ingredients it has."""

    name: str
    """``base``, ``add-<ingredient>``, ``full`` or ``drop-<ingredient>``."""
    ingredients: tuple[str, ...]
    """The ingredients applied to the base, in table order."""
    ingredient: str | None = None
    """The ingredient added or dropped; None for ``base`` and ``full``."""


def variants(settings: AblationSettings) -> list[Variant]:
    """Every variant of ``settings``, in the order of the table."""
    ablated = settings.ablated
    added = [Variant(f"add-{name}", (name,), name) for name in ablated]
    dropped = [Variant(f"drop-{name}", tuple(n for n in ablated if n != name), name)
               for name in ablated]
    return [Variant("base", ()), *added, Variant("full", ablated), *dropped]


def run_key(scenario: str, variant: str, seed: int) -> str:
    """``runs/<scenario>/<variant>/seed-NN``."""
    return f"runs/{scenario}/{variant}/seed-{seed:02d}"


def variant_config(variant: Variant, scenario: str, seed: int,
                   settings: AblationSettings) -> dict[str, Any]:
    """The :meth:`~evofql.learners.fql.config.TrainConfig.to_dict` of one run of ``variant``."""
    base = preset_config(BASE_PRESET, scenario=scenario, seed=seed,
                         num_attempts=settings.num_attempts, time_limit_s=settings.time_limit_s)
    return with_ingredients(base, variant.ingredients).to_dict()


def plan_ablation(settings: AblationSettings, out_dir: Path) -> list[Job]:
    """Every run of the ablation, by scenario, then variant, then seed."""
    out_dir = Path(out_dir).resolve()
    jobs = []
    for scenario in settings.scenarios:
        for variant in variants(settings):
            for seed in range(settings.num_seeds):
                key = run_key(scenario, variant.name, seed)
                jobs.append(Job(key, variant_config(variant, scenario, seed, settings),
                                str(out_dir / key)))
    return jobs


def save_ablation_plan(settings: AblationSettings, out_dir: Path) -> None:
    """Write ``ablation.json`` with the provenance of this start; refuse a directory that
    holds an ablation of other settings, and leave one of the same settings as it is."""
    path = Path(out_dir) / PLAN_FILE
    if path.exists():
        saved = AblationSettings.from_dict(json.loads(path.read_text()))
        if replace(saved, ingredients=saved.ablated) != replace(settings,
                                                                 ingredients=settings.ablated):
            raise ValueError(f"{path}: the directory holds an ablation with other settings "
                             f"({saved.to_dict()}); use the same flags or another --out")
        return  # resumed: the plan keeps the provenance it was started with
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({**settings.to_dict(), "provenance": provenance()},
                               indent=2) + "\n")


def load_ablation_plan(out_dir: Path) -> AblationSettings:
    """The settings of the ablation in ``out_dir``."""
    path = Path(out_dir) / PLAN_FILE
    if not path.exists():
        raise FileNotFoundError(f"{path}: no ablation here (start one with evofql ablate "
                                f"--out {out_dir})")
    return AblationSettings.from_dict(json.loads(path.read_text()))
