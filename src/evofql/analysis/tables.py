"""Tables III, IV and V of Section IV over seeds, beside the paper's values.

Per cell, over the seeds whose run finished (:mod:`~evofql.analysis.statistics`):

- Table III (attempts to the first success; scenario 3: the first attempt within 10 % of
  the initial distance, the ``maze`` scenario's own success rule): attempts to the first
  success is a time-to-event observation censored at the budget, so the cell is the
  Kaplan–Meier median with its 95 % interval, a run that never succeeds censored at the
  budget ("> B" where the median or a bound is not reached within the budget B), and the
  seeds that succeeded (:class:`~evofql.analysis.statistics.AttemptsCell`).
- Table IV (solutions within the budget): the median number of successful attempts per
  run and of *distinct* ones (:mod:`~evofql.analysis.frechet`), each with its bootstrap
  interval, over every seed (zero included), and the share of seeds with at least one.
  Distinct solutions need the runs' trajectories; tables built without them
  (``distinct=False``: the exported results, :mod:`~evofql.experiments.export`) show the
  solutions only.
- Fidelity rows of Tables III and IV, preset ``paper`` (``PlanSettings.fidelity``): its R1
  models run with the paper's own perception, classic single-scale HS, beside the paper's
  value of the same model; the claims read the main rows only.
- Scenario files (``PlanSettings.scenarios``, :mod:`~evofql.experiments.scenario_files`):
  a column of Tables III and IV each, in the plan's order, beside "not in the paper"; the
  claims read the paper's scenarios only.
- Table V (transfer, R1): as Table III, on runs started from the previous scenario's final
  Q-table; beside them, for comparison, R1 from scratch on the same scenario (Table III's
  runs, marked as ours: the paper's Table V has no such rows).

Rows and columns are typed (:mod:`~evofql.analysis.cells`); the paper's values are in
:mod:`~evofql.analysis.paper_values`, the claims in :mod:`~evofql.analysis.claims`, and
each output format has its renderer (:mod:`~evofql.report.markdown_tables`,
:mod:`~evofql.report.csv_tables`, :mod:`evofql.report.page` for HTML and
:func:`evofql.commands.reproduce.rich_table` for the terminal).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evofql.analysis.cells import Column, ModelRow, ScenarioColumn, TransferColumn
from evofql.analysis.frechet import count_distinct
from evofql.analysis.paper_values import NOT_GIVEN, NOT_IN_PAPER, paper_value
from evofql.analysis.statistics import (
    AttemptsCell,
    CellStats,
    first_success,
    successes_within,
)
from evofql.experiments.jobs import (
    FIDELITY_PRESET,
    MODELS,
    PAPER_FLOW_METHOD,
    Job,
    PlanSettings,
    is_finished,
    run_key,
    transfer_group,
    variant_name,
)
from evofql.training.run_dir import RunDir

TITLES = {3: "Table III: attempts to reach a solution",
          4: "Table IV: solutions within the budget (ability to continue learning)",
          5: "Table V: attempts to reach a solution from a model trained in the previous "
             "scenario (R1)"}
METRICS = {3: ("attempts to first success",), 4: ("solutions", "distinct solutions"),
           5: ("attempts to first success",)}
"""The statistics of each table's cells, in the order of :attr:`Table.cells`' tuples."""
CELL_LEGEND = ("Cells of Tables III and V: attempts to the first success, the Kaplan–Meier "
               "median [95 % interval, log-log, Brookmeyer–Crowley], a run without a success "
               "censored at the budget B ('> B': not reached within it), then seeds that "
               "succeeded / seeds finished. Table IV: successes per run, median [bootstrap "
               "95 % interval] over every finished seed, and seeds with a success / seeds. "
               "Paper: the value its text gives ('N/A': no run of the paper succeeded), "
               f"'{NOT_GIVEN}' where the extracted table lacks it, '{NOT_IN_PAPER}' in the "
               "column of a scenario file.")


def success_trajectories(run_dir: Path, rows: Sequence[dict[str, str]]) -> list[np.ndarray]:
    """(steps, 2) positions of every successful attempt of a run, in attempt order."""
    run = RunDir(run_dir)
    return [run.trajectory_xy(int(r["attempt"])) for r in rows if r["outcome"] == "success"]


def has_trajectories(job: Job) -> bool:
    """Whether ``job``'s run directory holds its trajectories (an exported copy has none)."""
    return (Path(job.run_dir) / RunDir.TRAJECTORIES).is_dir()


def attempts_cell(runs: Sequence[tuple[Job, list[dict[str, str]]]], budget: int
                  ) -> AttemptsCell:
    """Table III / V: attempts to the first success over the finished runs of a cell, each
    of ``budget`` attempts."""
    return AttemptsCell(tuple(first_success(rows, job.num_attempts) for job, rows in runs),
                        budget)


