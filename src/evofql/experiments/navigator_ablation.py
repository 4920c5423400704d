"""The ablation that chooses the navigator for unseen layouts: which runs it trains, where,
and the validation that judges them (``evofql ablate --study navigator``).

Design (docs/navigator.md, "The navigator's ablation"): the base is the ``evofql`` preset
learning across the generated layouts, every attempt in a new layout of the train split
(:mod:`evofql.world.layouts`, every family), with the plan's ``base_ingredients`` (the
second round's: the first round's full combination); the full combination is the base with
every ablated ingredient of
:data:`~evofql.learners.fql.ingredients.NAVIGATOR_INGREDIENTS`. Variants, in
the order of the table: ``base``, ``full``, ``drop-<ingredient>`` for each (none when one
ingredient is ablated: ``full`` against ``base`` is then the whole comparison). One run per
variant × seed, of ``num_attempts`` attempts, in ``runs/layouts/<variant>/seed-NN``; the
runs of one seed draw the same layouts and starts (the env's stream does not depend on the
controller), so the variants are compared paired by seed.

Each finished run is then judged frozen (ε = 0, no learning) on the validation suite: the
first ``validation_per_family`` layouts of every family of the validation split, each driven
``validation_episodes`` times from the starts of the benchmark's seed 0, the same for every
run (:func:`~evofql.experiments.benchmark_plan.layout_seed`). Its cells are benchmark cells
(:func:`~evofql.experiments.benchmark_run.run_cell`), in
``validation/<variant>/seed-NN/<layout>/``. The test split takes no part: it judges the
chosen navigator once, on fresh seeds.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from evofql.experiments.benchmark_plan import (
    BenchmarkLayout,
    BenchmarkPlan,
    Subject,
    directory_name,
    run_subject,
)
from evofql.experiments.benchmark_run import Cell
from evofql.experiments.jobs import Job, is_finished
from evofql.learners.fql.ingredients import NAVIGATOR_INGREDIENTS, with_ingredients
from evofql.learners.fql.presets import preset_config
from evofql.training.provenance import provenance
from evofql.world.layouts import FAMILIES, layout_name, suite_layouts

BASE_PRESET = "evofql"
"""The preset every variant starts from."""
PLAN_FILE = "navigator-ablation.json"
"""The :class:`NavigatorAblationSettings` of a navigator ablation, beside its runs."""
LAYOUTS = "layouts"
"""The group of the runs' directories: they learn across the layouts, not in a scenario."""
VALIDATION = "validation"
"""The directory of the runs' validation cells, and the split they drive."""


def ingredient_names() -> tuple[str, ...]:
    """The names of the navigator's ingredients, in the order of their table."""
    return tuple(i.name for i in NAVIGATOR_INGREDIENTS)


