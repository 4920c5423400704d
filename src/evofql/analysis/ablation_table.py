"""The table of the ablation (``DIR/ablation.md`` of ``evofql ablate``), from its finished runs.

Per scenario × variant, over the seeds whose run finished:

- seeds that succeeded within the budget, of the seeds finished;
- attempts to the first success: the Kaplan–Meier median with its 95 % interval
  (:func:`~evofql.analysis.statistics.first_success_km`), a run that never succeeds
  censored at the budget; "> B" where the median (or a bound) is not reached within it;
- successful attempts per run within the budget: median (min–max);
- SPL of the run's attempts (:mod:`evofql.world.metrics`), mean over the seeds;
- children bred per run and steps of the sonar safety routine per attempt, means: they show
  the ingredients at work (``success-patience`` breeds less once a table succeeds; ``safety``
  is 0 without the routine).

Then, per scenario, the effect of each ingredient (:func:`ingredient_effects`): ``full``
against ``drop-<name>`` (what the ingredient brings to the combination) and ``add-<name>``
against ``base`` (what it brings alone), each on attempts to the first success (log-rank,
:func:`~evofql.analysis.statistics.logrank_test`: hazard ratio > 1 when the variant with
the ingredient succeeds sooner) and on successes per run (Mann–Whitney,
:func:`~evofql.analysis.statistics.mann_whitney_test`: rank-biserial > 0 when it has
more). Two-sided p, unadjusted: a screening of 24 comparisons per scenario on 5 seeds, not a
confirmation (that is the reproduction's, on 10).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from evofql.analysis.statistics import (
    first_success,
    first_success_km,
    logrank_test,
    mann_whitney_test,
)
from evofql.experiments.ablation import AblationSettings, Variant, run_key, variants
from evofql.experiments.jobs import Job, is_finished
from evofql.learners.fql.ingredients import ingredient
from evofql.training.run_dir import RunDir

COLUMNS = ("variant", "seeds succeeded", "first success, KM median [95 %]",
           "successes per run", "SPL", "children bred", "safety steps / attempt")


@dataclass(frozen=True)
class VariantResult:
    """One row of the table: a variant on a scenario, over its finished runs."""

    variant: Variant
    num_finished: int
    first_successes: tuple[int | None, ...]
    """Per finished run: the attempt of its first success, None if none."""
    successes: tuple[int, ...]
    spl: tuple[float, ...]
    children: tuple[int, ...]
    safety_per_attempt: tuple[float, ...]

    def cells(self, budget: int) -> list[str]:
        """The row's cells, in :data:`COLUMNS` order."""
        if not self.num_finished:
            return [self.variant.name, "no runs", "", "", "", "", ""]
        succeeded = sum(first is not None for first in self.first_successes)
        km = first_success_km(self.first_successes, budget)
        low, high = km.median_interval
        return [
            self.variant.name,
            f"{succeeded}/{self.num_finished}",
            f"{_attempts(km.median, budget)} [{_attempts(low, budget)}, "
            f"{_attempts(high, budget)}]",
            f"{np.median(self.successes):g} ({min(self.successes)}–{max(self.successes)})",
            f"{np.mean(self.spl):.3f}",
            f"{np.mean(self.children):.1f}",
            f"{np.mean(self.safety_per_attempt):.1f}",
        ]


def _attempts(value: float | None, budget: int) -> str:
    return f"> {budget}" if value is None else f"{value:g}"


def variant_result(variant: Variant, jobs: Sequence[Job]) -> VariantResult:
    """The row of ``variant`` from those of ``jobs`` that finished with their settings."""
    firsts, successes, spl, children, safety = [], [], [], [], []
    finished = [job for job in jobs if is_finished(job)]
    for job in finished:
        run = RunDir(job.run_dir)
        rows = run.read_attempts()[:job.num_attempts]
        summary = run.read_summary() or {}
        firsts.append(first_success(rows, job.num_attempts))
        successes.append(sum(row["outcome"] == "success" for row in rows))
        spl.append(float(summary.get("spl", 0.0)))
        children.append(int(summary.get("num_children_bred", 0)))
        safety.append(float(np.mean([int(row["num_safety_steps"]) for row in rows])))
    return VariantResult(variant, len(finished), tuple(firsts), tuple(successes), tuple(spl),
                         tuple(children), tuple(safety))


