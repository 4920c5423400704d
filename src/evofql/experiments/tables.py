"""Tables III, IV and V of Section IV over seeds, beside the paper's values.

Per cell, over the seeds whose run finished (:mod:`~evofql.experiments.statistics`):

- Table III (attempts to the first success; scenario 3: the first attempt within 10 % of
  the initial distance, the ``maze`` scenario's own success rule): the median over the seeds
  that succeeded within the budget, its bootstrap 95 % interval, and the share of seeds that
  succeeded; "N/A" where no seed did (the paper's own notation).
- Table IV (solutions within the budget): the median number of successful attempts per
  run and of *distinct* ones (:mod:`~evofql.experiments.frechet`), each with its interval,
  over every seed (zero included), and the share of seeds with at least one.
- Table V (transfer, R1): as Table III, on runs started from the previous scenario's final
  Q-table; beside them, for comparison, R1 from scratch on the same scenario (Table III's
  runs, marked as ours: the paper's Table V has no such rows).

Rows and columns are typed (:mod:`~evofql.experiments.cells`); the paper's values are in
:mod:`~evofql.experiments.paper_values`, the claims in :mod:`~evofql.experiments.claims`, and
each output format has its renderer (:mod:`~evofql.experiments.markdown_tables`,
:mod:`~evofql.experiments.csv_tables`, :mod:`evofql.report.page` for HTML and
:func:`evofql.commands.reproduce.rich_table` for the terminal).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evofql.experiments.cells import Column, ModelRow, ScenarioColumn, TransferColumn
from evofql.experiments.frechet import count_distinct
from evofql.experiments.jobs import (
    MODELS,
    Job,
    PlanSettings,
    is_finished,
    run_key,
    transfer_group,
)
from evofql.experiments.paper_values import NOT_GIVEN, paper_value
from evofql.experiments.statistics import CellStats, first_success
from evofql.training.run_dir import RunDir

TITLES = {3: "Table III: attempts to reach a solution",
          4: "Table IV: solutions within the budget (ability to continue learning)",
          5: "Table V: attempts to reach a solution from a model trained in the previous "
             "scenario (R1)"}
METRICS = {3: ("attempts to first success",), 4: ("solutions", "distinct solutions"),
           5: ("attempts to first success",)}
"""The statistics of each table's cells, in the order of :attr:`Table.cells`' tuples."""
CELL_LEGEND = ("Cells: median [bootstrap 95 % interval] and seeds that succeeded / seeds "
               "finished; N/A: no seed succeeded within the budget. Paper: the value its text "
               f"gives, '{NOT_GIVEN}' where the extracted table lacks it.")


def success_trajectories(run_dir: Path, rows: Sequence[dict[str, str]]) -> list[np.ndarray]:
    """(steps, 2) positions of every successful attempt of a run, in attempt order."""
    run = RunDir(run_dir)
    return [run.trajectory_xy(int(r["attempt"])) for r in rows if r["outcome"] == "success"]


def attempts_cell(runs: Sequence[tuple[Job, list[dict[str, str]]]]) -> CellStats:
    """Table III / V: attempts to the first success over the finished runs of a cell."""
    firsts = [first_success(rows, job.num_attempts) for job, rows in runs]
    hits = tuple(float(f) for f in firsts if f is not None)
    return CellStats(hits, len(runs), len(hits))


def solutions_cells(runs: Sequence[tuple[Job, list[dict[str, str]]]]
                    ) -> tuple[CellStats, CellStats]:
    """Table IV: (solutions, distinct solutions) per run within the budget."""
    solutions, distinct = [], []
    for job, rows in runs:
        within = rows[:job.num_attempts]
        solutions.append(float(sum(r["outcome"] == "success" for r in within)))
        distinct.append(float(count_distinct(success_trajectories(Path(job.run_dir), within))))
    succeeded = sum(s > 0 for s in solutions)
    return (CellStats(tuple(solutions), len(runs), succeeded),
            CellStats(tuple(distinct), len(runs), succeeded))


@dataclass(frozen=True)
class Table:
    """One of Tables III–V for one preset: rows × columns of cells, and the paper's values."""

    number: int
    preset: str
    rows: tuple[ModelRow, ...]
    columns: tuple[Column, ...]
    cells: dict[tuple[ModelRow, Column], tuple[CellStats, ...]]
    """(row, column) → one statistic per :data:`METRICS` of the table: (attempts,) or, for
    Table IV, (solutions, distinct solutions)."""

    @property
    def title(self) -> str:
        return f"{TITLES[self.number]}, preset '{self.preset}'"

    @property
    def metrics(self) -> tuple[str, ...]:
        return METRICS[self.number]

    def paper(self, row: ModelRow, column: Column) -> str:
        """The paper's value of a cell (:func:`~evofql.experiments.paper_values.paper_value`)."""
        return paper_value(self.number, row, column)

    def ours(self, row: ModelRow, column: Column) -> str:
        """Our cell as text: ``12 [8, 15] 3/5``; Table IV: ``… ; distinct …``."""
        stats = self.cells[(row, column)]
        if self.number == 4:
            return f"{stats[0].text()}; distinct {stats[1].text()}"
        return stats[0].text()


def _finished_runs(jobs: dict[str, Job], keys: Sequence[str]
                   ) -> list[tuple[Job, list[dict[str, str]]]]:
    return [(jobs[k], RunDir(jobs[k].run_dir).read_attempts()) for k in keys
            if k in jobs and is_finished(jobs[k])]


def build_tables(settings: PlanSettings, jobs: Sequence[Job]) -> list[Table]:
    """Every table of ``settings``, one per preset, from the finished runs of ``jobs``."""
    by_key = {job.key: job for job in jobs}
    seeds = range(settings.num_seeds)
    tables = []
    for preset in settings.presets:
        def runs(group: str, row: ModelRow, preset: str = preset):
            return _finished_runs(by_key, [run_key(preset, group, row.reward, row.evolution, s)
                                           for s in seeds])

        rows = tuple(ModelRow(reward, evolution) for reward, evolution in MODELS)
        columns = tuple(ScenarioColumn(s) for s in settings.scenarios)
        for number in (3, 4):
            if number not in settings.tables:
                continue
            cells = {}
            for row in rows:
                for column in columns:
                    found = runs(column.scenario, row)
                    cells[(row, column)] = ((attempts_cell(found),) if number == 3
                                            else solutions_cells(found))
            tables.append(Table(number, preset, rows, columns, cells))
        transfers = tuple(TransferColumn(s, t) for s, t in settings.transfers())
        if transfers:
            rows = tuple(ModelRow("r1", evolution, scratch_baseline=baseline)
                         for evolution in (False, True) for baseline in (False, True))
            cells = {}
            for row in rows:
                for column in transfers:
                    group = (column.target if row.scratch_baseline
                             else transfer_group(column.source, column.target))
                    cells[(row, column)] = (attempts_cell(runs(group, row)),)
            tables.append(Table(5, preset, rows, transfers, cells))
    return tables