@dataclass(frozen=True)
class NavigatorAblationSettings:
    """What ``evofql ablate --study navigator`` runs; saved as :data:`PLAN_FILE`."""

    num_seeds: int = 5
    first_seed: int = 11
    """The second round's: seed 0's runs on the train split were the first pilots, seeds 1
    and 2 the first round's and the second round's pilots (docs/navigator.md); the first
    round (:data:`ROUND_1`) started at 1."""
    num_attempts: int = 300
    """Attempts per run (the budget), each in a new layout of the train split."""
    ingredients: tuple[str, ...] | None = ("sonar-3", "a1-a3")
    """The ingredients ablated; None: every one."""
    base_ingredients: tuple[str, ...] = ("bearing-3", "stall-mode", "safety-ring",
                                         "relative-score")
    """Ingredients every variant has, ``base`` included: not ablated. The second round's:
    the first round's ``full``."""
    validation_per_family: int = 10
    """Layouts of each family in the validation suite."""
    validation_episodes: int = 2
    """Episodes per run and validation layout."""
    time_limit_s: float | None = None
    """Simulated seconds per training attempt and validation episode; None: each layout's own
    (120 s for a generated one). For smoke tests: a shorter limit changes what is measured."""
    only_variants: tuple[str, ...] | None = None
    """The variants run, by name (``base`` and ``full`` among them); None: every one. The
    confirmation's plan: ``base`` and ``full`` alone, no ``drop-``; such a plan compares but
    does not choose."""

    def __post_init__(self) -> None:
        if min(self.num_seeds, self.num_attempts, self.validation_per_family,
               self.validation_episodes) < 1 or self.first_seed < 0:
            raise ValueError("the navigator ablation's seeds, attempts, validation layouts and "
                             "episodes must be >= 1 and its first seed >= 0, got "
                             f"{self.num_seeds}, {self.num_attempts}, "
                             f"{self.validation_per_family}, {self.validation_episodes} and "
                             f"{self.first_seed}")
        for names in (self.ingredients or (), self.base_ingredients):
            unknown = set(names) - set(ingredient_names())
            if unknown:
                raise ValueError(f"unknown ingredients {sorted(unknown)}; the navigator's "
                                 f"ingredients are {', '.join(ingredient_names())}")
        if self.ingredients is not None and not self.ablated:
            raise ValueError("the navigator ablation needs an ingredient to ablate that "
                             "is not a base ingredient")
        both = sorted(set(self.ablated) & set(self.base_ingredients))
        if both:
            raise ValueError(f"ingredients {both} are both ablated and in the base")
        suite_layouts(VALIDATION, self.validation_per_family)  # a one-line error: too many
        if self.only_variants is not None:
            every = [v.name for v in variants(replace(self, only_variants=None))]
            unknown = sorted(set(self.only_variants) - set(every))
            if unknown or not {"base", "full"} <= set(self.only_variants):
                raise ValueError(f"the variants run must be among {', '.join(every)} and "
                                 f"include base and full, got {', '.join(self.only_variants)}")
        if self.time_limit_s is not None and not self.time_limit_s > 0:
            raise ValueError(f"the time limit must be > 0 s, got {self.time_limit_s}")

    @property
    def ablated(self) -> tuple[str, ...]:
        """The ingredients ablated, in table order."""
        if self.ingredients is None:
            return tuple(n for n in ingredient_names() if n not in self.base_ingredients)
        return tuple(name for name in ingredient_names() if name in self.ingredients)

    @property
    def chooses(self) -> bool:
        """Whether the plan's decision rule applies: every variant is run (a screen), not a
        chosen few (a confirmation)."""
        return self.only_variants is None

    @property
    def seeds(self) -> range:
        return range(self.first_seed, self.first_seed + self.num_seeds)

    @property
    def scenarios(self) -> tuple[str, ...]:
        """No scenario files (the runs learn in generated layouts): what an export copies."""
        return ()

    def to_dict(self) -> dict[str, Any]:
        document = {**dataclasses.asdict(self), "ingredients": list(self.ablated),
                    "base_ingredients": list(self.base_ingredients)}
        if not self.base_ingredients:
            del document["base_ingredients"]  # the first round's plan, as it was written
        if self.only_variants is None:
            del document["only_variants"]  # the plans written before the setting, as they were
        else:
            document["only_variants"] = list(self.only_variants)
        return document

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> NavigatorAblationSettings:
        """The settings of a :data:`PLAN_FILE` document (``provenance`` is ignored); one
        without ``base_ingredients`` (the first round's) has none."""
        values = {k: tuple(v) if isinstance(v, list) else v for k, v in data.items()
                  if k != "provenance"}
        return cls(**{"base_ingredients": (), **values})


ROUND_1 = NavigatorAblationSettings(first_seed=1, ingredients=(
    "bearing-3", "stall-mode", "safety-ring", "relative-score"), base_ingredients=())
"""The first round of the screen (commit c4278b7, docs/navigator.md): stopped after 9 of its
30 runs for the second, whose ``base`` is its ``full``."""


@dataclass(frozen=True)
class NavigatorVariant:
    """One configuration of the navigator's ablation: the ingredients it has."""

    name: str
    """``base``, ``full`` or ``drop-<ingredient>``."""
    ingredients: tuple[str, ...]
    dropped: str | None = None
    """The ingredient ``drop-<ingredient>`` drops; None for ``base`` and ``full``."""


def variants(settings: NavigatorAblationSettings) -> list[NavigatorVariant]:
    """Every variant ``settings`` runs, in the order of the table (those of its
    ``only_variants``, where it names them). With one ablated ingredient there is no
    ``drop-`` variant: it would be ``base`` run again."""
    ablated = settings.ablated
    dropped = [NavigatorVariant(f"drop-{name}", tuple(n for n in ablated if n != name), name)
               for name in ablated] if len(ablated) > 1 else []
    every = [NavigatorVariant("base", ()), NavigatorVariant("full", ablated), *dropped]
    return [v for v in every
            if settings.only_variants is None or v.name in settings.only_variants]


@dataclass(frozen=True)
class NavigatorRun:
    """One run of the plan, with its typed place: variant and seed."""

    variant: NavigatorVariant
    seed: int
    job: Job

    @property
    def validation_key(self) -> str:
        """``validation/<variant>/seed-NN``: its validation cells in the experiment."""
        return f"{VALIDATION}/{self.variant.name}/seed-{self.seed:02d}"


def run_key(variant: str, seed: int) -> str:
    """``runs/layouts/<variant>/seed-NN``."""
    return f"runs/{LAYOUTS}/{variant}/seed-{seed:02d}"