def ablation_results(settings: AblationSettings, jobs: Sequence[Job]
                     ) -> dict[str, list[VariantResult]]:
    """Per scenario, one :class:`VariantResult` per variant, in table order."""
    by_key = {job.key: job for job in jobs}
    return {scenario: [variant_result(variant, [by_key[run_key(scenario, variant.name, seed)]
                                                for seed in range(settings.num_seeds)])
                       for variant in variants(settings)]
            for scenario in settings.scenarios}


EFFECT_COLUMNS = ("ingredient", "in full: HR, p (first success)",
                  "in full: r, p (successes)", "alone: HR, p (first success)",
                  "alone: r, p (successes)")
SCREEN_P = 0.05
"""A comparison at p below this is marked (**bold**) in the effects table."""


def _effect_cells(with_it: VariantResult, without: VariantResult, budget: int) -> list[str]:
    """Log-rank and Mann–Whitney of the variant with an ingredient against the one without;
    "–" where either has no finished run."""
    if not with_it.num_finished or not without.num_finished:
        return ["–", "–"]
    survival = logrank_test(with_it.first_successes, budget, without.first_successes, budget)
    counts = mann_whitney_test(with_it.successes, without.successes)

    def marked(text: str, p: float) -> str:
        return f"**{text}**" if p < SCREEN_P else text

    ratio = "–" if survival.hazard_ratio is None else f"{survival.hazard_ratio:.2f}"
    return [marked(f"{ratio}, {survival.p_value:.3f}", survival.p_value),
            marked(f"{counts.rank_biserial:+.2f}, {counts.p_value:.3f}", counts.p_value)]


def ingredient_effects(settings: AblationSettings, rows: Sequence[VariantResult]
                       ) -> list[list[str]]:
    """One row per ablated ingredient (:data:`EFFECT_COLUMNS`) from a scenario's rows."""
    by_name = {row.variant.name: row for row in rows}
    budget = settings.num_attempts
    return [[f"`{name}`",
             *_effect_cells(by_name["full"], by_name[f"drop-{name}"], budget),
             *_effect_cells(by_name[f"add-{name}"], by_name["base"], budget)]
            for name in settings.ablated]


def ablation_markdown(settings: AblationSettings, results: dict[str, list[VariantResult]]
                      ) -> str:
    """The whole document: what was run, how far it got, and a table per scenario."""
    total = len(settings.scenarios) * len(variants(settings)) * settings.num_seeds
    done = sum(r.num_finished for rows in results.values() for r in rows)
    limit = ("the scenario's" if settings.time_limit_s is None
             else f"{settings.time_limit_s:g} s")
    lines = [
        "# Ablation of the evofql preset's ingredients", "",
        f"Base: preset `paper`; each ingredient added to it (`add-…`) and dropped from the "
        f"full combination (`drop-…`). {settings.num_seeds} seeds, {settings.num_attempts} "
        f"attempts a run, time limit {limit}. Runs finished: {done} of {total}"
        f"{'' if done == total else ' (INCOMPLETE: the table covers the finished runs only)'}.",
        "",
        "Ingredients: " + "; ".join(f"`{name}`: {ingredient(name).description}"
                                    for name in settings.ablated) + ".",
        "",
        "Cells: seeds with a success / seeds finished; attempts to the first success, the "
        "Kaplan–Meier median and its 95 % interval (log-log, Brookmeyer–Crowley), runs that "
        f"never succeed censored at the budget ('> {settings.num_attempts}': not reached "
        "within it); successful attempts per run, median (min–max); SPL, mean over seeds; "
        "children bred per run and sonar safety steps per attempt, means.",
    ]
    for scenario, rows in results.items():
        lines += ["", f"## {scenario}", "", "| " + " | ".join(COLUMNS) + " |",
                  "|" + "---|" * len(COLUMNS)]
        lines += ["| " + " | ".join(row.cells(settings.num_attempts)) + " |" for row in rows]
        lines += ["", f"Effects on `{scenario}`: `full` against `drop-<ingredient>` (in "
                  "full) and `add-<ingredient>` against `base` (alone). HR: log-rank "
                  "hazard ratio of the first success, > 1 when the ingredient makes it "
                  "sooner; r: rank-biserial of successes per run, > 0 when it gives more; "
                  f"two-sided p, unadjusted, **bold** below {SCREEN_P:g}.", "",
                  "| " + " | ".join(EFFECT_COLUMNS) + " |", "|" + "---|" * len(EFFECT_COLUMNS)]
        lines += ["| " + " | ".join(cells) + " |"
                  for cells in ingredient_effects(settings, rows)]
    return "\n".join(lines) + "\n"
