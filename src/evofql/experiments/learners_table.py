"""Issue 11, item 4: PPO against the paper's method and our navigator, within 50 and within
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
that succeeded / seeds (:class:`~evofql.experiments.statistics.AttemptsCell`); successes per
run within the horizon, median [bootstrap 95 % interval]
(:class:`~evofql.experiments.statistics.CellStats`). Beside them, the runs of the longest
horizon seed by seed (:func:`per_seed_markdown`): each run's successes and the attempt of
its first. Only finished runs (``finished.json``) count.

Below them, :func:`navigator_comparisons`: the navigator (:data:`NAVIGATOR`) against every
other learner, per scenario and horizon, by the tests of the paper's claims
(:mod:`evofql.experiments.claims`): the log-rank test of the attempts to the first success
(a run without one censored at the horizon) and the Mann–Whitney U test of the successes per
run, two-sided, Holm-adjusted over all of them together.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from evofql.experiments.claims import (
    Comparison,
    count_comparison,
    holm_with_power,
    survival_comparison,
)
from evofql.experiments.markdown_tables import comparisons_markdown
from evofql.experiments.statistics import (
    AttemptsCell,
    CellStats,
    first_success,
    successes_within,
)

BUDGET_PREFIX = "attempts-"
HORIZONS = (50, 500)
"""The issue's horizons: successes within 50 and within 500 attempts."""
LEARNER_ORDER = ("ppo-features", "ppo-image", "fql-paper", "fql-tuned", "fql-evofql")
"""Rows in this order first; any other learner after them, by name."""
NAVIGATOR = "fql-evofql"
"""The learner the others are compared with: FQL with our ``evofql`` preset."""


@dataclass(frozen=True)
class LearnerRun:
    budget: int
    learner: str
    scenario: str
    seed: int
    path: Path

    def attempts(self) -> list[dict[str, str]]:
        from evofql.training.run_dir import RunDir

        return RunDir(self.path).read_attempts()


def has_learner_runs(root: Path) -> bool:
    """Whether ``root`` holds runs laid out as this module reads them."""
    return any(p.is_dir() and p.name.startswith(BUDGET_PREFIX) for p in Path(root).iterdir())


def learner_runs(root: Path) -> list[LearnerRun]:
    """The finished runs under ``root`` (``attempts-<B>/<learner>/<scenario>/seed-<NN>``)."""
    found = []
    for path in sorted(Path(root).glob(f"{BUDGET_PREFIX}*/*/*/seed-*")):
        if not (path / "finished.json").is_file():
            continue
        budget = path.parts[-4].removeprefix(BUDGET_PREFIX)
        if not budget.isdigit() or not path.name.removeprefix("seed-").isdigit():
            raise ValueError(f"{path}: not attempts-<B>/<learner>/<scenario>/seed-<NN>")
        found.append(LearnerRun(int(budget), path.parts[-3], path.parts[-2],
                                int(path.name.removeprefix("seed-")), path))
    return found


def reproduction_runs(root: Path) -> list[LearnerRun]:
    """The finished runs of R1 with evolution from scratch (the paper's proposed model) of an
    exported reproduction in ``root``, as the learner ``fql-<preset>``: the FQL method's
    runs of the reproduction's budget, beside the learner runs (the same seeds and settings
    as ``evofql train --preset <preset>``)."""
    from evofql.experiments.export import is_exported_finished, open_experiment

    experiment = open_experiment(root)
    found = []
    for job in experiment.jobs:
        if job.is_main_model and is_exported_finished(job, experiment.root):
            _, owner, group, _, _ = job.key.split("/")
            found.append(LearnerRun(job.num_attempts, f"fql-{owner}", group, job.seed,
                                    Path(job.run_dir)))
    return found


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


def per_seed_markdown(runs: Sequence[LearnerRun], scenarios: Sequence[str], horizon: int
                      ) -> list[str]:
    """A table of every run of at least ``horizon`` attempts, a column per seed: its
    successes within the horizon and, in brackets, the attempt of its first ('–': none);
    empty without such runs."""
    table = {(learner, scenario): per_seed(runs, learner, scenario, horizon)
             for learner in _learners(runs) for scenario in scenarios}
    seeds = sorted({seed for found in table.values() for seed in found})
    if not seeds:
        return []
    parts = [f"Seed by seed within {horizon} attempts: successes (attempt of the first "
             "success; '–': none), a blank where that seed has no finished run that long.", "",
             "| learner | scenario | " + " | ".join(f"seed {seed}" for seed in seeds) + " |",
             "|---" * (len(seeds) + 2) + "|"]
    for (learner, scenario), found in table.items():
        if found:
            entries = [f"{found[seed][0]} ({found[seed][1] or '–'})" if seed in found else ""
                       for seed in seeds]
            parts.append(f"| `{learner}` | `{scenario}` | " + " | ".join(entries) + " |")
    return [*parts, ""]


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
            for other in _learners(runs):
                theirs = None if other == NAVIGATOR else cells(runs, other, scenario, horizon)
                if theirs is None:
                    continue
                label = f"`{scenario}` within {horizon}: `{NAVIGATOR}` against `{other}`"
                found += [survival_comparison(f"{label}, first success", ours[0], theirs[0],
                                              True),
                          count_comparison(f"{label}, successes", ours[1], theirs[1])]
    return holm_with_power(found)