def variant_config(variant: NavigatorVariant, seed: int,
                   settings: NavigatorAblationSettings) -> dict[str, Any]:
    """The :meth:`~evofql.learners.fql.config.TrainConfig.to_dict` of one run of ``variant``."""
    base = preset_config(BASE_PRESET, layouts=",".join(FAMILIES), split="train", seed=seed,
                         num_attempts=settings.num_attempts, time_limit_s=settings.time_limit_s)
    return with_ingredients(base, (*settings.base_ingredients, *variant.ingredients)).to_dict()


def plan_runs(settings: NavigatorAblationSettings, out_dir: Path) -> list[NavigatorRun]:
    """Every run of the ablation, seed-major (a stopped ablation has whole seeds), then by
    variant."""
    out_dir = Path(out_dir).resolve()
    runs = []
    for seed in settings.seeds:
        for variant in variants(settings):
            key = run_key(variant.name, seed)
            runs.append(NavigatorRun(variant, seed, Job(
                key, variant_config(variant, seed, settings), str(out_dir / key))))
    return runs


def plan_navigator_ablation(settings: NavigatorAblationSettings, out_dir: Path) -> list[Job]:
    """The training jobs of :func:`plan_runs`, in its order."""
    return [run.job for run in plan_runs(settings, out_dir)]


def validation_layouts(settings: NavigatorAblationSettings) -> list[BenchmarkLayout]:
    """The validation suite: the first layouts of every family of the validation split."""
    return [BenchmarkLayout(layout_name(family, seed), family, family, seed)
            for family, seed in suite_layouts(VALIDATION, settings.validation_per_family)]


def validation_subject(run: NavigatorRun, attempt: int | None = None) -> Subject:
    """The finished ``run`` as a benchmark subject, labelled by its variant and seed (the
    variants of one seed share a config's label); with ``attempt``, the table it began that
    attempt with (:func:`~evofql.experiments.benchmark_plan.run_subject`)."""
    subject = run_subject(Path(run.job.run_dir), attempt)
    label = f"{run.variant.name}, seed {run.seed}"
    if attempt is not None:
        label += f", before attempt {attempt}"
    return replace(subject, label=label, name=directory_name(label))


def ablation_subjects(out_dir: Path, attempts: tuple[int, ...] = ()) -> list[Subject]:
    """Every finished run of the navigator ablation in ``out_dir`` as a benchmark subject
    (:func:`validation_subject`; one per attempt of ``attempts`` where given), in the plan's
    order: what ``evofql benchmark --ablation DIR`` drives, e.g. a confirmation's runs on
    the test suite."""
    runs = [run for run in plan_runs(load_navigator_plan(out_dir), out_dir)
            if is_finished(run.job)]
    if not runs:
        raise ValueError(f"{out_dir}: no finished run of its navigator ablation yet")
    return [validation_subject(run, attempt) for run in runs
            for attempt in (attempts or (None,))]


def validation_plan(settings: NavigatorAblationSettings,
                    subjects: tuple[Subject, ...]) -> BenchmarkPlan:
    """The benchmark settings every validation cell is driven with (the starts of seed 0)."""
    return BenchmarkPlan(subjects=subjects, suite=VALIDATION,
                         per_family=settings.validation_per_family,
                         num_episodes=settings.validation_episodes,
                         time_limit_s=settings.time_limit_s)


def validation_cells(settings: NavigatorAblationSettings, run: NavigatorRun,
                     out_dir: Path) -> list[Cell]:
    """The validation cells of the finished ``run`` in the experiment ``out_dir``."""
    subject = validation_subject(run)
    root = Path(out_dir) / run.validation_key
    return [Cell(subject, layout, root / layout.name) for layout in validation_layouts(settings)]


def save_navigator_plan(settings: NavigatorAblationSettings, out_dir: Path) -> None:
    """Write :data:`PLAN_FILE` with the provenance of this start; refuse a directory that
    holds one of other settings, and leave one of the same settings as it is."""
    path = Path(out_dir) / PLAN_FILE
    if path.exists():
        saved = load_navigator_plan(out_dir)
        if replace(saved, ingredients=saved.ablated) != replace(settings,
                                                                 ingredients=settings.ablated):
            raise ValueError(f"{path}: the directory holds a navigator ablation with other "
                             f"settings ({saved.to_dict()}); use the same flags or another "
                             "--out")
        return  # resumed: the plan keeps the provenance it was started with
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({**settings.to_dict(), "provenance": provenance()},
                               indent=2) + "\n")


def load_navigator_plan(out_dir: Path) -> NavigatorAblationSettings:
    """The settings of the navigator ablation in ``out_dir``."""
    path = Path(out_dir) / PLAN_FILE
    if not path.exists():
        raise FileNotFoundError(f"{path}: no navigator ablation here (start one with evofql "
                                f"ablate --study navigator --out {out_dir})")
    return NavigatorAblationSettings.from_dict(json.loads(path.read_text()))