def solutions_cells(runs: Sequence[tuple[Job, list[dict[str, str]]]], *, distinct: bool = True
                    ) -> tuple[CellStats, ...]:
    """Table IV: (solutions, distinct solutions) per run within the budget; (solutions,)
    without ``distinct``."""
    solutions, different = [], []
    for job, rows in runs:
        solutions.append(float(successes_within(rows, job.num_attempts)))
        if distinct:
            different.append(float(count_distinct(success_trajectories(
                Path(job.run_dir), rows[:job.num_attempts]))))
    succeeded = sum(s > 0 for s in solutions)
    seeds = tuple(job.seed for job, _ in runs)
    cells = (CellStats(tuple(solutions), len(runs), succeeded, seeds),)
    return ((*cells, CellStats(tuple(different), len(runs), succeeded, seeds)) if distinct
            else cells)


@dataclass(frozen=True)
class Table:
    """One of Tables III–V for one preset: rows × columns of cells, and the paper's values."""

    number: int
    preset: str
    rows: tuple[ModelRow, ...]
    columns: tuple[Column, ...]
    cells: dict[tuple[ModelRow, Column], tuple[AttemptsCell | CellStats, ...]]
    """(row, column) → one statistic per :attr:`metrics` of the table: (attempts,) or, for
    Table IV, (solutions, distinct solutions), or (solutions,) without :attr:`distinct`."""
    distinct: bool = True
    """Whether Table IV's cells have distinct solutions (they need the trajectories)."""

    @property
    def title(self) -> str:
        return f"{TITLES[self.number]}, preset '{self.preset}'"

    @property
    def metrics(self) -> tuple[str, ...]:
        metrics = METRICS[self.number]
        return metrics if self.distinct else metrics[:1]

    def paper(self, row: ModelRow, column: Column) -> str:
        """The paper's value of a cell (:func:`~evofql.analysis.paper_values.paper_value`)."""
        return paper_value(self.number, row, column)

    def ours(self, row: ModelRow, column: Column) -> str:
        """Our cell as text: ``12 [8, > 50] 3/5``; Table IV: ``… ; distinct …``."""
        stats = self.cells[(row, column)]
        if self.number == 4 and self.distinct:
            return f"{stats[0].text()}; distinct {stats[1].text()}"
        return stats[0].text()


def _finished_runs(jobs: dict[str, Job], keys: Sequence[str], finished: Callable[[Job], bool]
                   ) -> list[tuple[Job, list[dict[str, str]]]]:
    return [(jobs[k], RunDir(jobs[k].run_dir).read_attempts()) for k in keys
            if k in jobs and finished(jobs[k])]


def build_tables(settings: PlanSettings, jobs: Sequence[Job], *, distinct: bool = True,
                 finished: Callable[[Job], bool] = is_finished) -> list[Table]:
    """Every table of ``settings``, one per preset, from the finished runs of ``jobs``.

    Parameters
    ----------
    settings : PlanSettings
    jobs : sequence of Job
        :func:`~evofql.experiments.jobs.plan_jobs` of ``settings``.
    distinct : bool
        Count Table IV's distinct solutions (reads the successful attempts' trajectories).
    finished : callable
        Whether a job's run is finished (default :func:`~evofql.experiments.jobs.is_finished`;
        an exported copy: :func:`evofql.experiments.export.is_exported_finished`).
    """
    by_key = {job.key: job for job in jobs}
    seeds = settings.seeds
    tables = []
    for preset in settings.presets:
        def runs(group: str, row: ModelRow, preset: str = preset):
            return _finished_runs(by_key, [run_key(preset, group, row.reward, row.evolution, s,
                                                   row.flow_method) for s in seeds], finished)

        rows = tuple(ModelRow(reward, evolution) for reward, evolution in MODELS
                     if variant_name(reward, evolution) in settings.models)
        if settings.fidelity and preset == FIDELITY_PRESET:
            rows += tuple(ModelRow("r1", evolution, flow_method=PAPER_FLOW_METHOD)
                          for evolution in (False, True)
                          if variant_name("r1", evolution) in settings.models)
        columns = tuple(ScenarioColumn(s) for s in settings.scenarios)
        for number in (3, 4):
            if number not in settings.tables:
                continue
            cells = {}
            for row in rows:
                for column in columns:
                    found = runs(column.group, row)
                    cells[(row, column)] = (
                        (attempts_cell(found, settings.num_attempts),) if number == 3
                        else solutions_cells(found, distinct=distinct))
            tables.append(Table(number, preset, rows, columns, cells, distinct))
        transfers = tuple(TransferColumn(s, t) for s, t in settings.transfers())
        if transfers:
            rows = tuple(ModelRow("r1", evolution, scratch_baseline=baseline)
                         for evolution in (False, True) for baseline in (False, True))
            cells = {}
            for row in rows:
                for column in transfers:
                    group = (column.target if row.scratch_baseline
                             else transfer_group(column.source, column.target))
                    budget = (settings.num_attempts if row.scratch_baseline
                              else settings.num_transfer_attempts)
                    cells[(row, column)] = (attempts_cell(runs(group, row), budget),)
            tables.append(Table(5, preset, rows, transfers, cells))
    return tables