def _learners(runs: Sequence[LearnerRun]) -> list[str]:
    names = {run.learner for run in runs}
    return [n for n in LEARNER_ORDER if n in names] + sorted(names - set(LEARNER_ORDER))


def _with_reproductions(root: Path, reproductions: Sequence[Path]
                        ) -> tuple[list[LearnerRun], list[Path], list[str]]:
    """The finished runs under ``root`` with the FQL runs of the exported ``reproductions``
    (:func:`reproduction_runs`) on the scenarios the learner runs cover; the reproductions
    that lent runs; the scenarios, the paper's first. All empty without finished learner
    runs under ``root``."""
    from evofql.experiments.jobs import SCENARIOS

    runs = learner_runs(root)
    if not runs:
        return [], [], []
    covered = {run.scenario for run in runs}
    lent = {Path(path): [run for run in reproduction_runs(path) if run.scenario in covered]
            for path in reproductions}
    lenders = [path for path, borrowed in lent.items() if borrowed]
    runs += [run for borrowed in lent.values() for run in borrowed]
    scenarios = [s for s in SCENARIOS if any(r.scenario == s for r in runs)]
    scenarios += sorted({r.scenario for r in runs} - set(scenarios))
    return runs, lenders, scenarios


def first_success_cells(root: Path, reproductions: Sequence[Path] = ()
                        ) -> dict[tuple[int, str], list[tuple[str, AttemptsCell]]]:
    """Per (horizon, scenario), each learner's attempts-to-first-success cell within the
    horizon (:func:`cells`), for :func:`~evofql.report.figures.plot_learners`; empty without
    finished learner runs."""
    runs, _, scenarios = _with_reproductions(root, reproductions)
    found = {}
    for horizon in HORIZONS:
        for scenario in scenarios:
            found[(horizon, scenario)] = [
                (learner, cell[0]) for learner in _learners(runs)
                if (cell := cells(runs, learner, scenario, horizon)) is not None]
    return found


def learners_markdown(root: Path, reproductions: Sequence[Path] = (), *,
                      figure: str | None = None) -> list[str]:
    """The section's lines for the runs under ``root``, with the FQL runs of the exported
    ``reproductions`` (:func:`reproduction_runs`) on the scenarios the learner runs cover,
    and the picture of their first successes at ``figure`` (a path relative to the
    document), if given; none without finished learner runs."""
    runs, lenders, scenarios = _with_reproductions(root, reproductions)
    if not runs:
        return []
    budgets = sorted({r.budget for r in runs})
    parts = [f"## Learners within {' and '.join(map(str, HORIZONS))} attempts "
             f"(`results/{Path(root).name}`)", "",
             "Attempts to the first success: Kaplan–Meier median [95 % interval], a run "
             "without a success censored at the horizon ('> H': not reached), then seeds "
             "that succeeded / seeds. Successes: per run within the horizon, median "
             "[bootstrap 95 % interval]. Each cell from the longest runs that cover its "
             "horizon (`evofql.experiments.learners_table`); budgets present: "
             + ", ".join(map(str, budgets)) + "."
             + (" The `fql-<preset>` runs of 50 attempts are the reproduction's R1 evo from "
                "scratch (" + ", ".join(f"`results/{path.name}`" for path in lenders)
                + ")." if lenders else ""), ""]
    matching, compared = prefix_matches(runs)
    if compared:
        parts += [f"Bit for bit: {matching} of {compared} shorter runs have the same "
                  "attempts.csv as the first attempts of the longer run of their seed.", ""]
    if figure:
        parts += [f"![The share of runs with a first success by each attempt (Kaplan–Meier), "
                  f"per learner, within {' and within '.join(map(str, HORIZONS))} attempts]"
                  f"({figure})", ""]
    header = ["learner", "scenario"]
    for horizon in HORIZONS:
        header += [f"first success within {horizon}", f"successes within {horizon}"]
    parts += ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
    for learner in _learners(runs):
        for scenario in scenarios:
            row = [f"`{learner}`", f"`{scenario}`"]
            for horizon in HORIZONS:
                found = cells(runs, learner, scenario, horizon)
                row += ["–", "–"] if found is None else [found[0].text(), found[1].text()]
            if any(cell != "–" for cell in row[2:]):
                parts.append("| " + " | ".join(row) + " |")
    parts += ["", *per_seed_markdown(runs, scenarios, max(HORIZONS))]
    compared = navigator_comparisons(runs, scenarios)
    if compared:
        parts += ["", f"`{NAVIGATOR}` against the other learners, on the cells above: "
                  "the log-rank test of the attempts to the first success (a run without "
                  f"one censored at the horizon; HR > 1: `{NAVIGATOR}` succeeds sooner) and "
                  "the Mann–Whitney U test of the successes per run (r > 0: it has more), "
                  "two-sided, Holm-adjusted over all the rows together "
                  "(`learners_table.navigator_comparisons`). A cell of fewer seeds than "
                  "another is tested as it stands. Detectable and needed: as in the "
                  "claims' tables (normal approximations, rough guides at 10 runs a cell).",
                  "", *comparisons_markdown(compared)]
    return parts
