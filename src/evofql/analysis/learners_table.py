"""The PPO comparison: PPO against the paper's method and our navigator, within 50 and within
500 attempts, from a directory of learner runs laid out as::

    results/learners/attempts-<B>/<learner>/<scenario>/seed-<NN>/   (config.json, attempts.csv, ...)

where ``<learner>`` names the learner and its settings (``ppo-features``, ``ppo-image``,
``fql-paper``, ``fql-evofql``: ``evofql train --learner ppo --ppo-observation features``,
``evofql train --preset paper`` ...) and ``<B>`` the run's budget. Each table cell is read
from the runs with the largest budget that holds it: "within 50" from the first 50 attempts
of the 500-attempt runs where they exist (a run is bit-for-bit the same whatever its budget;
:func:`prefix_matches` checks it against the 50-attempt runs of the same seeds), from the
50-attempt runs otherwise.

Per learner and scenario: attempts to the first success within the horizon, Kaplan–Meier
median [95 % interval] with a run that never succeeds censored at the horizon, and seeds
that succeeded / seeds (:class:`~evofql.analysis.statistics.AttemptsCell`); successes per
run within the horizon, median [bootstrap 95 % interval]
(:class:`~evofql.analysis.statistics.CellStats`). Beside them, the runs of the longest
horizon seed by seed (:func:`per_seed_markdown`): each run's successes and the attempt of
its first. Only finished runs (``finished.json``) count.

Below them, :func:`navigator_comparisons`: the navigator (:data:`NAVIGATOR`) against every
other learner, per scenario and horizon, by the tests of the paper's claims
(:mod:`evofql.analysis.claims`): the log-rank test of the attempts to the first success
(a run without one censored at the horizon) and the Mann–Whitney U test of the successes per
run, two-sided, Holm-adjusted over all of them together.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from evofql.analysis.claims import (
    Comparison,
    count_comparison,
    holm_with_power,
    survival_comparison,
)
from evofql.analysis.statistics import (
    AttemptsCell,
    CellStats,
    first_success,
    successes_within,
)
from evofql.experiments.learner_runs import LearnerRun, runs_with_reproductions
from evofql.training.run_dir import RunDir

HORIZONS = (50, 500)
"""The comparison's horizons: successes within 50 and within 500 attempts."""
LEARNER_ORDER = ("ppo-features", "ppo-image", "fql-paper", "fql-tuned", "fql-evofql")
"""Rows in this order first; any other learner after them, by name."""
NAVIGATOR = "fql-evofql"
"""The learner the others are compared with: FQL with our ``evofql`` preset."""


def _longest(runs: Sequence[LearnerRun], horizon: int = 0
             ) -> dict[tuple[str, str, int], LearnerRun]:
    """Per (learner, scenario, seed), the run of the largest budget, if it is ≥ ``horizon``."""
    longest: dict[tuple[str, str, int], LearnerRun] = {}
    for run in runs:
        key = (run.learner, run.scenario, run.seed)
        if run.budget >= horizon and (key not in longest or run.budget > longest[key].budget):
            longest[key] = run
    return longest


def _chosen(runs: Sequence[LearnerRun], learner: str, scenario: str, horizon: int
            ) -> dict[int, LearnerRun]:
    """Per seed, in order, the longest run of ``learner`` on ``scenario`` if it is at least
    ``horizon`` attempts long."""
    return {seed: run for (name, on, seed), run in sorted(_longest(runs, horizon).items())
            if (name, on) == (learner, scenario)}


def cells(runs: Sequence[LearnerRun], learner: str, scenario: str, horizon: int
          ) -> tuple[AttemptsCell, CellStats] | None:
    """The first-success and successes cells of one learner on one scenario within
    ``horizon`` attempts; None without runs that long."""
    chosen = _chosen(runs, learner, scenario, horizon)
    if not chosen:
        return None
    rows = [run.attempts() for run in chosen.values()]
    firsts = tuple(first_success(r, horizon) for r in rows)
    counts = tuple(float(successes_within(r, horizon)) for r in rows)
    return (AttemptsCell(firsts, horizon),
            CellStats(counts, len(rows), sum(c > 0 for c in counts)))


def per_seed(runs: Sequence[LearnerRun], learner: str, scenario: str, horizon: int
             ) -> dict[int, tuple[int, int | None]]:
    """Per seed with a run of at least ``horizon`` attempts: (successes within the horizon,
    attempt of the first success or None)."""
    found = {}
    for seed, run in _chosen(runs, learner, scenario, horizon).items():
        rows = run.attempts()
        found[seed] = (successes_within(rows, horizon), first_success(rows, horizon))
    return found


def prefix_matches(runs: Sequence[LearnerRun]) -> tuple[int, int]:
    """(matching, compared): runs of a smaller budget whose ``attempts.csv`` equals the first
    rows of the longer run of the same learner, scenario and seed."""
    matching = compared = 0
    longest = _longest(runs)
    for run in runs:
        long = longest[(run.learner, run.scenario, run.seed)]
        if long.budget > run.budget:
            compared += 1
            matching += long.attempts()[:run.budget] == run.attempts()
    return matching, compared


def navigator_comparisons(runs: Sequence[LearnerRun], scenarios: Sequence[str]
                          ) -> list[Comparison]:
    """:data:`NAVIGATOR` against each other learner, per horizon and scenario where both have
    runs that long: the log-rank test of the first successes (hazard ratio > 1: the navigator
    succeeds sooner) and the Mann–Whitney U test of the successes per run (r > 0: it has
    more), the p-values Holm-adjusted over every comparison listed."""
    found = []
    for horizon in HORIZONS:
        for scenario in scenarios:
            ours = cells(runs, NAVIGATOR, scenario, horizon)
            if ours is None:
                continue
            for other in learners(runs):
                theirs = None if other == NAVIGATOR else cells(runs, other, scenario, horizon)
                if theirs is None:
                    continue
                label = f"`{scenario}` within {horizon}: `{NAVIGATOR}` against `{other}`"
                found += [survival_comparison(f"{label}, first success", ours[0], theirs[0],
                                              True),
                          count_comparison(f"{label}, successes", ours[1], theirs[1])]
    return holm_with_power(found)


def safety_routines(runs: Sequence[LearnerRun]) -> dict[str, tuple[float | None, ...]]:
    """Per learner, the sonar safety routine's distances its runs drove with (None: off;
    a PPO run has none), from each run's ``config.json``."""
    found: dict[str, set[float | None]] = {}
    for run in runs:
        distance = (RunDir(run.path).read_settings() or {}).get("safety_distance_m")
        found.setdefault(run.learner, set()).add(distance)
    return {learner: tuple(sorted(values, key=lambda d: (d is not None, d or 0.0)))
            for learner, values in found.items()}


def learners(runs: Sequence[LearnerRun]) -> list[str]:
    names = {run.learner for run in runs}
    return [n for n in LEARNER_ORDER if n in names] + sorted(names - set(LEARNER_ORDER))


def first_success_cells(root: Path, reproductions: Sequence[Path] = ()
                        ) -> dict[tuple[int, str], list[tuple[str, AttemptsCell]]]:
    """Per (horizon, scenario), each learner's attempts-to-first-success cell within the
    horizon (:func:`cells`), for :func:`~evofql.report.figures.plot_learners`; empty without
    finished learner runs."""
    runs, _, scenarios = runs_with_reproductions(root, reproductions)
    found = {}
    for horizon in HORIZONS:
        for scenario in scenarios:
            found[(horizon, scenario)] = [
                (learner, cell[0]) for learner in learners(runs)
                if (cell := cells(runs, learner, scenario, horizon)) is not None]
    return found
