"""The figures of a benchmark (``evofql benchmark``): per subject and group of layouts, and
over the whole suite, what its episodes achieved, with 95 % intervals.

A group is a family of the suite (``corridor``, ``rooms``, ``pillars``, ``maze``),
:data:`~evofql.experiments.benchmark_plan.OVERALL` (every layout of the suite), or a scenario
given with ``--scenario`` (its own group, not in the overall figures). Per (subject, group),
from the episodes of its layouts (:class:`BenchmarkCell`):

- success, collision and timeout rates over the episodes, each with Wilson's 95 % interval
  (:func:`~evofql.analysis.intervals.wilson_interval`; it counts the episodes as
  independent, which the two or so episodes of one layout are not quite);
- SPL (Anderson et al., "On Evaluation of Embodied Navigation Agents", 2018): the mean over
  the episodes of Sᵢ ℓᵢ / max(pᵢ, ℓᵢ), ℓᵢ the any-angle shortest path from episode i's own
  start (:func:`evofql.world.metrics.shortest_path_length`, in ``episodes.csv``), pᵢ the path
  driven; its 95 % interval by the cluster bootstrap, the layouts resampled
  (:func:`~evofql.analysis.intervals.cluster_bootstrap_interval`). Every cell of a group draws
  the same resamples (one seed), so two subjects' intervals are drawn alike;
- the time to the target: the median simulated time of the successful episodes, with its
  cluster-bootstrap interval where there are at least :data:`MIN_SUCCESSES_FOR_INTERVAL`
  successes, none otherwise; None without a success.

:func:`read_benchmark` reads a benchmark directory whose every cell is done into a
:class:`BenchmarkResults`; nothing here formats a number (:mod:`evofql.report.benchmark_markdown`
and :mod:`evofql.report.benchmark_files` do).
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evofql.analysis.intervals import cluster_bootstrap_interval, wilson_interval
from evofql.environment.rollout import OUTCOMES
from evofql.evaluation.episodes import EPISODES_FILE
from evofql.experiments.benchmark_plan import (
    OVERALL,
    BenchmarkLayout,
    BenchmarkPlan,
    Subject,
    read_plan,
)
from evofql.experiments.benchmark_run import CELLS, plan_cells, read_cell
from evofql.training import files
from evofql.world.layouts import FAMILIES
from evofql.world.metrics import success_weighted_by_path_length

MIN_SUCCESSES_FOR_INTERVAL = 5
"""The fewest successes whose times get a bootstrap interval of their median: with fewer, a
resample's median is one of a handful of times and the percentiles say little."""
EPISODE_COLUMNS = {"outcome": files.one_of(OUTCOMES), "sim_time_s": files.number,
                    "path_length_m": files.number, "shortest_path_m": float}
"""The columns of ``episodes.csv`` the figures read (ℓ may be ``inf``: no path)."""


@dataclass(frozen=True)
class Rate:
    """A share of the episodes, with Wilson's 95 % interval."""

    count: int
    n: int
    low: float
    high: float

    @property
    def rate(self) -> float:
        return self.count / self.n


def rate(count: int, n: int) -> Rate:
    """``count`` of ``n`` episodes, with :func:`~evofql.analysis.intervals.wilson_interval`."""
    return Rate(count, n, *wilson_interval(count, n))


@dataclass(frozen=True)
class LayoutEpisodes:
    """One subject's episodes on one layout."""

    layout: BenchmarkLayout
    outcomes: tuple[str, ...]
    spl_terms: tuple[float, ...]
    """Sᵢ ℓᵢ / max(pᵢ, ℓᵢ) of each episode (0 for a failure, or where ℓ is infinite)."""
    success_times_s: tuple[float, ...]
    """The simulated time of each successful episode."""


def layout_episodes(layout: BenchmarkLayout, rows: Sequence[dict[str, str]]) -> LayoutEpisodes:
    """The :class:`LayoutEpisodes` of the rows of a cell's ``episodes.csv``."""
    outcomes = tuple(row["outcome"] for row in rows)
    terms = tuple(success_weighted_by_path_length(
        [row["outcome"] == "success"], [float(row["path_length_m"])],
        float(row["shortest_path_m"])) for row in rows)
    times = tuple(float(row["sim_time_s"]) for row in rows if row["outcome"] == "success")
    return LayoutEpisodes(layout, outcomes, terms, times)


@dataclass(frozen=True)
class BenchmarkCell:
    """One subject's figures on one group of layouts."""

    subject: Subject
    group: str
    num_layouts: int
    num_episodes: int
    success: Rate
    collision: Rate
    timeout: Rate
    spl: float
    spl_interval: tuple[float, float]
    median_time_s: float | None
    """Over the successful episodes; None without one."""
    time_interval: tuple[float, float] | None
    """None with fewer than :data:`MIN_SUCCESSES_FOR_INTERVAL` successes."""


