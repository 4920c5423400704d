"""Learning in the unknown layout itself: the paper's own setting, on generated layouts.

The paper's robot learns in the layout it is judged in, with no map and no prior knowledge
of it (Section IV). Here that is done on generated layouts (:mod:`evofql.world.layouts`):
a reproduction (``evofql reproduce --table 3 --models r1-evo --scenarios FILES``) whose
scenario files are generated layouts, one run per preset and layout. This module reads
such an experiment (exported to ``results/``) into cells per preset and layout family, as
the tables do per scenario: the attempts to the first success (Kaplan–Meier over the
family's layouts, a run without a success censored at the budget;
:class:`~evofql.analysis.statistics.AttemptsCell`) and the successes per run
(:class:`~evofql.analysis.statistics.CellStats`). A family's layouts stand where a table's
seeds stand: each is one run, on a layout the preset was not chosen on.

Where the reproduction has a trained navigator (``reproduce --navigator RUN``,
:mod:`~evofql.experiments.trained_navigator`), its runs, from the table trained elsewhere
and learning on, are a row of their own (:data:`NAVIGATOR_OWNER`), and they are judged by
the navigator's target in the paper's setting (:func:`paper_setting_target`): a first
success in attempt 1 on at least :data:`FIRST_ATTEMPT_SHARE` of the layouts, where
``paper`` from scratch needs more, by the log-rank test of the first success over the
layouts both finished (two-sided, α = :data:`~evofql.analysis.navigator_targets.SIGNIFICANCE`;
**met** when the share is reached and the test finds the navigator significantly sooner,
**met by the share, not significant** when only the share is).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from evofql.analysis.navigator_targets import (
    MET,
    MISSED,
    NOT_MEASURED,
    REFERENCE,
    SIGNIFICANCE,
    Target,
)
from evofql.analysis.statistics import (
    AttemptsCell,
    CellStats,
    first_success,
    logrank_test,
    successes_within,
)
from evofql.experiments.export import is_exported_finished, open_experiment
from evofql.experiments.jobs import run_key
from evofql.experiments.scenario_files import is_scenario_file, scenario_copy, scenario_group
from evofql.experiments.trained_navigator import NAVIGATOR_OWNER
from evofql.training.run_dir import RunDir
from evofql.world.scenario import load_scenario

ALL_FAMILIES = "all"
"""The family label of a preset's cell over every layout."""
FIRST_ATTEMPT_SHARE = 0.9
"""The share of the layouts whose first success the trained navigator must have in attempt 1
(:func:`paper_setting_target`)."""
MET_BY_SHARE = "met by the share, not significant"


@dataclass(frozen=True)
class LayoutLearningCell:
    """One preset's runs on the layouts of one family (or of all, :data:`ALL_FAMILIES`), or
    the trained navigator's (:data:`NAVIGATOR_OWNER`)."""

    preset: str
    family: str
    runs: tuple[tuple[str, int], ...]
    """(layout, seed) of each finished run, in the plan's order and that of
    :attr:`attempts`."""
    attempts: AttemptsCell
    """Attempts to the first success, one run per layout."""
    successes: CellStats
    """Successes within the budget, one run per layout."""

    @property
    def layouts(self) -> tuple[str, ...]:
        """The layouts (scenario groups) whose runs finished, in the plan's order."""
        return tuple(dict.fromkeys(layout for layout, _ in self.runs))


@dataclass(frozen=True)
class LayoutLearning:
    """The cells of an experiment of learning in generated layouts."""

    root: Path
    presets: tuple[str, ...]
    navigator: str | None
    """The trained navigator's run, as the plan names it; None: the plan has none."""
    families: tuple[str, ...]
    """The families of its layouts, in the order they first appear, then :data:`ALL_FAMILIES`."""
    layouts: tuple[str, ...]
    """Every generated layout of the plan (its scenario group), in the plan's order."""
    budget: int
    planned: int
    """Runs planned ((presets and navigator) × layouts × seeds)."""
    cells: tuple[LayoutLearningCell, ...]

    @property
    def rows(self) -> tuple[str, ...]:
        """The presets, then the trained navigator where there is one."""
        return self.presets + (() if self.navigator is None else (NAVIGATOR_OWNER,))

    def cell(self, preset: str, family: str) -> LayoutLearningCell:
        return next(c for c in self.cells if c.preset == preset and c.family == family)


def _family(root: Path, scenario: str) -> str | None:
    """The layout family of an experiment's scenario file (its copy in ``root``), or None
    for a shipped scenario or a file that is not a generated layout."""
    if not is_scenario_file(scenario):
        return None
    layout = load_scenario(scenario_copy(root, scenario)).layout
    return None if layout is None else layout.family


