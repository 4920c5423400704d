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
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from evofql.analysis.statistics import AttemptsCell, CellStats, first_success, successes_within
from evofql.experiments.export import is_exported_finished, open_experiment
from evofql.experiments.jobs import run_key
from evofql.experiments.scenario_files import is_scenario_file, scenario_copy, scenario_group
from evofql.training.run_dir import RunDir
from evofql.world.scenario import load_scenario

ALL_FAMILIES = "all"
"""The family label of a preset's cell over every layout."""


@dataclass(frozen=True)
class LayoutLearningCell:
    """One preset's runs on the layouts of one family (or of all, :data:`ALL_FAMILIES`)."""

    preset: str
    family: str
    layouts: tuple[str, ...]
    """The layouts (scenario groups) whose runs finished, in the plan's order."""
    attempts: AttemptsCell
    """Attempts to the first success, one run per layout."""
    successes: CellStats
    """Successes within the budget, one run per layout."""


@dataclass(frozen=True)
class LayoutLearning:
    """The cells of an experiment of learning in generated layouts."""

    root: Path
    presets: tuple[str, ...]
    families: tuple[str, ...]
    """The families of its layouts, in the order they first appear, then :data:`ALL_FAMILIES`."""
    layouts: tuple[str, ...]
    """Every generated layout of the plan (its scenario group), in the plan's order."""
    budget: int
    planned: int
    """Runs planned (presets × layouts × seeds)."""
    cells: tuple[LayoutLearningCell, ...]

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
    families = {s: _family(experiment.root, s) for s in settings.scenarios}
    generated = [s for s, family in families.items() if family is not None]
    if not generated:
        raise ValueError(f"{root}: none of its scenarios is a generated layout")
    jobs = {job.key: job for job in experiment.jobs}
    order = tuple(dict.fromkeys(families[s] for s in generated))
    cells = []
    for preset in settings.presets:
        for family in (*order, ALL_FAMILIES):
            scenarios = [s for s in generated if family in (ALL_FAMILIES, families[s])]
            cells.append(_cell(experiment.root, jobs, preset, family, scenarios,
                               settings.seeds, settings.num_attempts))
    return LayoutLearning(root=Path(root), presets=tuple(settings.presets),
                          families=(*order, ALL_FAMILIES),
                          layouts=tuple(scenario_group(s) for s in generated),
                          budget=settings.num_attempts,
                          planned=len(settings.presets) * len(generated) * settings.num_seeds,
                          cells=tuple(cells))


def _cell(root: Path, jobs: dict, preset: str, family: str, scenarios: Sequence[str],
          seeds: range, budget: int) -> LayoutLearningCell:
    layouts, firsts, counts = [], [], []
    for scenario in scenarios:
        for seed in seeds:
            job = jobs.get(run_key(preset, scenario_group(scenario), "r1", True, seed))
            if job is None or not is_exported_finished(job, root):
                continue
            rows = RunDir(job.run_dir).read_attempts()
            layouts.append(scenario_group(scenario))
            firsts.append(first_success(rows, budget))
            counts.append(successes_within(rows, budget))
    return LayoutLearningCell(
        preset=preset, family=family, layouts=tuple(dict.fromkeys(layouts)),
        attempts=AttemptsCell(tuple(firsts), budget),
        successes=CellStats(tuple(float(c) for c in counts), len(counts),
                            sum(c > 0 for c in counts)))
