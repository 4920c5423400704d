"""The figures and the decision of the navigator's ablation (``evofql ablate --study
navigator``), from its runs' validation cells.

Per run whose every validation cell is done (:func:`run_validation`): its frozen success
rate over the validation suite's episodes, per family and overall, and its SPL
(:func:`~evofql.analysis.benchmark.benchmark_cell`). Per pair of variants, paired by seed
(:func:`paired_comparison`): the mean over the seeds both have of the difference in
validation success, and the exact two-sided sign-flip permutation test of it (every one of
the 2ⁿ sign assignments of the n seeds' differences; with 5 seeds the smallest p it can give
is 2/32 = 0.0625, so the screen decides on estimates, below), Holm-adjusted over the
comparisons of the table.

The decision rule (docs/navigator.md, "The navigator's ablation", written before the runs):
:func:`chosen_variant` takes the variant of the highest mean validation success over the
seeds; a variant with fewer ingredients is preferred to it when its mean is within
:data:`SIMPLER_WITHIN` of the highest (a smaller controller for a difference of about two
validation episodes in 80); SPL breaks a tie. It chooses among the variants that were run
(``base``, ``full``, ``drop-<ingredient>``) only, and only when every planned run has its
validation.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evofql.analysis.benchmark import (
    EPISODE_COLUMNS,
    BenchmarkCell,
    benchmark_cell,
    layout_episodes,
)
from evofql.analysis.statistics import holm_adjusted
from evofql.evaluation.episodes import EPISODES_FILE
from evofql.experiments.benchmark_plan import OVERALL
from evofql.experiments.jobs import is_finished
from evofql.experiments.navigator_ablation import (
    NavigatorAblationSettings,
    NavigatorRun,
    NavigatorVariant,
    plan_runs,
    validation_cells,
    variants,
)
from evofql.training import files
from evofql.training.action_counts import (
    CONTROLLER_COLUMNS,
    ROUTINE_COLUMNS,
    read_action_counts,
)
from evofql.training.run_dir import RunDir
from evofql.world.layouts import FAMILIES

SIMPLER_WITHIN = 0.025
"""How close (in success rate, 2.5 points) a variant with fewer ingredients must come to the
best mean validation success to be chosen instead."""


@dataclass(frozen=True)
class RunValidation:
    """One run's frozen figures on the validation suite."""

    variant: NavigatorVariant
    seed: int
    cells: dict[str, BenchmarkCell]
    """By group: every family of the suite, then :data:`OVERALL`."""

    @property
    def success(self) -> float:
        """The share of the suite's episodes that reached the target."""
        return self.cells[OVERALL].success.rate

    @property
    def spl(self) -> float:
        return self.cells[OVERALL].spl


def run_validation(settings: NavigatorAblationSettings, run: NavigatorRun,
                   out_dir: Path) -> RunValidation | None:
    """``run``'s validation figures; None unless its training finished and every validation
    cell is done."""
    if not is_finished(run.job):
        return None
    cells = validation_cells(settings, run, out_dir)
    if not all(cell.is_done() for cell in cells):
        return None
    episodes = [layout_episodes(cell.layout, files.read_table(
        cell.out / EPISODES_FILE, "episodes file", EPISODE_COLUMNS)) for cell in cells]
    subject = cells[0].subject
    groups = {family: [e for e in episodes if e.layout.family == family] for family in FAMILIES}
    figures = {group: benchmark_cell(subject, group, layouts)
               for group, layouts in groups.items() if layouts}
    figures[OVERALL] = benchmark_cell(subject, OVERALL, episodes)
    return RunValidation(run.variant, run.seed, figures)


TRAINING_BLOCK = 50
"""Attempts per block of a run's training figures (:class:`RunTraining`)."""


@dataclass(frozen=True)
class RunTraining:
    """What a finished run did in training (ε-greedy, learning on): not the screen's
    measure, but where its learning curve and its habits show."""

    variant: NavigatorVariant
    seed: int
    block_successes: tuple[int, ...]
    """Successes in each block of :data:`TRAINING_BLOCK` attempts, in order."""
    last_block_a4: float | None
    """In the last block, the share of the steps whose action the controller chose that
    were a4 (back, then turn); None without the run's action counts
    (:func:`~evofql.training.action_counts.read_action_counts`)."""
    last_block_routine: float | None
    """In the last block, the share of all steps the safety routine took over."""


def run_training(run: NavigatorRun) -> RunTraining | None:
    """``run``'s training figures, from its ``attempts.csv`` and its action counts; None
    unless its training finished."""
    if not is_finished(run.job):
        return None
    directory = RunDir(run.job.run_dir)
    successes = [row["outcome"] == "success" for row in directory.read_attempts()]
    blocks = tuple(sum(successes[i:i + TRAINING_BLOCK])
                   for i in range(0, len(successes), TRAINING_BLOCK))
    a4 = routine = None
    counts = read_action_counts(directory)
    if counts is not None:
        rows = counts[-TRAINING_BLOCK:]
        chosen = sum(row[name] for row in rows for name in CONTROLLER_COLUMNS)
        taken = sum(row[name] for row in rows for name in ROUTINE_COLUMNS)
        a4 = sum(row["a4"] for row in rows) / chosen if chosen else None
        routine = taken / (chosen + taken) if chosen + taken else None
    return RunTraining(run.variant, run.seed, blocks, a4, routine)