def read_layout_learning(root: Path) -> LayoutLearning:
    """The cells of the exported reproduction in ``root`` over its generated layouts (R1 with
    evolution from scratch, the paper's proposed model).

    Raises
    ------
    ValueError
        ``root`` holds no reproduction, or none of its scenarios is a generated layout.
    """
    experiment = open_experiment(Path(root))
    settings = experiment.settings
    if experiment.kind != "reproduction":
        raise ValueError(f"{root}: not a reproduction (evofql reproduce)")
    by_key = {job.key: job for job in experiment.jobs}
    families = {s: _family(experiment.root, s) for s in settings.scenarios}
    generated = [s for s, family in families.items() if family is not None]
    if not generated:
        raise ValueError(f"{root}: none of its scenarios is a generated layout")
    jobs = {(preset, scenario_group(s), seed): by_key.get(run_key(
                preset, scenario_group(s), "r1", True, seed))
            for preset in settings.presets for s in generated for seed in settings.seeds}
    jobs |= {(NAVIGATOR_OWNER, job.place.group, job.seed): job for job in experiment.jobs
             if job.place.owner == NAVIGATOR_OWNER}
    order = tuple(dict.fromkeys(families[s] for s in generated))
    rows = (*settings.presets, *(() if settings.navigator is None else (NAVIGATOR_OWNER,)))
    cells = []
    for row in rows:
        for family in (*order, ALL_FAMILIES):
            scenarios = [s for s in generated if family in (ALL_FAMILIES, families[s])]
            cells.append(_cell(experiment.root, jobs, row, family, scenarios,
                               settings.seeds, settings.num_attempts))
    return LayoutLearning(root=Path(root), presets=tuple(settings.presets),
                          navigator=settings.navigator, families=(*order, ALL_FAMILIES),
                          layouts=tuple(scenario_group(s) for s in generated),
                          budget=settings.num_attempts,
                          planned=len(rows) * len(generated) * settings.num_seeds,
                          cells=tuple(cells))


def _cell(root: Path, jobs: dict, owner: str, family: str, scenarios: Sequence[str],
          seeds: range, budget: int) -> LayoutLearningCell:
    runs, firsts, counts = [], [], []
    for scenario in scenarios:
        for seed in seeds:
            job = jobs.get((owner, scenario_group(scenario), seed))
            if job is None or not is_exported_finished(job, root):
                continue
            runs.append((scenario_group(scenario), seed))
            rows = RunDir(job.run_dir).read_attempts()
            firsts.append(first_success(rows, budget))
            counts.append(successes_within(rows, budget))
    return LayoutLearningCell(
        preset=owner, family=family, runs=tuple(runs),
        attempts=AttemptsCell(tuple(firsts), budget),
        successes=CellStats(tuple(float(c) for c in counts), len(counts),
                            sum(c > 0 for c in counts)))


def paper_setting_target(learning: LayoutLearning) -> Target:
    """The trained navigator's target in the paper's setting (see the module), over every
    layout; **not measured** without a navigator, a ``paper`` row, or runs both finished."""
    name = (f"the paper's setting: first success in attempt 1 on ≥ "
            f"{FIRST_ATTEMPT_SHARE:.0%} of the test layouts, where `{REFERENCE}` needs more")
    if learning.navigator is None or REFERENCE not in learning.presets:
        return Target(name, NOT_MEASURED, f"no trained navigator or no `{REFERENCE}` runs "
                                          "in the experiment of learning in the layouts")
    ours = learning.cell(NAVIGATOR_OWNER, ALL_FAMILIES)
    theirs = learning.cell(REFERENCE, ALL_FAMILIES)
    both = sorted(set(ours.runs) & set(theirs.runs))
    if not both:
        return Target(name, NOT_MEASURED, "no layout with finished runs of both")
    mine = [ours.attempts.first_successes[ours.runs.index(r)] for r in both]
    other = [theirs.attempts.first_successes[theirs.runs.index(r)] for r in both]
    first = sum(f == 1 for f in mine)
    share = first / len(both)
    test = logrank_test(mine, learning.budget, other, learning.budget)
    sooner = test.p_value < SIGNIFICANCE and (test.hazard_ratio or 0.0) > 1.0
    verdict = MISSED if share < FIRST_ATTEMPT_SHARE else MET if sooner else MET_BY_SHARE
    ratio = "–" if test.hazard_ratio is None else f"{test.hazard_ratio:.2f}"
    a, b = (AttemptsCell(tuple(f), learning.budget) for f in (mine, other))
    detail = (f"first success in attempt 1 on {first} of {len(both)} layouts ({share:.0%}; "
              f"`{REFERENCE}` on {sum(f == 1 for f in other)}); KM median of the first "
              f"success {a.attempts_text(a.km.median)} against "
              f"{b.attempts_text(b.km.median)}; log-rank HR {ratio} (> 1: the navigator "
              f"sooner), p {test.p_value:.3g}")
    return Target(name, verdict, detail)