def _median(values: np.ndarray) -> float | None:
    return float(np.median(values)) if len(values) else None


def benchmark_cell(subject: Subject, group: str, layouts: Sequence[LayoutEpisodes]
                   ) -> BenchmarkCell:
    """The figures of ``subject``'s episodes on the ``layouts`` of ``group`` (at least one)."""
    if not layouts:
        raise ValueError(f"{subject.label}, {group}: no layout")
    outcomes = [outcome for layout in layouts for outcome in layout.outcomes]
    terms = [term for layout in layouts for term in layout.spl_terms]
    times = [time for layout in layouts for time in layout.success_times_s]
    n = len(outcomes)
    spl_interval = cluster_bootstrap_interval([layout.spl_terms for layout in layouts],
                                              lambda values: float(values.mean()))
    time_interval = (None if len(times) < MIN_SUCCESSES_FOR_INTERVAL else
                     cluster_bootstrap_interval([layout.success_times_s for layout in layouts],
                                                _median))
    return BenchmarkCell(
        subject=subject, group=group, num_layouts=len(layouts), num_episodes=n,
        success=rate(outcomes.count("success"), n),
        collision=rate(outcomes.count("collision"), n),
        timeout=rate(outcomes.count("timeout"), n),
        spl=math.fsum(terms) / n, spl_interval=spl_interval,
        median_time_s=statistics.median(times) if times else None,
        time_interval=time_interval)


@dataclass(frozen=True)
class BenchmarkResults:
    """A benchmark's plan, its layouts and its figures."""

    plan: BenchmarkPlan
    layouts: tuple[BenchmarkLayout, ...]
    groups: tuple[str, ...]
    """The families of the suite, in :data:`~evofql.world.layouts.FAMILIES` order, then
    :data:`~evofql.experiments.benchmark_plan.OVERALL` (when the suite has layouts), then the
    scenarios given, in order."""
    cells: tuple[BenchmarkCell, ...]
    """Subject-major, in the plan's order, each subject's groups in :attr:`groups` order."""
    episodes: Mapping[tuple[str, str], LayoutEpisodes]
    """Each subject's episodes on each layout, by (subject name, layout name)."""

    def cell(self, subject: Subject, group: str) -> BenchmarkCell:
        return next(c for c in self.cells if c.subject == subject and c.group == group)


def benchmark_groups(layouts: Sequence[BenchmarkLayout]) -> tuple[str, ...]:
    """The groups of ``layouts`` in the order of :attr:`BenchmarkResults.groups`."""
    families = [family for family in FAMILIES if any(lay.family == family for lay in layouts)]
    given = [lay.group for lay in layouts if not lay.generated]
    return (*families, *([OVERALL] if families else []), *given)


def read_benchmark(root: Path) -> BenchmarkResults:
    """The figures of the benchmark in directory ``root``.

    Raises
    ------
    ValueError
        No plan there, cells that are not done (how many: rerun the benchmark), cells of
        one layout made on two versions of it
        (:func:`~evofql.experiments.benchmark_run.layout_digest`), or a damaged file (one
        line naming it).
    """
    plan = read_plan(root)
    cells = plan_cells(plan, root)
    missing = [cell for cell in cells if not cell.is_done()]
    if missing:
        raise ValueError(f"{root}: {len(missing)} of {len(cells)} cells are not done (e.g. "
                         f"{missing[0].key}): rerun the same evofql benchmark command")
    digests: dict[str, set[str]] = {}
    for cell in cells:
        digests.setdefault(cell.layout.name, set()).add(read_cell(cell.out)["layout_digest"])
    changed = [name for name, found in digests.items() if len(found) > 1]
    if changed:
        raise ValueError(f"{root}: layout {changed[0]} is not the same in all its cells (it "
                         "changed while the benchmark ran, with the generator or its file): "
                         f"delete {CELLS}/*/{changed[0]} and rerun the benchmark")
    episodes = {(cell.subject.name, cell.layout.name): layout_episodes(
        cell.layout, files.read_table(cell.out / EPISODES_FILE, "episodes file",
                                      EPISODE_COLUMNS)) for cell in cells}
    layouts = tuple(dict.fromkeys(cell.layout for cell in cells))
    groups = benchmark_groups(layouts)
    figures = []
    for subject in plan.subjects:
        for group in groups:
            members = [lay for lay in layouts
                       if lay.group == group or (group == OVERALL and lay.generated)]
            figures.append(benchmark_cell(subject, group, [episodes[subject.name, lay.name]
                                                           for lay in members]))
    return BenchmarkResults(plan, layouts, groups, tuple(figures), episodes)