@dataclass(frozen=True)
class AblationValidation:
    """Every validated run of a navigator ablation."""

    settings: NavigatorAblationSettings
    runs: tuple[RunValidation, ...]
    num_planned: int
    num_trained: int = 0
    """Runs whose training has finished, validated or not."""
    training: tuple[RunTraining, ...] = ()
    """The training figures of every run whose training finished, in the plan's order."""

    def of(self, variant: str) -> dict[int, RunValidation]:
        """The validated runs of ``variant``, by seed."""
        return {run.seed: run for run in self.runs if run.variant.name == variant}

    @property
    def complete(self) -> bool:
        return len(self.runs) == self.num_planned


def ablation_validation(settings: NavigatorAblationSettings,
                        out_dir: Path) -> AblationValidation:
    """The validation figures of every run of the ablation in ``out_dir`` that has them."""
    planned = plan_runs(settings, out_dir)
    found = [run_validation(settings, run, out_dir) for run in planned]
    trained = tuple(t for t in map(run_training, planned) if t is not None)
    return AblationValidation(settings, tuple(r for r in found if r is not None), len(planned),
                              len(trained), trained)


def sign_flip_p(differences: Sequence[float]) -> float:
    """Exact two-sided p of the mean of paired ``differences`` under the null that each is
    as likely negated: the share of the 2ⁿ sign assignments whose mean is at least as far
    from 0 as the observed one (1 without a difference)."""
    values = np.asarray(differences, dtype=float)
    if not len(values) or not np.any(values):
        return 1.0
    observed = abs(values.mean())
    signs = np.array(list(itertools.product((1.0, -1.0), repeat=len(values))))
    means = np.abs(signs @ values) / len(values)
    return float(np.mean(means >= observed - 1e-12))


@dataclass(frozen=True)
class PairedComparison:
    """``with_`` against ``without``, paired by seed: what the ingredients between them
    bring to validation success."""

    with_: str
    without: str
    seeds: tuple[int, ...]
    differences: tuple[float, ...]
    """Per seed, success of ``with_`` minus success of ``without``."""
    spl_differences: tuple[float, ...]
    p: float
    """Exact two-sided sign-flip p of the mean difference in success (:func:`sign_flip_p`)."""
    p_holm: float = math.nan

    @property
    def mean_difference(self) -> float:
        return float(np.mean(self.differences)) if self.differences else math.nan

    @property
    def mean_spl_difference(self) -> float:
        return float(np.mean(self.spl_differences)) if self.spl_differences else math.nan


def paired_comparison(validation: AblationValidation, with_: str,
                      without: str) -> PairedComparison:
    """``with_`` against ``without`` over the seeds both variants have validated."""
    a, b = validation.of(with_), validation.of(without)
    seeds = tuple(sorted(set(a) & set(b)))
    differences = tuple(a[s].success - b[s].success for s in seeds)
    spl = tuple(a[s].spl - b[s].spl for s in seeds)
    return PairedComparison(with_, without, seeds, differences, spl, sign_flip_p(differences))


def comparisons(validation: AblationValidation) -> list[PairedComparison]:
    """``full`` against each ``drop-<ingredient>`` (what that ingredient brings to the
    combination), then ``full`` against ``base`` (all of them together), Holm-adjusted."""
    pairs = [paired_comparison(validation, "full", v.name)
             for v in variants(validation.settings) if v.dropped is not None]
    pairs.append(paired_comparison(validation, "full", "base"))
    adjusted = holm_adjusted([c.p for c in pairs])
    return [PairedComparison(c.with_, c.without, c.seeds, c.differences, c.spl_differences,
                             c.p, p) for c, p in zip(pairs, adjusted, strict=True)]


def chosen_variant(validation: AblationValidation) -> NavigatorVariant | None:
    """The variant the decision rule chooses (module docstring); None until every planned
    run has its validation, and for a plan that runs chosen variants only (a confirmation:
    it compares them, it does not choose)."""
    if not validation.complete or not validation.settings.chooses:
        return None
    candidates = []
    for variant in variants(validation.settings):
        runs = validation.of(variant.name).values()
        candidates.append((float(np.mean([r.success for r in runs])),
                           float(np.mean([r.spl for r in runs])), variant))
    best = max(success for success, _, _ in candidates)
    close = [c for c in candidates if c[0] >= best - SIMPLER_WITHIN - 1e-12]
    fewest = min(len(variant.ingredients) for _, _, variant in close)
    simplest = [c for c in close if len(c[2].ingredients) == fewest]
    return max(simplest, key=lambda c: (c[0], c[1]))[2]
